#pragma once
/// @file
/// GraspSet: the finite set of grasps of an object type, as TCP poses in the object frame.
///
/// Conventions (shared with the robot layer's gripper, link `arm_left_tcp`):
/// - Object frame O: origin at the centre of the object's bottom face, +z up along its axis.
/// - Gripper TCP frame G: origin at the grasp point between the finger pads; +z is the approach
///   direction (out of the gripper, towards the object); +y is the finger closing direction
///   (pads at ±y); x = y × z.
/// - A grasp is X_OG, the TCP pose in the object frame: X_WG = X_WO * X_OG, and the held object
///   in the gripper is X_GO = X_OG⁻¹.
/// - Side grasp at yaw θ: G's origin at (0, 0, hg) in O (hg = GraspParams::sideHeight);
///   z_G = -(cos θ, sin θ, 0) (horizontal, pointing at the axis, so the gripper comes from the
///   direction θ); x_G = +z_O (up); y_G = z_G × x_G.
/// - Top grasp at yaw φ: G's origin at (0, 0, h - topDepth); z_G = -z_O (pointing down);
///   x_G = (cos φ, sin φ, 0); y_G = z_G × x_G. φ takes topCount values evenly spaced in [0, π)
///   (the parallel-jaw gripper is symmetric under a half turn about its approach axis).
/// - Pre-grasp: the TCP retreated by d = GraspParams::preGraspDistance along -z_G from the grasp,
///   X_OP = X_OG * Translation(0, 0, -d); it is joined to the grasp by a straight approach motion.
///
/// Grasp classes: grasps of an axisymmetric type (ObjectType::axisymmetric) that differ only by a
/// rotation about the object's axis hold it in the same space: all its side grasps (one height),
/// and all its top grasps. A move may pick such an object with one grasp of a class and place it
/// with another; the placed object is then turned about its axis, which its symmetry makes
/// irrelevant. A type without symmetry has one class per grasp. graspClass() names a class by its
/// first grasp.
///
/// Grasp ids: the side grasps first (0 .. sideCount-1, by increasing θ), then the top grasps.
/// The ids of a type do not depend on where it rests; a support region that forbids overhand
/// grasps only filters the top ones out (allowedOn()).

#include <Eigen/Geometry>
#include <vector>

#include "rearrange/core/ids.hpp"
#include "rearrange/world/scene.hpp"

namespace rearrange::world {

enum class GraspKind { Side, Top };

/// One grasp of an object type.
struct Grasp {
  GraspKind kind = GraspKind::Side;
  double angle = 0.0;  ///< side: θ, the direction the gripper comes from; top: φ (rad)
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();  ///< TCP at the grasp, in O
  Eigen::Isometry3d X_OP = Eigen::Isometry3d::Identity();  ///< TCP at the pre-grasp, in O
};

/// @brief The finite grasp set of an object type: side and top grasps with their pre-grasps and
/// grasp classes.
class GraspSet {
 public:
  /// The grasps of `type` per its GraspParams.
  /// @throws Error(InvalidArgument, "grasps", ...) for non-positive counts of both kinds, a
  ///         non-positive pre-grasp distance, or a grasp height outside (0, height].
  explicit GraspSet(const ObjectType& type);

  /// X_OG of the side grasp at yaw `theta` and height `height` above the bottom face.
  static Eigen::Isometry3d sideGrasp(double theta, double height);
  /// X_OG of the top grasp at yaw `phi` with the TCP at height `tcpHeight` above the bottom face.
  static Eigen::Isometry3d topGrasp(double phi, double tcpHeight);

  std::size_t size() const { return grasps_.size(); }
  /// Grasp `id`.
  /// @throws Error(InvalidArgument) for an id out of range.
  const Grasp& grasp(GraspId id) const;
  const std::vector<Grasp>& grasps() const { return grasps_; }
  /// The class of grasp `id`: the smallest grasp id of its class (see the file comment).
  /// @throws Error(InvalidArgument) for an id out of range.
  GraspId graspClass(GraspId id) const;
  /// graspClass() of every grasp, by grasp id.
  const std::vector<GraspId>& graspClasses() const { return classes_; }
  /// The pre-grasp retreat distance (m).
  double preGraspDistance() const { return preGraspDistance_; }

  /// The ids of the grasps usable on an object resting on `region`: every side grasp, and the top
  /// grasps only if the region allows overhand grasps. Ascending.
  std::vector<GraspId> allowedOn(const SupportRegion& region) const;

 private:
  std::vector<Grasp> grasps_;
  std::vector<GraspId> classes_;
  double preGraspDistance_ = 0.0;
};

}  // namespace rearrange::world
