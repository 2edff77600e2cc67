#include "rearrange/robot/inverse_kinematics.hpp"

#include <cmath>

#include "rearrange/core/error.hpp"

namespace rearrange::robot {

namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// [p_target - p; rotation vector of R_target * R^T], in W.
Vector6 twistError(const Eigen::Isometry3d& X_target, const Eigen::Isometry3d& X) {
  Vector6 e;
  e.head<3>() = X_target.translation() - X.translation();
  const Eigen::AngleAxisd rotation(X_target.linear() * X.linear().transpose());
  e.tail<3>() = rotation.angle() * rotation.axis();
  return e;
}

bool converged(const Vector6& e, const IkOptions& options) {
  return e.head<3>().norm() <= options.positionTolerance &&
         e.tail<3>().norm() <= options.orientationTolerance;
}

/// One Levenberg-Marquardt descent from q (modified in place). True when it converged. A start
/// whose cost has not halved within kStallIterations is given up (stuck at a limit or in a local
/// minimum): a fresh random start is cheaper than crawling on.
bool descend(const PlanningGroup& group, const Eigen::Isometry3d& X_WT, const IkOptions& options,
             GroupConfiguration& q, int& iterations) {
  constexpr int kStallIterations = 10;
  Eigen::Isometry3d X;
  Jacobian J;
  group.tipPoseAndJacobian(q.data(), X, J);
  Vector6 e = twistError(X_WT, X);
  double cost = e.squaredNorm(), mark = cost;
  double lambda = 1e-3;
  int sinceHalved = 0;
  GroupConfiguration trial(q.size());
  for (int it = 0; it < options.maxIterations; ++it) {
    if (converged(e, options)) return true;
    if (++sinceHalved > kStallIterations) return false;
    ++iterations;
    // dq = J^T (J J^T + lambda I)^-1 e: a 6 x 6 solve whatever the number of joints.
    Matrix6 A = J * J.transpose();
    A.diagonal().array() += lambda;
    trial = group.clamp(q + J.transpose() * A.ldlt().solve(e));
    const Vector6 e_trial = twistError(X_WT, group.tipPose(trial.data()));
    const double trialCost = e_trial.squaredNorm();
    if (trialCost < cost) {
      q = trial;
      group.tipPoseAndJacobian(q.data(), X, J);
      e = e_trial;
      cost = trialCost;
      lambda = std::max(lambda * 0.2, 1e-12);
      if (cost < 0.5 * mark) {
        mark = cost;
        sinceHalved = 0;
      }
    } else {
      lambda *= 5.0;
    }
  }
  return converged(e, options);
}

}  // namespace

PoseError poseError(const Eigen::Isometry3d& X_WA, const Eigen::Isometry3d& X_WB) {
  PoseError error;
  error.position = (X_WA.translation() - X_WB.translation()).norm();
  error.orientation = Eigen::AngleAxisd(X_WA.linear() * X_WB.linear().transpose()).angle();
  return error;
}

std::vector<GroupConfiguration> solveIk(
    const PlanningGroup& group, const Eigen::Isometry3d& X_WT, Rng& rng, const IkOptions& options,
    const std::vector<GroupConfiguration>& seeds,
    const std::function<bool(const GroupConfiguration&)>& accept, IkStats* stats) {
  if (!X_WT.matrix().allFinite())
    throw Error(ErrorKind::InvalidArgument, "X_WT", "IK target pose is not finite");
  if (!(options.positionTolerance > 0) || !(options.orientationTolerance > 0))
    throw Error(ErrorKind::InvalidArgument, "IkOptions", "IK tolerances must be positive");
  for (const GroupConfiguration& seed : seeds)
    if (seed.size() != group.dof() || !seed.allFinite())
      throw Error(ErrorKind::InvalidArgument, "seeds",
                  "an IK seed must have " + std::to_string(group.dof()) + " finite values");
  IkStats local;
  IkStats& s = stats ? *stats : local;
  s = IkStats();
  std::vector<GroupConfiguration> solutions;
  if (!group.mayReach(X_WT.translation())) return solutions;
  GroupConfiguration q(group.dof());
  for (int attempt = 0;
       attempt < options.maxAttempts && static_cast<int>(solutions.size()) < options.maxSolutions;
       ++attempt) {
    ++s.attempts;
    q = attempt < static_cast<int>(seeds.size()) ? group.clamp(seeds[attempt]) : group.sample(rng);
    if (!descend(group, X_WT, options, q, s.iterations)) continue;
    ++s.converged;
    bool distinct = true;
    for (const GroupConfiguration& other : solutions)
      if ((other - q).norm() <= options.distinctDistance) distinct = false;
    if (!distinct || (accept && !accept(q))) {
      ++s.rejected;
      continue;
    }
    solutions.push_back(q);
  }
  return solutions;
}

}  // namespace rearrange::robot
