#pragma once
/// @file
/// Collision-free inverse kinematics: IK solutions of a checker's planning group for a tip pose
/// that are also valid states (joint limits, self-collision, static obstacles, the held object).
/// Used to compute grasp and pre-grasp configurations.

#include <functional>
#include <vector>

#include "rearrange/collision/collision_checker.hpp"
#include "rearrange/robot/inverse_kinematics.hpp"

namespace rearrange::collision {

/// Up to options.maxSolutions distinct configurations q with tip pose X_WG (the TCP frame G in W)
/// for which checker.isValid(q, held) holds and `accept(q)` too when given (e.g. the open gripper
/// clearing the object to grasp: !checker.collidesWithObject(q, object, X_WO)). Invalid IK
/// solutions do not count: the search goes on with further starts. Empty when none is found within
/// options.maxAttempts starts. Deterministic for a given rng state.
/// @throws as robot::solveIk().
std::vector<GroupConfiguration> collisionFreeIk(
    const CollisionChecker& checker, const Eigen::Isometry3d& X_WG, Rng& rng,
    const robot::IkOptions& options = {}, const std::vector<GroupConfiguration>& seeds = {},
    const HeldObject* held = nullptr,
    const std::function<bool(const GroupConfiguration&)>& accept = nullptr);

}  // namespace rearrange::collision
