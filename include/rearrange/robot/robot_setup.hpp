#pragma once
/// @file
/// The robot as the planners use it, read from a planning description file (JSON, e.g.
/// data/robots/sda10f.planning.json): the URDF, the planning group (base link, tip link, joints),
/// the fixed values of every other joint, the home configuration and the allowed-collision pairs.
///
/// File format (paths relative to the file):
///   {
///     "urdf": "sda10f.urdf",                         // unless the caller gives the URDF
///     "package_paths": ["..."],                       // optional, for package:// meshes
///     "group": {"base_link": "base_link", "tip_link": "arm_left_tcp",
///               "joints": ["arm_left_joint_1_s", ...]},
///     "fixed_joints": {"torso_joint_b1": 0.0, ...},   // joints not listed are 0
///     "home": {"arm_left_joint_1_s": 0.5, ...},       // every group joint, rad or m
///     "allowed_collisions": [["link_a", "link_b"], ...]  // optional
///   }
/// Unknown keys are ignored (e.g. notes on how the allowed pairs were computed).

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/robot/planning_group.hpp"
#include "rearrange/robot/robot_model.hpp"

namespace rearrange::robot {

/// The robot as the planners use it: model, planning group, home and allowed-collision pairs, read
/// from a planning description.
struct RobotSetup {
  std::string source;  ///< the planning description file
  std::shared_ptr<const RobotModel> model;
  std::shared_ptr<const PlanningGroup> group;
  GroupConfiguration home;  ///< in group joint order
  std::vector<std::pair<std::string, std::string>> allowedCollisions;

  /// Reads the planning description at `path`, then its URDF (package:// meshes searched in the
  /// file's package_paths, then in `packageDirs`). A non-empty `urdf` is the URDF to load
  /// instead of the file's "urdf" (which it then need not have): a scene names its robot's URDF,
  /// and that is the one the planners use.
  /// @throws Error(Io, path) for an unreadable file; Error(Parse, path) for malformed JSON;
  ///         Error(Schema, path) for a missing or mistyped field, a home joint missing, or a home
  ///         outside the joint limits; Error(NonFinite, path) for a NaN or infinite value;
  ///         Error(UnknownName, name) for an unknown joint in fixed_joints or link in
  ///         allowed_collisions; Error(Robot, name) for a broken planning chain (PlanningGroup);
  ///         the URDF's own errors (RobotModel::loadUrdf).
  static RobotSetup load(const std::string& path, const std::vector<std::string>& packageDirs = {},
                         const std::string& urdf = "");
};

}  // namespace rearrange::robot
