#pragma once
/// @file
/// The robot as the planners use it, read from a planning description file: the URDF, the
/// planning group (base link, tip link, joints), the fixed values of every other joint, the home
/// configuration and the allowed-collision pairs. Two formats, chosen by the file's extension:
/// `.srdf` is MoveIt's SRDF (robot/srdf.hpp), anything else the JSON below.
///
/// JSON format (paths relative to the file):
///   {
///     "description": "...",                          // optional, free text
///     "urdf": "sda10f.urdf",                         // unless the caller gives the URDF
///     "package_paths": ["..."],                       // optional, for package:// meshes
///     "group": {"name": "arm_left",                  // name optional
///               "base_link": "base_link", "tip_link": "arm_left_tcp",
///               "joints": ["arm_left_joint_1_s", ...]},
///     "fixed_joints": {"torso_joint_b1": 0.0, ...},   // joints not listed are 0
///     "home": {"arm_left_joint_1_s": 0.5, ...},       // every group joint, rad or m
///     "acceleration_limits": {"arm_left_joint_1_s": 3.0, ...},  // optional, rad/s^2 or m/s^2
///     "allowed_collisions": [["link_a", "link_b"], ...],  // optional
///     "allowed_collisions_source": "..."              // optional, how the pairs were computed
///   }
/// Any other key is an error (a typo such as "alowed_collisions" would otherwise load no pairs).
/// `acceleration_limits` are read by robot::JointLimits::load() (robot/joint_limits.hpp), for
/// timing, where no joint_limits.yaml gives them; RobotSetup::load() checks only that each is > 0.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/robot/joint_limits.hpp"
#include "rearrange/robot/planning_group.hpp"
#include "rearrange/robot/robot_model.hpp"
#include "rearrange/world/scene.hpp"

namespace rearrange::robot {

/// The robot as the planners use it: model, planning group, home and allowed-collision pairs, read
/// from a planning description.
struct RobotSetup {
  std::string source;     ///< the planning description file
  std::string groupName;  ///< the planning group's name ("arm" when the file names none)
  std::shared_ptr<const RobotModel> model;
  std::shared_ptr<const PlanningGroup> group;
  GroupConfiguration home;  ///< in group joint order
  std::vector<std::pair<std::string, std::string>> allowedCollisions;
  /// Why each pair of allowedCollisions is allowed, in the same order: an SRDF's `reason`
  /// ("Adjacent", "Never", ...), "" when the file gives none (JSON).
  std::vector<std::string> allowedCollisionReasons;

  /// Reads the planning description at `path` (SRDF if it ends in `.srdf`, else JSON), then its
  /// URDF (package:// meshes searched in the file's package_paths, then in `packageDirs`). A
  /// non-empty `urdf` is the URDF to load instead of the file's "urdf" (which it then need not
  /// have; an SRDF's URDF is otherwise the `.urdf` file of the same stem beside it): a scene names
  /// its robot's URDF, and that is the one the planners use.
  /// @throws Error(Io, path) for an unreadable file; Error(Parse, path) for malformed JSON or
  ///         XML; Error(Schema, path) for a missing, mistyped or unknown field or element, a home
  ///         joint missing, or a home outside the joint limits; Error(NonFinite, path) for a NaN
  ///         or infinite value; Error(UnknownName, name) for an unknown joint in the fixed joints
  ///         or link in the allowed collisions; Error(Robot, name) for a broken planning chain
  ///         (PlanningGroup); the URDF's own errors (RobotModel::loadUrdf).
  static RobotSetup load(const std::string& path, const std::vector<std::string>& packageDirs = {},
                         const std::string& urdf = "");

  /// As load() above for a scene's robot: `robot.planning` read with `robot.urdf` (if not empty)
  /// and `robot.packagePaths`, its TCP frame added to the URDF's model as the planning tip, and
  /// an SRDF's group, home state and other groups' states chosen as `robot` says
  /// (robot/srdf.hpp). `robot.home` and `robot.jointLimits` are the caller's to apply
  /// (applyHomeOf(); `home` is empty when robot.home stands for a missing home state).
  /// @throws Error as load() above; Error(Schema, planning) for a group or state chosen by name
  ///         with a JSON planning file, or for an SRDF's choices (resolveSrdf, robot/srdf.hpp);
  ///         Error(UnknownName, planning) for a TCP on a link the URDF does not have;
  ///         Error(Robot, planning) for a TCP frame name the URDF already has.
  static RobotSetup load(const world::RobotFiles& robot);

  /// The home of `scene`'s robot.home, if it gives one, in group joint order.
  /// @throws Error(Schema, scene.source) "robot.home: ..." for a count other than the group's
  ///         joints, naming them, or a value outside its joint's limits; nothing is changed then.
  void applyHomeOf(const world::Scene& scene);

  /// The planning file of `scene`'s robot: `source`, or the scene's robot.planning when the setup
  /// was read without one.
  const std::string& planningFileOf(const world::Scene& scene) const {
    return source.empty() ? scene.robot.planning : source;
  }

  /// The joint limits of `scene`'s robot (JointLimits::load(): its robot.joint_limits, else
  /// planningFileOf(scene)'s), read as every command that reads the scene reads them: `robot SCENE` and
  /// `--check` did not, and said nothing of a joint_limits.yaml every other command refused.
  /// @throws Error(kind, scene.source) "robot.joint_limits: ..." or "its robot's joint limits:
  ///         ..." with the error of JointLimits::load().
  JointLimits jointLimitsOf(const world::Scene& scene) const;
};

}  // namespace rearrange::robot
