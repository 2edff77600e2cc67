#pragma once
/// @file
/// Conservative sphere models of collision shapes: a few spheres whose union holds every point of
/// the shape (a mesh: every point of its surface, which is what FCL tests), so that a point set
/// apart from the union is apart from the shape. Sphere tests are a handful of multiply-adds and
/// batch well across configurations; the collision checker uses them as a broad phase in front of
/// its exact tests (collision/collision_checker.hpp).
///
/// Frames: spheres are given in the shape's frame S. Lengths in metres.

#include <Eigen/Core>
#include <vector>

#include "rearrange/geometry/shape.hpp"

namespace rearrange::collision {

/// Configurations the sphere model's broad phase checks at once (CollisionChecker): eight
/// single-precision lanes fill one AVX2 register.
inline constexpr int kSphereLanes = 8;

/// A ball: centre and radius.
struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// Boxes and meshes are covered cell by cell: their local box is cut into cells no longer than
/// this along any axis, one sphere around each cell the shape reaches (m). Smaller cells fit
/// tighter and cost more spheres.
inline constexpr double kSphereCell = 0.04;
/// Capsules and cylinders are covered by spheres on their axis spaced so that none reaches more
/// than this beyond a capsule (m): the SDA10F's links, two of which come that close to each other
/// in a fifth of its free states at 1 cm.
inline constexpr double kCapsuleSphereExcess = 0.005;
/// ... and beyond a cylinder's side (m). A cylinder's end spheres bulge beyond its flat ends by
/// their radius less half a slab, so thinner slabs would cost more there than they gain.
inline constexpr double kCylinderSphereExcess = 0.01;

/// Spheres, in the shape frame, whose union holds `shape` (for a mesh, its triangles). A sphere
/// is its own model; a capsule gets spheres along its segment, a cylinder one per slab on its
/// axis (kCylinderSphereExcess; they bulge beyond its flat ends, by up to about its radius); a box
/// or mesh one sphere per cell of its local box (kSphereCell) that it reaches.
/// @throws Error(InvalidArgument, "shape", ...) for a bad shape (geometry::checkShape()).
std::vector<Sphere> coveringSpheres(const geometry::Shape& shape);

/// The distance from p_S (in the shape frame) to `shape`: 0 inside a primitive, the distance to
/// the nearest triangle for a mesh (a surface).
double distanceToShape(const geometry::Shape& shape, const Eigen::Vector3d& p_S);

/// How far the union of `spheres` reaches beyond `shape`: the largest distanceToShape() over
/// `samples` points spread evenly on each sphere's surface (where the union's farthest points
/// lie). A lower bound of the exact overshoot that tightens with `samples`.
double sphereOvershoot(const geometry::Shape& shape, const std::vector<Sphere>& spheres,
                       int samples = 256);

}  // namespace rearrange::collision
