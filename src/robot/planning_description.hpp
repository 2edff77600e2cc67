#pragma once
/// @file
/// Internal header (src/, not installed): a planning description as its file states it, before
/// the URDF is read. The JSON and SRDF readers produce one; RobotSetup::load builds the robot from
/// it, so both formats are checked by the same code.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/robot/robot_model.hpp"
#include "rearrange/world/scene.hpp"

namespace rearrange::robot {

/// What an SRDF states beyond the JSON file's fields: groups, named states and end effectors,
/// which need the URDF to become a planning group, a home and fixed joint values (resolveSrdf()).
/// Each element keeps its line, for the errors found then.
struct SrdfContents {
  struct Group {
    std::string name;
    int line = 0;
    std::vector<std::string> links, joints, subgroups;
    std::vector<std::pair<std::string, std::string>> chains;  ///< (base_link, tip_link)
  };
  struct State {
    std::string name, group;
    int line = 0;
    std::vector<std::pair<std::string, double>> values;  ///< (joint, rad or m), as written
  };
  struct EndEffector {
    std::string name, group, parentLink, parentGroup;
    int line = 0;
  };
  std::vector<Group> groups;
  std::vector<State> states;
  std::vector<EndEffector> endEffectors;
  std::map<std::string, int> passiveJoints;  ///< joint name -> line
  /// The links each enable_collisions names, with its line (the pairs act in readSrdf()).
  std::vector<std::pair<std::string, int>> enabledLinks;
  /// The virtual joint's child link ("" without one), name, type and line.
  std::string virtualJointChild, virtualJointName, virtualJointType;
  int virtualJointLine = 0;
};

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
  /// Set for an SRDF: the group, joints and home above are then filled by resolveSrdf().
  std::optional<SrdfContents> srdf;
  /// For an SRDF, "line N: <group name=\"G\">" of the planning group and of its home state
  /// (resolveSrdf()): the checks made on them afterwards name the element, as the reader's do.
  std::string groupElement, homeElement;
  /// For an SRDF, "line N: <group_state name=\"S\">" of the state that holds each of
  /// fixedJoints: a conflict of their values names it (it named the planning group).
  std::map<std::string, std::string> fixedJointElements;
};

/// Reads a JSON planning description (robot/robot_setup.hpp has the format).
/// @throws Error(Io) for an unreadable file, Error(Parse) for malformed JSON, Error(Schema) for a
///         missing, mistyped or unknown field, Error(NonFinite) for a number out of range.
PlanningDescription readPlanningJson(const std::string& path);

/// Reads an SRDF planning description (robot/srdf.hpp has the subset read).
/// @throws Error(Io) for an unreadable file, Error(Parse) for malformed XML, Error(Schema) for a
///         missing or unsupported element or attribute, Error(NonFinite) for a bad joint value.
PlanningDescription readSrdf(const std::string& path);

/// Fills `d`'s group name, base and tip links, joints, home and fixed joints from its SRDF
/// contents, for `model` and the choices of `robot` (group, home state, other groups' states).
/// `tip` is the planning tip when not empty (the scene's TCP frame); otherwise the end effector's
/// parent link, else the chain's tip. robot/srdf.hpp has the rules.
/// @throws Error(Schema, d.source) naming the element's line for a subgroup cycle, an unknown
///         group or state, a group whose joints are not one chain, a state value for a fixed
///         joint, two values of one joint; Error(UnknownName, d.source) for a link or joint the
///         URDF does not have.
void resolveSrdf(PlanningDescription& d, const RobotModel& model, const world::RobotFiles& robot,
                 const std::string& tip);

}  // namespace rearrange::robot
