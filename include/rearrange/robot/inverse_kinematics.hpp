#pragma once
/// @file
/// Inverse kinematics of a planning group's tip: damped least squares with an adaptive damping
/// (Levenberg-Marquardt), steps projected onto the joint limits, and seeded random restarts.
/// Returns several distinct solutions when asked (a 7-DOF arm has a whole family per pose).
///
/// Frames: the target X_WT is the tip frame T (for the SDA10F group, the TCP frame G) in the
/// robot's root frame W. Errors are the tip origin's distance (m) and the rotation angle of
/// R_WT_target * R_WT^-1 (rad).

#include <functional>
#include <vector>

#include "rearrange/core/rng.hpp"
#include "rearrange/robot/planning_group.hpp"

namespace rearrange::robot {

/// Parameters of solveIk(): solutions wanted, starts, iterations, tolerances.
struct IkOptions {
  int maxSolutions = 1;                ///< stop once this many distinct solutions are found
  int maxAttempts = 100;               ///< starts in all: the seeds first, then random ones
  int maxIterations = 100;             ///< iterations per start (a stalled start stops earlier)
  double positionTolerance = 1e-6;     ///< m
  double orientationTolerance = 1e-6;  ///< rad
  /// Two solutions are distinct when their joint-space Euclidean distance exceeds this (rad).
  double distinctDistance = 0.1;
};

/// Why solveIk() stopped and how much it worked.
struct IkStats {
  int attempts = 0;    ///< starts tried
  int iterations = 0;  ///< LM iterations over all starts
  int converged = 0;   ///< starts that reached the tolerances
  int rejected = 0;    ///< converged solutions refused by `accept` or not distinct
};

/// Up to options.maxSolutions distinct configurations within the group's limits whose tip pose is
/// X_WT within the tolerances, in the order found (solutions from earlier seeds first). Starts from
/// each of `seeds` (clamped into the limits), then from configurations drawn from `rng`. A solution
/// is kept only if `accept` (when given) returns true for it, e.g. a collision check. Empty when
/// none is found within options.maxAttempts starts, or at once when the target is out of the
/// chain's reach (PlanningGroup::mayReach()). Deterministic for a given rng state.
/// @throws Error(InvalidArgument, ...) for a non-finite target, a seed of the wrong size or
///         non-positive tolerances.
std::vector<GroupConfiguration> solveIk(
    const PlanningGroup& group, const Eigen::Isometry3d& X_WT, Rng& rng,
    const IkOptions& options = {}, const std::vector<GroupConfiguration>& seeds = {},
    const std::function<bool(const GroupConfiguration&)>& accept = nullptr,
    IkStats* stats = nullptr);

/// Position (m) and rotation angle (rad) between two poses.
struct PoseError {
  double position = 0.0;
  double orientation = 0.0;
};
PoseError poseError(const Eigen::Isometry3d& X_WA, const Eigen::Isometry3d& X_WB);

}  // namespace rearrange::robot
