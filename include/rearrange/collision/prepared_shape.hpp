#pragma once
/// @file
/// A shape with its FCL geometry built once, for repeated collision queries (an object type held
/// or placed many times). Cheap to copy (shared, immutable). FCL itself stays in src/collision.

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "rearrange/geometry/shape.hpp"

namespace fcl {
template <typename S>
class CollisionGeometry;
}  // namespace fcl

namespace rearrange::collision {

/// @brief A shape with its FCL geometry built once, for repeated collision queries.
class PreparedShape {
 public:
  /// @throws Error(InvalidArgument, "shape", ...) for a bad shape (see geometry::checkShape()).
  explicit PreparedShape(geometry::Shape shape);

  const geometry::Shape& shape() const { return shape_; }
  /// A world AABB of the shape placed at X_WS: exact for primitives; for a mesh, the AABB of its
  /// local bounding box (conservative, without touching the vertices).
  geometry::Aabb worldAabb(const Eigen::Isometry3d& X_WS) const;
  /// The FCL geometry (internal use by the collision layer).
  const fcl::CollisionGeometry<double>* fcl() const { return fcl_.get(); }

  /// A capsule (segment a-b and radius, in the shape frame) for exact quick tests; radius < 0 when
  /// there is none.
  struct Capsule {
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    double radius = -1.0;
  };
  /// A capsule containing the shape: shapes whose outer capsules do not meet cannot collide.
  const Capsule& outerCapsule() const { return outer_; }
  /// A capsule contained in the shape (none for meshes): shapes whose inner capsules meet collide.
  /// For spheres and capsules both are the shape itself, so their tests need no FCL call.
  const Capsule& innerCapsule() const { return inner_; }
  /// An oriented box containing the shape: its centre and axes in the shape frame (X_SB) and its
  /// half extents. Shapes whose outer boxes are apart cannot collide; for a cylinder it is tighter
  /// than the outer capsule at the ends, the capsule tighter at the rim.
  struct OrientedBox {
    Eigen::Isometry3d X_SB = Eigen::Isometry3d::Identity();
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
  };
  const OrientedBox& outerBox() const { return box_; }

 private:
  geometry::Shape shape_;
  std::shared_ptr<const fcl::CollisionGeometry<double>> fcl_;
  geometry::Shape localBox_;                                ///< meshes: their local AABB as a box
  Eigen::Isometry3d X_SB_ = Eigen::Isometry3d::Identity();  ///< meshes: that box's centre
  Capsule outer_, inner_;
  OrientedBox box_;
};

/// Exact collision test of shape a at X_WA and shape b at X_WB (touching counts within FCL's
/// tolerance; meshes are surfaces, as in geometry::shapesCollide()). Quick capsule tests decide
/// most pairs of primitives without FCL, a separating-axis test of the outer boxes most of the
/// rest. Thread-safe.
bool collide(const PreparedShape& a, const Eigen::Isometry3d& X_WA, const PreparedShape& b,
             const Eigen::Isometry3d& X_WB);

/// An object held in the gripper: its shape and X_GO, the object frame O in the planning group's
/// tip frame G (for a grasp X_OG, X_GO = X_OG^-1). It moves rigidly with the tip; its contact with
/// the links rigidly attached to the tip (the gripper) is allowed.
struct HeldObject {
  PreparedShape shape;
  Eigen::Isometry3d X_GO = Eigen::Isometry3d::Identity();
  /// The robot shapes it is tested against, as the CollisionChecker that made it with hold()
  /// numbers them (every checker of one planning group numbers them alike): the non-gripper
  /// shapes it may touch. Null: every non-gripper shape.
  std::shared_ptr<const std::vector<int>> targets = nullptr;
};

}  // namespace rearrange::collision
