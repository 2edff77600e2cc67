#include "rearrange/robot/planning_group.hpp"

#include <algorithm>
#include <cmath>

#include "rearrange/core/error.hpp"
#include "world/text.hpp"

namespace rearrange::robot {

PlanningGroup::PlanningGroup(std::shared_ptr<const RobotModel> model, const std::string& baseLink,
                             const std::string& tipLink, const std::vector<std::string>& jointNames,
                             const Eigen::VectorXd& fixedConfiguration)
    : model_(std::move(model)), fixed_(fixedConfiguration) {
  const RobotModel& m = *model_;
  if (fixed_.size() != m.variableCount())
    throw Error(ErrorKind::InvalidArgument, "fixedConfiguration",
                "has " + std::to_string(fixed_.size()) + " values, robot '" + m.source() +
                    "' has " + std::to_string(m.variableCount()) + " joint variables");
  auto link = [&](const std::string& name, const char* role) {
    const int index = m.findLink(name);
    if (index < 0)
      throw Error(ErrorKind::Robot, name,
                  std::string("the planning group's ") + role + " link is not a link of robot '" +
                      m.source() + "'");
    return index;
  };
  baseLink_ = link(baseLink, "base");
  tipLink_ = link(tipLink, "tip");
  const std::vector<int> chainJoints = m.chain(baseLink_, tipLink_);

  if (jointNames.empty()) {
    for (int j : chainJoints)
      if (m.joint(j).variable >= 0) jointIndices_.push_back(j);
  } else {
    for (const std::string& name : jointNames) {
      const int j = m.findJoint(name);
      if (j < 0)
        throw Error(ErrorKind::Robot, name,
                    "the planning group names a joint robot '" + m.source() + "' does not have");
      if (std::find(chainJoints.begin(), chainJoints.end(), j) == chainJoints.end())
        throw Error(ErrorKind::Robot, name,
                    "joint is not on the chain from '" + baseLink + "' to '" + tipLink + "'");
      if (m.joint(j).variable < 0)
        throw Error(
            ErrorKind::Robot, name,
            m.joint(j).movable() ? "a mimic joint cannot be a group joint" : "joint is fixed");
      if (std::find(jointIndices_.begin(), jointIndices_.end(), j) != jointIndices_.end())
        throw Error(ErrorKind::Robot, name, "joint is listed twice in the planning group");
      jointIndices_.push_back(j);
    }
  }
  if (jointIndices_.empty())
    throw Error(ErrorKind::Robot, m.source(),
                "the planning chain from link '" + baseLink + "' to link '" + tipLink +
                    "' has no movable joint");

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
  // A mimic joint is never driven past its own limits (a finger that mimics another was moved
  // past its stop without a word): a group joint's range is cut to what keeps its mimics within
  // theirs, and a held joint's value must keep them there.
  for (std::size_t j = 0; j < m.joints().size(); ++j) {
    const Joint& mimic = m.joints()[j];
    if (mimic.mimicJoint < 0 || mimic.type == JointType::Continuous) continue;
    const Joint& master = m.joint(mimic.mimicJoint);
    const std::string limits =
        "[" + decimalText(mimic.lower) + ", " + decimalText(mimic.upper) + "]";
    const int i = groupOf[j];
    if (i < 0 || mimic.mimicMultiplier == 0.0) {
      const double value = m.jointValue(static_cast<int>(j), fixed_);
      if (!(value >= mimic.lower - 1e-9 && value <= mimic.upper + 1e-9))
        throw Error(ErrorKind::Robot, m.source(),
                    "mimic joint '" + mimic.name + "' is " + decimalText(value) +
                        " with joint '" + master.name + "' at " +
                        decimalText(fixed_[master.variable]) + ", outside its limits " +
                        limits);
      continue;
    }
    double low = (mimic.lower - mimic.mimicOffset) / mimic.mimicMultiplier;
    double high = (mimic.upper - mimic.mimicOffset) / mimic.mimicMultiplier;
    if (low > high) std::swap(low, high);
    lower_[i] = std::max(lower_[i], low);
    upper_[i] = std::min(upper_[i], high);
    if (!(lower_[i] <= upper_[i]))
      throw Error(ErrorKind::Robot, m.source(),
                  "group joint '" + master.name + "' has no value that keeps its mimic joint '" +
                      mimic.name + "' within its limits " + limits);
  }
  auto motionOf = [&](int j) {
    const Joint& joint = m.joint(j);
    if (groupOf[j] < 0) return Motion();
    return joint.mimicJoint >= 0
               ? Motion(joint, groupOf[j], joint.mimicMultiplier, joint.mimicOffset)
               : Motion(joint, groupOf[j], 1.0, 0.0);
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
    step.motion = motionOf(static_cast<int>(j));
    if (step.motion.type == JointType::Fixed)
      step.X_PJ = step.X_PJ * joint.motion(m.jointValue(static_cast<int>(j), fixed_));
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
    chain_.push_back({motionOf(j), Eigen::Isometry3d::Identity()});
    pending = Eigen::Isometry3d::Identity();
  }
  chain_.back().C = pending;
  // Rotations keep lengths: the tip is at most the sum of the fixed offsets (and prismatic
  // travels) away from the first joint's origin.
  for (const ChainStep& step : chain_) {
    reach_ += step.C.translation().norm();
    if (step.motion.type == JointType::Prismatic) {
      const int i = step.motion.groupIndex;
      reach_ +=
          std::abs(step.motion.multiplier) * std::max(std::abs(lower_[i]), std::abs(upper_[i])) +
          std::abs(step.motion.offset);
    }
  }
}

bool PlanningGroup::mayReach(const Eigen::Vector3d& p_W) const {
  return (p_W - chainStart_.translation()).norm() <= reach_ * (1.0 + 1e-12) + 1e-12;
}

PlanningGroup::Motion::Motion(const Joint& joint, int group, double mult, double off)
    : type(joint.type), axis(joint.axis), groupIndex(group), multiplier(mult), offset(off) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(std::abs(axis[i]) - 1.0) < 1e-15) {
      axisIndex = i;
      axisSign = axis[i] > 0 ? 1.0 : -1.0;
    }
}

