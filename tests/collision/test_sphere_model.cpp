// Tests of the conservative sphere model (collision/sphere_model.hpp): every point of a shape lies
// in its spheres, and their overshoot is bounded.

#include <gtest/gtest.h>

#include "rearrange/collision/sphere_model.hpp"
#include "rearrange/core/rng.hpp"

namespace rearrange::collision {
namespace {

/// An open wedge of four triangles (a surface), for the mesh fit.
geometry::Shape wedge() {
  auto mesh = std::make_shared<geometry::TriangleMesh>();
  mesh->vertices = {{0, 0, 0}, {0.2, 0, 0}, {0, 0.1, 0}, {0, 0, 0.07}, {0.2, 0.1, 0.03}};
  mesh->triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 4}};
  return geometry::Shape::fromMesh(mesh);
}

bool inUnion(const std::vector<Sphere>& spheres, const Eigen::Vector3d& p) {
  for (const Sphere& s : spheres)
    if ((p - s.center).norm() <= s.radius + 1e-12) return true;
  return false;
}

/// A point of `shape` drawn from its volume (a mesh: from its triangles).
Eigen::Vector3d pointOf(const geometry::Shape& shape, Rng& rng) {
  const auto u = [&] { return rng.uniform(-1.0, 1.0); };
  switch (shape.kind) {
    case geometry::ShapeKind::Box:
      return 0.5 * shape.size.cwiseProduct(Eigen::Vector3d(u(), u(), u()));
    case geometry::ShapeKind::Mesh: {
      const auto& m = *shape.mesh;
      const Eigen::Vector3i& t = m.triangles[rng.index(m.triangles.size())];
      double a = rng.uniform(0.0, 1.0), b = rng.uniform(0.0, 1.0);
      if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
      const auto& v = m.vertices;
      return v[t[0]] + a * (v[t[1]] - v[t[0]]) + b * (v[t[2]] - v[t[0]]);
    }
    default: {
      // Cylinders, capsules and spheres: rejection from the bounding box.
      const double r = shape.radius, h = 0.5 * shape.length;
      const double hz = shape.kind == geometry::ShapeKind::Cylinder ? h : h + r;
      for (;;) {
        const Eigen::Vector3d p(r * u(), r * u(), hz * u());
        if (distanceToShape(shape, p) == 0.0) return p;
      }
    }
  }
}

TEST(SphereModel, CoversEveryShapeWithABoundedOvershoot) {
  const std::vector<geometry::Shape> shapes = {geometry::Shape::box({0.022, 0.00635, 0.0375}),
                                               geometry::Shape::box({0.5, 0.3, 0.1}),
                                               geometry::Shape::cylinder(0.104, 0.181),
                                               geometry::Shape::cylinder(0.04, 0.0137),
                                               geometry::Shape::capsule(0.08, 0.186),
                                               geometry::Shape::sphere(0.05),
                                               wedge()};
  Rng rng(29);
  for (const geometry::Shape& shape : shapes) {
    const std::vector<Sphere> spheres = coveringSpheres(shape);
    ASSERT_FALSE(spheres.empty());
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d p = pointOf(shape, rng);
      ASSERT_TRUE(inUnion(spheres, p))
          << "kind " << static_cast<int>(shape.kind) << " at " << p.transpose();
    }
    const double overshoot = sphereOvershoot(shape, spheres);
    EXPECT_GT(overshoot, 0.0);
    // A cell's sphere has at most the cell's half diagonal (sqrt(3) / 2 of kSphereCell) as
    // radius, and its centre lies in the shape or within that of it; a cylinder's end spheres
    // bulge beyond its flat ends by less than its radius and the side's excess.
    const double bound = shape.kind == geometry::ShapeKind::Cylinder
                             ? shape.radius + kCylinderSphereExcess
                             : std::sqrt(3.0) * kSphereCell;
    EXPECT_LE(overshoot, bound) << "kind " << static_cast<int>(shape.kind);
  }
  // A capsule's spheres reach no farther than kCapsuleSphereExcess beyond it.
  const geometry::Shape capsule = geometry::Shape::capsule(0.07, 0.155);
  EXPECT_LE(sphereOvershoot(capsule, coveringSpheres(capsule)), kCapsuleSphereExcess + 1e-9);
}

TEST(SphereModel, DistanceToShapes) {
  EXPECT_DOUBLE_EQ(distanceToShape(geometry::Shape::box({2, 2, 2}), {2, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(distanceToShape(geometry::Shape::cylinder(1, 2), {0, 0, 3}), 2.0);
  EXPECT_DOUBLE_EQ(distanceToShape(geometry::Shape::capsule(1, 2), {0, 0, 3}), 1.0);
  EXPECT_DOUBLE_EQ(distanceToShape(wedge(), {0.05, 0.02, -0.5}), 0.5);
}

}  // namespace
}  // namespace rearrange::collision
