#include "rearrange/robot/planning_group.hpp"

#include <algorithm>
#include <cmath>

#include "rearrange/core/error.hpp"

namespace rearrange::robot {

PlanningGroup::PlanningGroup(std::shared_ptr<const RobotModel> model, const std::string& baseLink,
                             const std::string& tipLink, const std::vector<std::string>& jointNames,
                             const Eigen::VectorXd& fixedConfiguration)
    : model_(std::move(model)), fixed_(fixedConfiguration) {
  const RobotModel& m = *model_;
  if (fixed_.size() != m.variableCount())
    throw Error(ErrorKind::InvalidArgument, "fixedConfiguration",
                "has " + std::to_string(fixed_.size()) + " values, robot '" + m.source() + "' has " +
                    std::to_string(m.variableCount()) + " joint variables");
  baseLink_ = m.linkIndex(baseLink);
  tipLink_ = m.linkIndex(tipLink);
  const std::vector<int> chainJoints = m.chain(baseLink_, tipLink_);

  if (jointNames.empty()) {
    for (int j : chainJoints)
      if (m.joint(j).variable >= 0) jointIndices_.push_back(j);
  } else {
    for (const std::string& name : jointNames) {
      const int j = m.jointIndex(name);
      if (std::find(chainJoints.begin(), chainJoints.end(), j) == chainJoints.end())
        throw Error(ErrorKind::Robot, name,
                    "joint is not on the chain from '" + baseLink + "' to '" + tipLink + "'");
      if (m.joint(j).variable < 0)
        throw Error(ErrorKind::Robot, name,
                    m.joint(j).movable() ? "a mimic joint cannot be a group joint" : "joint is fixed");
      if (std::find(jointIndices_.begin(), jointIndices_.end(), j) != jointIndices_.end())
        throw Error(ErrorKind::Robot, name, "joint is listed twice in the planning group");
      jointIndices_.push_back(j);
    }
  }
  if (jointIndices_.empty())
    throw Error(ErrorKind::Robot, tipLink, "no movable joint between '" + baseLink + "' and this link");

  const int n = dof();
  lower_.resize(n);
  upper_.resize(n);
  velocity_.resize(n);
  // For each joint: the group index its value follows (itself or its mimic master), or -1.
  std::vector<int> groupOf(m.joints().size(), -1);
  for (int i = 0; i < n; ++i) {
    const Joint& joint = m.joint(jointIndices_[i]);
    jointNames_.push_back(joint.name);
    groupOf[jointIndices_[i]] = i;
    if (joint.type == JointType::Continuous) {
      lower_[i] = -M_PI;
      upper_[i] = M_PI;
    } else {
      lower_[i] = joint.lower;
      upper_[i] = joint.upper;
    }
    velocity_[i] = joint.velocity;
  }
  for (std::size_t j = 0; j < m.joints().size(); ++j)
    if (m.joints()[j].mimicJoint >= 0) groupOf[j] = groupOf[m.joints()[j].mimicJoint];
  auto valueOf = [&](int j, int& group, double& multiplier, double& offset) {
    const Joint& joint = m.joint(j);
    group = groupOf[j];
    multiplier = joint.mimicJoint >= 0 ? joint.mimicMultiplier : 1.0;
    offset = joint.mimicJoint >= 0 ? joint.mimicOffset : 0.0;
  };

  fixedPoses_ = m.forwardKinematics(fixed_);

  // The moving subtree, one step per joint whose child moves.
  std::vector<int> slot(m.links().size(), -1);
  for (std::size_t j = 0; j < m.joints().size(); ++j) {
    const Joint& joint = m.joints()[j];
    const bool parentMoves = slot[joint.parentLink] >= 0;
    if (!parentMoves && groupOf[j] < 0) continue;
    Step step;
    step.parentSlot = slot[joint.parentLink];
    step.X_PJ = parentMoves ? joint.X_PJ : fixedPoses_[joint.parentLink] * joint.X_PJ;
    step.axis = joint.axis;
    valueOf(static_cast<int>(j), step.groupIndex, step.multiplier, step.offset);
    step.type = joint.type;
    if (step.groupIndex < 0) {
      step.X_PJ = step.X_PJ * joint.motion(m.jointValue(static_cast<int>(j), fixed_));
      step.type = JointType::Fixed;
    }
    slot[joint.childLink] = static_cast<int>(movingLinks_.size());
    movingLinks_.push_back(joint.childLink);
    steps_.push_back(step);
  }
  for (std::size_t l = 0; l < m.links().size(); ++l)
    if (slot[l] < 0) staticLinks_.push_back(static_cast<int>(l));

  // The chain to the tip, fixed transforms folded between the joints that move.
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
  bool started = false;
  for (int j : chainJoints) {
    const Joint& joint = m.joint(j);
    if (groupOf[j] < 0) {
      if (started) pending = pending * joint.X_PJ * joint.motion(m.jointValue(j, fixed_));
      continue;
    }
    if (!started) {
      chainStart_ = fixedPoses_[joint.parentLink] * joint.X_PJ;
      started = true;
    } else {
      chain_.back().C = pending * joint.X_PJ;
    }
    ChainStep step;
    step.axis = joint.axis;
    step.type = joint.type;
    valueOf(j, step.groupIndex, step.multiplier, step.offset);
    step.C = Eigen::Isometry3d::Identity();
    chain_.push_back(step);
    pending = Eigen::Isometry3d::Identity();
  }
  chain_.back().C = pending;
}

Eigen::Isometry3d PlanningGroup::motion(JointType type, const Eigen::Vector3d& axis, double value) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (type == JointType::Revolute || type == JointType::Continuous)
    X.linear() = Eigen::AngleAxisd(value, axis).toRotationMatrix();
  else if (type == JointType::Prismatic)
    X.translation() = value * axis;
  return X;
}

