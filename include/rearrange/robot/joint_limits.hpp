#pragma once
/// @file
/// Velocity and acceleration limits of a robot's joints, for timing its motions
/// (trajectory/joint_trajectory.hpp). A URDF gives velocity limits but no acceleration limits;
/// MoveIt reads both from a `joint_limits.yaml` in the robot's configuration, and so does this.
///
/// @par Where each joint's limits come from
/// JointLimits::load() resolves them joint by joint:
/// - **velocity**: the URDF's `<limit velocity>`, or the YAML file's `max_velocity` where it is
///   lower (or the URDF gives none);
/// - **acceleration**: the YAML file's `max_acceleration`; else the planning JSON file's
///   `acceleration_limits` (robot/robot_setup.hpp); else kDefaultAcceleration.
///
/// The YAML file is `joint_limits.yaml` in the directory of the planning description file (the
/// JSON file or the SRDF), where MoveIt's setup assistant writes it beside the SRDF; without one,
/// the other two sources apply.
///
/// @par joint_limits.yaml (MoveIt's format)
/// @code{.yaml}
/// joint_limits:
///   arm_left_joint_1_s:
///     has_velocity_limits: true       # max_velocity applies only when this is true
///     max_velocity: 2.0               # rad/s (m/s for a prismatic joint), > 0
///     has_acceleration_limits: true   # max_acceleration applies only when this is true
///     max_acceleration: 4.0           # rad/s^2 (m/s^2), > 0
/// default_velocity_scaling_factor: 0.1      # optional, not used: the caller gives the scales
/// default_acceleration_scaling_factor: 0.1  # optional, not used
/// @endcode
/// Every key names a joint of the URDF. MoveIt's other per-joint keys (`has_position_limits`,
/// `min_position`, `max_position`, `has_jerk_limits`, `max_jerk`, `has_effort_limits`,
/// `max_effort`, `angle_wraparound`) are checked and not used: positions are limited by the URDF,
/// the timing has no jerk or effort limits, and `angle_wraparound: true` is refused on a joint
/// that is not continuous. A limit given with its flag false is still never negative. Any other
/// key is an error. A mimic joint's limits bound its master's, divided by |multiplier| (it moves
/// with the master and is not timed itself).

#include <Eigen/Core>
#include <string>

#include "rearrange/robot/robot_model.hpp"

namespace rearrange::robot {

/// The acceleration limit (rad/s^2, or m/s^2 for a prismatic joint) of a joint no file gives one
/// for, chosen for the SDA10F. Yaskawa publishes no joint accelerations for it, and
/// ROS-Industrial's MoveIt configurations of the SDA10F family set `has_acceleration_limits:
/// false` for every joint, leaving MoveIt's iterative parabolic parameterisation at its fallback of
/// 1 rad/s^2; Universal Robots' MoveIt configuration calls 5 to 10 rad/s^2 conservative for its
/// lighter arms. 3 rad/s^2 brings each SDA10F joint to its URDF velocity limit (2.27 to
/// 6.98 rad/s) in 0.76 to 2.3 s, gentle for an industrial arm carrying up to 10 kg; a user with
/// the robot's real limits writes them in a joint_limits.yaml.
inline constexpr double kDefaultAcceleration = 3.0;

/// The range of every velocity limit (rad/s or m/s) and acceleration limit (rad/s^2 or m/s^2) a
/// file gives (a URDF's `<limit velocity>`, the planning file's `acceleration_limits`,
/// joint_limits.yaml): within it every timed move lasts a finite time. A positive 4.9e-324 timed
/// a move as infinitely long, and `export` wrote a trajectory of infinite times, exit 0.
inline constexpr double kMinJointRate = 1e-6;
inline constexpr double kMaxJointRate = 1e6;

/// @brief Velocity and acceleration limits of every joint of a robot (see the file comment).
struct JointLimits {
  /// Per RobotModel::joints() entry (rad/s or m/s); 0 where there is none, and for fixed joints.
  Eigen::VectorXd velocity;
  /// Per RobotModel::joints() entry (rad/s^2 or m/s^2); > 0 for every movable joint, 0 for fixed.
  Eigen::VectorXd acceleration;
  /// The joint_limits.yaml read, "" when there was none.
  std::string yamlFile;

  /// The limits of `model`'s joints for the planning description file `planningFile` (JSON, or
  /// SRDF if it ends in `.srdf`), from the sources of the file comment.
  /// @throws Error(Io, yaml) for a joint_limits.yaml that cannot be read; Error(Parse, yaml) for
  ///         malformed YAML; Error(Schema, yaml) for a missing `joint_limits` map, an unknown key,
  ///         a flag that is not true or false, or a limit that is missing, not a number or not
  ///         positive; Error(NonFinite, yaml) for an infinite or NaN limit;
  ///         Error(UnknownName, file) for a joint the URDF does not have, in the YAML or in the
  ///         planning file's `acceleration_limits`; the errors of RobotSetup::load() for a
  ///         malformed planning JSON file. Messages name the file and, for YAML, the line.
  /// A non-empty `yaml` is the joint_limits.yaml to read instead (a scene's robot
  /// "joint_limits"), which must then exist.
  static JointLimits load(const RobotModel& model, const std::string& planningFile,
                          const std::string& yaml = "");
};

/// The joint_limits.yaml JointLimits::load() reads for `planningFile` (whether or not it exists):
/// `joint_limits.yaml` in the file's directory.
std::string jointLimitsYamlPath(const std::string& planningFile);

}  // namespace rearrange::robot
