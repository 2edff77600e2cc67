// Tests of PreparedShape and collide() (collision/prepared_shape.hpp): the capsule quick tests
// must agree with FCL's answer, and the bounding capsules must bound.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "rearrange/collision/prepared_shape.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/geometry/mesh_loader.hpp"
#include "rearrange/geometry/shape_collision.hpp"

namespace rearrange::collision {
namespace {

Eigen::Isometry3d randomPose(Rng& rng, double spread) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(rng.uniform(-spread, spread), rng.uniform(-spread, spread),
                                    rng.uniform(-spread, spread));
  return X;
}

geometry::Shape randomPrimitive(Rng& rng) {
  switch (rng.index(4)) {
    case 0:
      return geometry::Shape::box(
          {rng.uniform(0.01, 0.3), rng.uniform(0.01, 0.3), rng.uniform(0.01, 0.3)});
    case 1:
      return geometry::Shape::cylinder(rng.uniform(0.01, 0.15), rng.uniform(0.01, 0.4));
    case 2:
      return geometry::Shape::sphere(rng.uniform(0.01, 0.15));
    default:
      return geometry::Shape::capsule(rng.uniform(0.01, 0.15), rng.uniform(0.0, 0.4));
  }
}

TEST(Collide, AgreesWithFclOnRandomPrimitivePairs) {
  Rng rng(31);
  int collisions = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const geometry::Shape a = randomPrimitive(rng), b = randomPrimitive(rng);
    const Eigen::Isometry3d X_WA = randomPose(rng, 0.2), X_WB = randomPose(rng, 0.2);
    const bool expected = geometry::shapesCollide(a, X_WA, b, X_WB);
    ASSERT_EQ(collide(PreparedShape(a), X_WA, PreparedShape(b), X_WB), expected)
        << "pair " << i << ": kinds " << int(a.kind) << ", " << int(b.kind);
    collisions += expected;
  }
  // Both answers are common, so both quick tests and FCL are exercised.
  EXPECT_GT(collisions, n / 5);
  EXPECT_LT(collisions, 4 * n / 5);
}

TEST(Collide, CapsulesBoundTheirShapes) {
  Rng rng(32);
  for (int i = 0; i < 200; ++i) {
    const PreparedShape shape(randomPrimitive(rng));
    const PreparedShape::Capsule &outer = shape.outerCapsule(), &inner = shape.innerCapsule();
    ASSERT_GE(outer.radius, 0.0);
    ASSERT_GE(inner.radius, 0.0);
    const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    // A tiny sphere just outside the outer capsule, off its segment's middle, misses the shape;
    // one at the inner capsule's surface hits it.
    const Eigen::Vector3d mid = 0.5 * (outer.a + outer.b);
    Eigen::Vector3d side = (outer.b - outer.a).norm() > 1e-9 ? (outer.b - outer.a).unitOrthogonal()
                                                             : Eigen::Vector3d::UnitX();
    Eigen::Isometry3d X = I;
    X.translation() = mid + (outer.radius + 1e-3) * side;
    EXPECT_FALSE(geometry::shapesCollide(shape.shape(), I, geometry::Shape::sphere(5e-4), X));
    side = (inner.b - inner.a).norm() > 1e-9 ? (inner.b - inner.a).unitOrthogonal()
                                             : Eigen::Vector3d::UnitX();
    X.translation() = 0.5 * (inner.a + inner.b) + (inner.radius - 1e-4) * side;
    EXPECT_TRUE(geometry::shapesCollide(shape.shape(), I, geometry::Shape::sphere(5e-5), X));
  }
}

TEST(Collide, OuterBoxesAreTheShapesOwnBoundingBoxes) {
  Rng rng(34);
  for (int i = 0; i < 200; ++i) {
    const PreparedShape shape(randomPrimitive(rng));
    // In the shape frame a primitive's bounding box is its outer box, centred, exactly.
    const geometry::Aabb local = geometry::computeAabb(shape.shape(), Eigen::Isometry3d::Identity());
    const PreparedShape::OrientedBox& box = shape.outerBox();
    EXPECT_TRUE(box.X_SB.isApprox(Eigen::Isometry3d::Identity()));
    EXPECT_TRUE(box.half.isApprox(0.5 * (local.max - local.min), 1e-12)) << "shape " << i;
    EXPECT_TRUE((0.5 * (local.max + local.min)).isZero(1e-12));
  }
}

TEST(Collide, MeshesGoToFcl) {
  auto mesh = std::make_shared<geometry::TriangleMesh>();
  mesh->vertices = {{-0.1, -0.1, 0}, {0.1, -0.1, 0}, {0, 0.1, 0}};
  mesh->triangles = {{0, 1, 2}};
  const PreparedShape triangle(geometry::Shape::fromMesh(mesh)),
      ball(geometry::Shape::sphere(0.02));
  EXPECT_LT(triangle.innerCapsule().radius, 0.0) << "a surface holds no capsule";
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().z() = 0.015;
  EXPECT_TRUE(collide(triangle, Eigen::Isometry3d::Identity(), ball, X));
  X.translation().z() = 0.025;
  EXPECT_FALSE(collide(triangle, Eigen::Isometry3d::Identity(), ball, X));
}

TEST(Collide, MeshOuterCapsuleHoldsEveryVertexAndAgreesWithFcl) {
  const geometry::Shape can = geometry::Shape::fromMesh(
      geometry::loadMesh(std::string(REARRANGE_DATA_DIR) + "/meshes/beer_can.obj"));
  const PreparedShape prepared(can);
  const PreparedShape::Capsule& outer = prepared.outerCapsule();
  ASSERT_GE(outer.radius, 0.0);
  for (const Eigen::Vector3d& v : can.mesh->vertices) {
    const Eigen::Vector3d d = outer.b - outer.a;
    const double t = std::clamp((v - outer.a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    EXPECT_LE((v - (outer.a + t * d)).norm(), outer.radius + 1e-12);
  }
  // Tight for a can: no wider than its local box's half diagonal across the axis.
  const geometry::Aabb box = geometry::computeAabb(can, Eigen::Isometry3d::Identity());
  EXPECT_LE(outer.radius, 0.5 * std::hypot(box.max.x() - box.min.x(), box.max.y() - box.min.y()));
  Rng rng(33);
  int collisions = 0;
  const int n = 3000;
  for (int i = 0; i < n; ++i) {
    const geometry::Shape other = randomPrimitive(rng);
    const Eigen::Isometry3d X_WA = randomPose(rng, 0.15), X_WB = randomPose(rng, 0.15);
    const bool expected = geometry::shapesCollide(can, X_WA, other, X_WB);
    ASSERT_EQ(collide(prepared, X_WA, PreparedShape(other), X_WB), expected) << "pair " << i;
    collisions += expected;
  }
  EXPECT_GT(collisions, n / 10);
  EXPECT_LT(collisions, 9 * n / 10);
}

}  // namespace
}  // namespace rearrange::collision
