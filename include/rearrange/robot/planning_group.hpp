#pragma once
/// @file
/// A planning group: a subset of a robot's joints (e.g. the 7 joints of one arm) that lie on the
/// chain from a base link to a tip link, with every other joint held at a fixed value. Gives the
/// group's limits, the tip pose and its Jacobian, and the poses of every link the group moves,
/// all computed from precomputed fixed transforms without allocation (collision checking and IK
/// call these millions of times).
///
/// Frames: W is the robot's root link frame; T is the tip link frame (for the SDA10F planning
/// group, the gripper TCP frame G, link `arm_left_tcp`). Angles in radians, lengths in metres.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "rearrange/core/rng.hpp"
#include "rearrange/robot/robot_model.hpp"

namespace rearrange::robot {

/// Group configuration: one value per group joint, in the group's joint order.
using GroupConfiguration = Eigen::VectorXd;
/// The 6 x dof geometric Jacobian of the tip: rows 0-2 the linear velocity of the tip origin,
/// rows 3-5 the angular velocity, both in W.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// @brief A planning group: the movable joints on the chain from a base link to a tip link, every
/// other joint held fixed; limits, tip pose, Jacobian and link poses without allocation.
class PlanningGroup {
 public:
  /// @param model the robot (shared, immutable).
  /// @param baseLink, tipLink the chain; tipLink must be baseLink or below it.
  /// @param jointNames the group's joints in order; each must be a movable, non-mimic joint on
  ///        the chain. Empty: every such joint of the chain, from base to tip.
  /// @param fixedConfiguration full joint vector (RobotModel::configuration()) giving the values
  ///        of every joint outside the group.
  /// @throws Error(Robot, name) for a broken chain: an unknown base or tip link, a tip not below
  ///         the base, an unknown joint, a joint not on the chain, a fixed, mimic or repeated
  ///         joint; Error(Robot, model's source) for a chain of no movable joint at all;
  ///         Error(InvalidArgument, "fixedConfiguration") for a vector of the wrong size.
  PlanningGroup(std::shared_ptr<const RobotModel> model, const std::string& baseLink,
                const std::string& tipLink, const std::vector<std::string>& jointNames,
                const Eigen::VectorXd& fixedConfiguration);

  const RobotModel& model() const { return *model_; }
  const std::shared_ptr<const RobotModel>& modelPtr() const { return model_; }
  int dof() const { return static_cast<int>(jointIndices_.size()); }
  int baseLink() const { return baseLink_; }
  int tipLink() const { return tipLink_; }
  const std::vector<std::string>& jointNames() const { return jointNames_; }
  /// Indices into RobotModel::joints() of the group's joints.
  const std::vector<int>& jointIndices() const { return jointIndices_; }
  /// Position limits (rad or m; continuous joints: [-pi, pi]) and velocity limits (rad/s, m/s).
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& velocity() const { return velocity_; }
  /// The full joint vector the group was built with (group joints at their values there).
  const Eigen::VectorXd& fixedConfiguration() const { return fixed_; }

  /// True when q has dof() finite values within [lower - tolerance, upper + tolerance].
  bool withinLimits(const GroupConfiguration& q, double tolerance = 0.0) const;
  /// q clamped into the limits.
  GroupConfiguration clamp(const GroupConfiguration& q) const;
  /// A configuration drawn uniformly within the limits.
  GroupConfiguration sample(Rng& rng) const;
  /// The full joint vector: the fixed configuration with the group joints set from q.
  /// @throws Error(InvalidArgument, "q") when q.size() != dof().
  Eigen::VectorXd fullConfiguration(const GroupConfiguration& q) const;
  /// The group values of a full joint vector.
  GroupConfiguration groupConfiguration(const Eigen::VectorXd& full) const;

  /// X_WT, the tip pose. `q` points at dof() values.
  Eigen::Isometry3d tipPose(const double* q) const;
  Eigen::Isometry3d tipPose(const GroupConfiguration& q) const;
  /// X_WT and its Jacobian J (resized to 6 x dof() on first use, then not reallocated).
  void tipPoseAndJacobian(const double* q, Eigen::Isometry3d& X_WT, Jacobian& J) const;

  /// False when no configuration within the limits can put the tip origin at p_W: it is farther
  /// from the first group joint's origin than the chain's length (a bound, not an exact test).
  bool mayReach(const Eigen::Vector3d& p_W) const;

  /// Links whose pose depends on the group's joints (the subtrees below them), in link order.
  const std::vector<int>& movingLinks() const { return movingLinks_; }
  /// Every other link: they do not move when the group does.
  const std::vector<int>& staticLinks() const { return staticLinks_; }
  /// X_WL of every link at the fixed configuration (exact for static links).
  const std::vector<Eigen::Isometry3d>& fixedLinkPoses() const { return fixedPoses_; }
  /// Writes X_WL of movingLinks()[i] into X_WL[i] for group configuration `q` (dof() values).
  /// No allocation; safe to call from several threads.
  void movingLinkPoses(const double* q, Eigen::Isometry3d* X_WL) const;

 private:
  /// A joint's motion as a function of the group configuration.
  struct Motion {
    JointType type = JointType::Fixed;  ///< Fixed: the value is folded into the fixed transforms
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    int axisIndex = -1;     ///< 0, 1, 2 when axis is +-x, +-y, +-z (fast path), else -1
    double axisSign = 1.0;  ///< the sign of that coordinate axis
    int groupIndex = -1;
    double multiplier = 1.0, offset = 0.0;  ///< value = multiplier * q[groupIndex] + offset

    Motion() = default;
    Motion(const Joint& joint, int groupIndex, double multiplier, double offset);
    /// X <- X * motion(value(q)), in place.
    void apply(const double* q, Eigen::Isometry3d& X) const;
  };
  /// One joint of the moving subtree: X_child = X_parent * X_PJ * motion.
  struct Step {
    int parentSlot;          ///< index into the moving-link output; -1: parent is static
    Eigen::Isometry3d X_PJ;  ///< for a static parent: X_WP * X_PJ
    Motion motion;
  };
  /// The chain to the tip as X_WT = X_first * prod_i (motion_i * C_i).
  struct ChainStep {
    Motion motion;
    Eigen::Isometry3d C;  ///< fixed transform from this joint's child frame to the next joint frame
  };

  std::shared_ptr<const RobotModel> model_;
  int baseLink_ = 0, tipLink_ = 0;
  std::vector<std::string> jointNames_;
  std::vector<int> jointIndices_;
  Eigen::VectorXd lower_, upper_, velocity_, fixed_;
  std::vector<int> movingLinks_, staticLinks_;
  std::vector<Eigen::Isometry3d> fixedPoses_;
  std::vector<Step> steps_;
  Eigen::Isometry3d chainStart_ = Eigen::Isometry3d::Identity();
  std::vector<ChainStep> chain_;
  double reach_ = 0.0;  ///< bound on the tip's distance from chainStart_'s origin
};

}  // namespace rearrange::robot
