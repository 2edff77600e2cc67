// Tests of computeAabb and checkShape (geometry/shape.hpp).

#include <gtest/gtest.h>

#include <cmath>

#include "rearrange/core/error.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/geometry/shape.hpp"

namespace rearrange::geometry {
namespace {

Eigen::Isometry3d randomPose(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  return X;
}

/// Points on the surface of `shape` (in its frame), dense enough that their AABB approaches the
/// shape's own from inside.
std::vector<Eigen::Vector3d> surfacePoints(const Shape& shape) {
  std::vector<Eigen::Vector3d> points;
  const int n = 720;
  switch (shape.kind) {
    case ShapeKind::Box:
      for (int i = 0; i < 8; ++i)
        points.push_back(0.5 * shape.size.cwiseProduct(Eigen::Vector3d(
                                   i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1)));
      break;
    case ShapeKind::Cylinder:
      for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        for (double z : {-0.5 * shape.length, 0.5 * shape.length})
          points.emplace_back(shape.radius * std::cos(a), shape.radius * std::sin(a), z);
      }
      break;
    case ShapeKind::Sphere:
    case ShapeKind::Capsule:
      for (int i = 0; i <= n / 4; ++i)
        for (int j = 0; j < n / 4; ++j) {
          const double theta = M_PI * i / (n / 4), phi = 2 * M_PI * j / (n / 4);
          const Eigen::Vector3d d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                  std::cos(theta));
          for (double z : {-0.5 * shape.length, 0.5 * shape.length})
            points.push_back(shape.radius * d + Eigen::Vector3d(0, 0, z));
        }
      break;
    case ShapeKind::Mesh:
      points = shape.mesh->vertices;
      break;
  }
  return points;
}

TEST(ComputeAabb, MatchesTheSurfacePointsOfEveryPrimitiveAtRandomPoses) {
  Rng rng(7);
  const std::vector<Shape> shapes = {Shape::box({0.3, 0.1, 0.5}), Shape::cylinder(0.05, 0.4),
                                     Shape::sphere(0.2), Shape::capsule(0.07, 0.3)};
  for (const Shape& shape : shapes)
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Isometry3d X = randomPose(rng);
      const Aabb box = computeAabb(shape, X);
      Aabb sampled;
      for (const Eigen::Vector3d& p : surfacePoints(shape)) sampled.extend(X * p);
      // The sampled box is inside the computed one and close to it (sampling resolution).
      EXPECT_TRUE((box.min.array() <= sampled.min.array() + 1e-12).all());
      EXPECT_TRUE((box.max.array() >= sampled.max.array() - 1e-12).all());
      const double tol = shape.kind == ShapeKind::Box ? 1e-12 : 2e-3;
      EXPECT_LT((box.min - sampled.min).cwiseAbs().maxCoeff(), tol) << int(shape.kind);
      EXPECT_LT((box.max - sampled.max).cwiseAbs().maxCoeff(), tol) << int(shape.kind);
    }
}

TEST(ComputeAabb, OfAnAxisAlignedBoxIsTheBoxItself) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1, 2, 3);
  const Aabb box = computeAabb(Shape::box({0.2, 0.4, 0.6}), X);
  EXPECT_TRUE(box.min.isApprox(Eigen::Vector3d(0.9, 1.8, 2.7)));
  EXPECT_TRUE(box.max.isApprox(Eigen::Vector3d(1.1, 2.2, 3.3)));
}

TEST(ComputeAabb, OfAMeshBoundsItsTransformedVertices) {
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}};
  mesh->triangles = {{0, 1, 2}};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Aabb box = computeAabb(Shape::fromMesh(mesh), X);
  EXPECT_NEAR(box.min.x(), -2, 1e-12);
  EXPECT_NEAR(box.max.y(), 1, 1e-12);
  EXPECT_NEAR(box.min.y(), 0, 1e-12);
  EXPECT_NEAR(box.max.x(), 0, 1e-12);
  EXPECT_THROW(computeAabb(Shape::fromMesh(nullptr), X), Error);
}

TEST(CheckShape, AcceptsGoodShapesAndNamesTheBadDimension) {
  EXPECT_NO_THROW(checkShape(Shape::box({1, 1, 1})));
  EXPECT_NO_THROW(checkShape(Shape::capsule(0.1, 0.0)));
  try {
    checkShape(Shape::cylinder(0.1, -1.0), "link_3");
    FAIL() << "a negative cylinder length was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
    EXPECT_EQ(e.source(), "link_3");
    EXPECT_NE(e.reason().find("length"), std::string::npos);
  }
  EXPECT_THROW(checkShape(Shape::box({1, std::nan(""), 1})), Error);
  EXPECT_THROW(checkShape(Shape::sphere(0.0)), Error);
  EXPECT_THROW(checkShape(Shape::fromMesh(nullptr)), Error);
  auto bad = std::make_shared<TriangleMesh>();
  bad->vertices = {{0, 0, 0}};
  bad->triangles = {{0, 1, 2}};
  EXPECT_THROW(checkShape(Shape::fromMesh(bad)), Error);
}

}  // namespace
}  // namespace rearrange::geometry
