#pragma once
/// @file
/// Where a moved object is: the few transforms that tie an object to the gripper during a move.
/// The PlanValidator replays plans with them, and the viewer and the trajectory export draw and
/// write the held object with the same functions, so all three agree by construction.
///
/// Frames (world/grasp_set.hpp): W the world, O the object frame (centre of its bottom face), G
/// the TCP frame (the planning group's tip). A grasp is X_OG, the TCP pose in O.

#include <Eigen/Geometry>

#include "rearrange/world/grasp_set.hpp"

namespace rearrange::validate {

/// X_GO: the held object's frame in the TCP frame while `grasp` holds it (X_OG⁻¹).
inline Eigen::Isometry3d gripperToObject(const world::Grasp& grasp) {
  return grasp.X_OG.inverse();
}

/// X_WG: where the TCP must be to hold an object resting at X_WO in `grasp` (X_WO X_OG).
inline Eigen::Isometry3d graspTcpPose(const Eigen::Isometry3d& X_WO, const world::Grasp& grasp) {
  return X_WO * grasp.X_OG;
}

/// X_WO of an object held in `grasp` while the TCP is at X_WG (X_WG X_GO).
inline Eigen::Isometry3d heldObjectPose(const Eigen::Isometry3d& X_WG, const world::Grasp& grasp) {
  return X_WG * gripperToObject(grasp);
}

/// Where a move leaves its object: picked in `grasp`, placed at the configuration planned for
/// pose X_WTo in `placeGrasp`. The object is still held in `grasp`, so after a regrasp within a
/// class it lands turned about its axis by the grasps' angle; without one it lands at X_WTo.
inline Eigen::Isometry3d placedObjectPose(const Eigen::Isometry3d& X_WTo, const world::Grasp& grasp,
                                          const world::Grasp& placeGrasp) {
  return heldObjectPose(graspTcpPose(X_WTo, placeGrasp), grasp);
}

}  // namespace rearrange::validate
