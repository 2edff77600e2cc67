// Tests of shapesCollide, solidsCollide and the FCL conversion (geometry/shape_collision.hpp,
// geometry/fcl_conversion.hpp).

#include <gtest/gtest.h>

#include "rearrange/core/error.hpp"
#include "geometry/fcl_conversion.hpp"
#include "rearrange/geometry/shape_collision.hpp"

namespace rearrange::geometry {
namespace {

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

std::shared_ptr<const TriangleMesh> unitCube() {
  auto mesh = std::make_shared<TriangleMesh>();
  for (int i = 0; i < 8; ++i)
    mesh->vertices.emplace_back(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
  mesh->triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                     {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

TEST(ShapesCollide, SpheresCollideExactlyWhenCloserThanTheSumOfRadii) {
  const Shape a = Shape::sphere(0.1), b = Shape::sphere(0.2);
  EXPECT_TRUE(shapesCollide(a, at(0, 0, 0), b, at(0.29, 0, 0)));
  EXPECT_FALSE(shapesCollide(a, at(0, 0, 0), b, at(0.31, 0, 0)));
}

TEST(ShapesCollide, BoxesRespectRotation) {
  const Shape a = Shape::box({1.0, 0.1, 0.1});
  Eigen::Isometry3d X = at(0, 0.45, 0);
  EXPECT_FALSE(shapesCollide(a, at(0, 0, 0), a, X));  // parallel, 0.35 apart
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(shapesCollide(a, at(0, 0, 0), a, X));  // rotated, it reaches y = -0.05
}

TEST(ShapesCollide, CylinderAxisIsZ) {
  const Shape cylinder = Shape::cylinder(0.05, 1.0);
  const Shape probe = Shape::sphere(0.01);
  EXPECT_TRUE(shapesCollide(cylinder, at(0, 0, 0), probe, at(0, 0, 0.49)));
  EXPECT_FALSE(shapesCollide(cylinder, at(0, 0, 0), probe, at(0.49, 0, 0)));
  EXPECT_FALSE(shapesCollide(cylinder, at(0, 0, 0), probe, at(0, 0, 0.52)));
  const Shape capsule = Shape::capsule(0.05, 1.0);  // caps reach z = +-0.55
  EXPECT_TRUE(shapesCollide(capsule, at(0, 0, 0), probe, at(0, 0, 0.55)));
  EXPECT_FALSE(shapesCollide(capsule, at(0, 0, 0), probe, at(0, 0, 0.57)));
}

TEST(ShapesCollide, MeshesCollideAsSurfaces) {
  const Shape cube = Shape::fromMesh(unitCube());
  EXPECT_TRUE(shapesCollide(cube, at(0, 0, 0), Shape::sphere(0.1), at(0.55, 0, 0)));
  EXPECT_FALSE(shapesCollide(cube, at(0, 0, 0), Shape::sphere(0.1), at(0.65, 0, 0)));
  EXPECT_TRUE(shapesCollide(cube, at(0, 0, 0), cube, at(0.9, 0.2, 0)));
  EXPECT_FALSE(shapesCollide(cube, at(0, 0, 0), cube, at(1.1, 0, 0)));
  EXPECT_FALSE(shapesCollide(cube, at(0, 0, 0), Shape::sphere(0.1), at(0, 0, 0)));  // inside
}

TEST(SolidsCollide, AClosedMeshIsASolidAndAnOpenOneASurface) {
  // Before: a shape entirely inside a closed mesh obstacle did not collide with it (FCL meshes
  // are surfaces), so an object could rest inside a closed crate.
  auto closed = std::make_shared<TriangleMesh>(*unitCube());
  closed->closed = isClosed(*closed);
  EXPECT_TRUE(closed->closed);
  const Shape cube = Shape::fromMesh(closed);
  const Shape ball = Shape::sphere(0.1);
  EXPECT_FALSE(shapesCollide(cube, at(0, 0, 0), ball, at(0.1, 0.2, -0.1)));
  EXPECT_TRUE(solidsCollide(cube, at(0, 0, 0), ball, at(0.1, 0.2, -0.1)));
  EXPECT_TRUE(solidsCollide(ball, at(0.1, 0.2, -0.1), cube, at(0, 0, 0)));  // either order
  EXPECT_FALSE(solidsCollide(cube, at(0, 0, 0), ball, at(0.7, 0, 0)));
  EXPECT_TRUE(solidsCollide(cube, at(0, 0, 0), ball, at(0.55, 0, 0)));  // the surfaces meet
  // A mesh inside the closed mesh: its first vertex decides.
  auto small = std::make_shared<TriangleMesh>(*unitCube());
  for (Eigen::Vector3d& v : small->vertices) v *= 0.2;
  EXPECT_TRUE(solidsCollide(cube, at(0, 0, 0), Shape::fromMesh(small), at(0.2, 0, 0)));
  // The parity test agrees with the cube at points that are not on its surface.
  for (double x = -0.95; x < 1.0; x += 0.1)
    for (double y = -0.95; y < 1.0; y += 0.1)
      EXPECT_EQ(insideMesh(*closed, Eigen::Vector3d(x, y, 0.3 * x)),
                std::abs(x) < 0.5 && std::abs(y) < 0.5 && std::abs(0.3 * x) < 0.5)
          << x << " " << y;
  // Without its top face the cube is open: a surface only, as FCL sees it.
  auto open = std::make_shared<TriangleMesh>(*unitCube());
  open->triangles.erase(open->triangles.begin() + 2, open->triangles.begin() + 4);
  EXPECT_FALSE(isClosed(*open));
  open->closed = false;
  EXPECT_FALSE(solidsCollide(Shape::fromMesh(open), at(0, 0, 0), ball, at(0, 0, 0)));
}

TEST(ShapesCollide, RejectsBadShapes) {
  EXPECT_THROW(shapesCollide(Shape::sphere(-1), at(0, 0, 0), Shape::sphere(1), at(0, 0, 0)), Error);
}

TEST(FclConversion, ConvertsEachMeshOnceAndPrimitivesWithTheirDimensions) {
  const Shape cube = Shape::fromMesh(unitCube());
  const auto first = toFclGeometry(cube);
  const Shape copy = cube;
  EXPECT_EQ(first, toFclGeometry(copy));
  EXPECT_NE(first, toFclGeometry(Shape::fromMesh(unitCube())));
  const auto box = std::dynamic_pointer_cast<fcl::Boxd>(toFclGeometry(Shape::box({1, 2, 3})));
  ASSERT_TRUE(box);
  EXPECT_TRUE(box->side.isApprox(Eigen::Vector3d(1, 2, 3)));
  const auto capsule =
      std::dynamic_pointer_cast<fcl::Capsuled>(toFclGeometry(Shape::capsule(0.1, 0.4)));
  ASSERT_TRUE(capsule);
  EXPECT_DOUBLE_EQ(capsule->lz, 0.4);
}

}  // namespace
}  // namespace rearrange::geometry
