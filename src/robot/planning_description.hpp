#pragma once
/// @file
/// Internal header (src/, not installed): a planning description as its file states it, before
/// the URDF is read. The JSON and SRDF readers produce one; RobotSetup::load builds the robot from
/// it, so both formats are checked by the same code.

#include <map>
#include <string>
#include <vector>

namespace rearrange::robot {

/// The contents of a planning description file (JSON or SRDF), names not yet checked against the
/// URDF.
struct PlanningDescription {
  std::string source;                     ///< the file
  std::string urdf;                       ///< the URDF's path, "" when the file names none
  std::vector<std::string> packagePaths;  ///< absolute
  std::string groupName;
  std::string baseLink, tipLink;
  std::vector<std::string> joints;  ///< empty: every movable joint of the chain
  std::map<std::string, double> fixedJoints;
  std::map<std::string, double> home;
  /// Acceleration limits by joint name (JSON only; robot/joint_limits.hpp), each > 0.
  std::map<std::string, double> accelerationLimits;
  /// Allowed-collision pairs (link, link, reason; the reason may be "").
  struct Pair {
    std::string link1, link2, reason;
  };
  std::vector<Pair> allowedCollisions;
};

/// Reads a JSON planning description (robot/robot_setup.hpp has the format).
/// @throws Error(Io) for an unreadable file, Error(Parse) for malformed JSON, Error(Schema) for a
///         missing, mistyped or unknown field, Error(NonFinite) for a number out of range.
PlanningDescription readPlanningJson(const std::string& path);

/// Reads an SRDF planning description (robot/srdf.hpp has the subset read).
/// @throws Error(Io) for an unreadable file, Error(Parse) for malformed XML, Error(Schema) for a
///         missing or unsupported element or attribute, Error(NonFinite) for a bad joint value.
PlanningDescription readSrdf(const std::string& path);

}  // namespace rearrange::robot