bool PlanningGroup::withinLimits(const GroupConfiguration& q, double tolerance) const {
  if (q.size() != dof() || !q.allFinite()) return false;
  return ((q - lower_).array() >= -tolerance).all() && ((upper_ - q).array() >= -tolerance).all();
}

GroupConfiguration PlanningGroup::clamp(const GroupConfiguration& q) const {
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

GroupConfiguration PlanningGroup::sample(Rng& rng) const {
  GroupConfiguration q(dof());
  for (int i = 0; i < dof(); ++i) q[i] = rng.uniform(lower_[i], upper_[i]);
  return q;
}

Eigen::VectorXd PlanningGroup::fullConfiguration(const GroupConfiguration& q) const {
  if (q.size() != dof())
    throw Error(ErrorKind::InvalidArgument, "q",
                "has " + std::to_string(q.size()) + " values, the planning group has " + std::to_string(dof()));
  Eigen::VectorXd full = fixed_;
  for (int i = 0; i < dof(); ++i) full[model_->joint(jointIndices_[i]).variable] = q[i];
  return full;
}

GroupConfiguration PlanningGroup::groupConfiguration(const Eigen::VectorXd& full) const {
  GroupConfiguration q(dof());
  for (int i = 0; i < dof(); ++i) q[i] = full[model_->joint(jointIndices_[i]).variable];
  return q;
}

Eigen::Isometry3d PlanningGroup::tipPose(const double* q) const {
  Eigen::Isometry3d X = chainStart_;
  for (const ChainStep& s : chain_)
    X = X * motion(s.type, s.axis, s.multiplier * q[s.groupIndex] + s.offset) * s.C;
  return X;
}

Eigen::Isometry3d PlanningGroup::tipPose(const GroupConfiguration& q) const {
  if (q.size() != dof())
    throw Error(ErrorKind::InvalidArgument, "q",
                "has " + std::to_string(q.size()) + " values, the planning group has " + std::to_string(dof()));
  return tipPose(q.data());
}

void PlanningGroup::tipPoseAndJacobian(const double* q, Eigen::Isometry3d& X_WT, Jacobian& J) const {
  J.setZero(6, dof());
  // Columns accumulate the angular part w and the linear part about W's origin (-w x o, or the
  // axis for a prismatic joint); shifting to the tip origin p adds w x p at the end.
  Eigen::Isometry3d X = chainStart_;
  for (const ChainStep& s : chain_) {
    const Eigen::Vector3d w = X.linear() * s.axis;
    if (s.type == JointType::Prismatic) {
      J.col(s.groupIndex).head<3>() += s.multiplier * w;
    } else {
      J.col(s.groupIndex).head<3>() -= s.multiplier * w.cross(X.translation());
      J.col(s.groupIndex).tail<3>() += s.multiplier * w;
    }
    X = X * motion(s.type, s.axis, s.multiplier * q[s.groupIndex] + s.offset) * s.C;
  }
  X_WT = X;
  const Eigen::Vector3d p = X.translation();
  for (int i = 0; i < dof(); ++i) J.col(i).head<3>() += J.col(i).tail<3>().cross(p);
}

void PlanningGroup::movingLinkPoses(const double* q, Eigen::Isometry3d* X_WL) const {
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    const Step& s = steps_[i];
    // A static parent's pose is already folded into X_PJ.
    const Eigen::Isometry3d X_WJ = s.parentSlot >= 0 ? X_WL[s.parentSlot] * s.X_PJ : s.X_PJ;
    X_WL[i] = s.type == JointType::Fixed
                  ? X_WJ
                  : X_WJ * motion(s.type, s.axis, s.multiplier * q[s.groupIndex] + s.offset);
  }
}

}  // namespace rearrange::robot