void PlanningGroup::Motion::apply(const double* q, Eigen::Isometry3d& X) const {
  const double value = multiplier * q[groupIndex] + offset;
  if (type == JointType::Prismatic) {
    X.translation() += X.linear() * (value * axis);
    return;
  }
  if (axisIndex < 0) {
    X.linear() = X.linear() * Eigen::AngleAxisd(value, axis).toRotationMatrix();
    return;
  }
  // A rotation about a coordinate axis mixes the other two columns of X's rotation.
  const double c = std::cos(value), s = axisSign * std::sin(value);
  const int a = (axisIndex + 1) % 3, b = (axisIndex + 2) % 3;
  const Eigen::Vector3d ca = X.linear().col(a), cb = X.linear().col(b);
  X.linear().col(a) = c * ca + s * cb;
  X.linear().col(b) = c * cb - s * ca;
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
                "has " + std::to_string(q.size()) + " values, the planning group has " +
                    std::to_string(dof()));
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
  for (const ChainStep& s : chain_) {
    s.motion.apply(q, X);
    X = X * s.C;
  }
  return X;
}

Eigen::Isometry3d PlanningGroup::tipPose(const GroupConfiguration& q) const {
  if (q.size() != dof())
    throw Error(ErrorKind::InvalidArgument, "q",
                "has " + std::to_string(q.size()) + " values, the planning group has " +
                    std::to_string(dof()));
  return tipPose(q.data());
}

void PlanningGroup::tipPoseAndJacobian(const double* q, Eigen::Isometry3d& X_WT,
                                       Jacobian& J) const {
  J.setZero(6, dof());
  // Columns accumulate the angular part w and the linear part about W's origin (-w x o, or the
  // axis for a prismatic joint); shifting to the tip origin p adds w x p at the end.
  Eigen::Isometry3d X = chainStart_;
  for (const ChainStep& s : chain_) {
    const Motion& m = s.motion;
    const Eigen::Vector3d w = X.linear() * m.axis;
    if (m.type == JointType::Prismatic) {
      J.col(m.groupIndex).head<3>() += m.multiplier * w;
    } else {
      J.col(m.groupIndex).head<3>() -= m.multiplier * w.cross(X.translation());
      J.col(m.groupIndex).tail<3>() += m.multiplier * w;
    }
    m.apply(q, X);
    X = X * s.C;
  }
  X_WT = X;
  const Eigen::Vector3d p = X.translation();
  for (int i = 0; i < dof(); ++i) J.col(i).head<3>() += J.col(i).tail<3>().cross(p);
}

void PlanningGroup::movingLinkPoses(const double* q, Eigen::Isometry3d* X_WL) const {
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    const Step& s = steps_[i];
    // A static parent's pose is already folded into X_PJ.
    X_WL[i] = s.parentSlot >= 0 ? X_WL[s.parentSlot] * s.X_PJ : s.X_PJ;
    if (s.motion.type != JointType::Fixed) s.motion.apply(q, X_WL[i]);
  }
}

}  // namespace rearrange::robot
