// Joint velocity and acceleration limits (robot/joint_limits.hpp): MoveIt's joint_limits.yaml read
// with yaml-cpp, which stays behind this file.

#include "rearrange/robot/joint_limits.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "planning_description.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/core/text_encoding.hpp"
#include "rearrange/core/xml_bounds.hpp"
#include "rearrange/robot/srdf.hpp"
#include "world/text.hpp"

namespace rearrange::robot {

namespace {

/// A limit of one joint of the YAML file, where its has_*_limits flag is true.
struct YamlLimit {
  bool has = false;
  double value = 0.0;
};
struct YamlJoint {
  YamlLimit velocity, acceleration;
};

/// Reads the joint_limits.yaml at `path`; errors name the file and the line.
class JointLimitsYaml {
 public:
  JointLimitsYaml(const RobotModel& model, std::string path)
      : model_(model), path_(std::move(path)) {}

  std::vector<std::pair<int, YamlJoint>> read() const {
    // Const, so that looking up a missing key does not add it.
    const YAML::Node root = [&] {
      try {
        // Every document is read: a second one (after "---") was ignored without a word.
        const std::string text = readTextFile(path_);
        // yaml-cpp reads a NUL byte of UTF-8 text as an escape ("unknown escape character").
        // UTF-16 and UTF-32, which YAML allows, hold NUL bytes by design.
        if (const std::size_t nul = text.find('\0');
            nul != std::string::npos && wideEncodingProblem(text, "").empty())
          throw Error(ErrorKind::Parse, path_,
                      "line " + std::to_string(lineAt(text, nul)) +
                          ": a NUL byte (a YAML file holds text only)");
        const std::vector<YAML::Node> documents = YAML::LoadAll(text);
        if (documents.size() > 1)
          throw Error(ErrorKind::Schema, path_,
                      "holds " + std::to_string(documents.size()) +
                          " YAML documents; a joint_limits.yaml is one");
        return documents.empty() ? YAML::Node() : documents.front();
      } catch (const YAML::DeepRecursion& e) {  // its message is "bad file"
        throw Error(ErrorKind::Parse, path_,
                    at(e.mark) + "the YAML nests too deep (joint_limits.yaml nests 3 levels)");
      } catch (const YAML::Exception& e) {
        throw Error(ErrorKind::Parse, path_, at(e.mark) + e.msg);
      }
    }();
    if (!root.IsMap() || !root["joint_limits"])
      fail(root, "expected a map with a 'joint_limits' map of joint names (MoveIt's format)");
    std::vector<std::pair<int, YamlJoint>> joints;
    checkUniqueKeys(root, "");
    for (const auto& entry : root) {
      const std::string key = scalar(entry.first);
      if (key == "default_velocity_scaling_factor" ||
          key == "default_acceleration_scaling_factor") {
        // Not used (timing takes its own scales), but held to MoveIt's meaning: in (0, 1].
        double factor = 0.0;
        if (!isNumber(entry.second) || !YAML::convert<double>::decode(entry.second, factor) ||
            !(factor > 0.0 && factor <= 1.0))
          fail(entry.second, key + ": expected a number in (0, 1]");
        continue;
      }
      if (key != "joint_limits")
        fail(entry.first, "unknown key '" + key +
                              "' (known: joint_limits, default_velocity_scaling_factor, "
                              "default_acceleration_scaling_factor)");
      if (!entry.second.IsMap()) fail(entry.second, "joint_limits: expected a map of joint names");
      checkUniqueKeys(entry.second, "joint_limits: ");
      for (const auto& joint : entry.second) {
        const std::string name = scalar(joint.first);
        const int index = model_.findJoint(name);
        if (index < 0)
          throw Error(ErrorKind::UnknownName, path_,
                      at(joint.first.Mark()) + "joint_limits: '" + name +
                          "' is not a joint of the robot (" + model_.source() + ")");
        joints.emplace_back(index, readJoint(model_.joint(index), joint.second));
      }
    }
    return joints;
  }

 private:
  static std::string at(const YAML::Mark& mark) {
    return mark.is_null() ? "" : "line " + std::to_string(mark.line + 1) + ": ";
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& reason,
                         ErrorKind kind = ErrorKind::Schema) const {
    throw Error(kind, path_, at(node.Mark()) + reason);
  }
  std::string scalar(const YAML::Node& node) const {
    if (!node.IsScalar()) fail(node, "expected a name");
    return node.Scalar();
  }
  /// A key given twice in the map `map` is refused, as in every JSON file: yaml-cpp keeps both,
  /// and one was used without a word (the first of a joint's two max_velocity values).
  void checkUniqueKeys(const YAML::Node& map, const std::string& where) const {
    std::set<std::string> keys;
    for (const auto& entry : map)
      if (!keys.insert(scalar(entry.first)).second)
        fail(entry.first, where + "duplicate key '" + entry.first.Scalar() + "'");
  }

  YamlJoint readJoint(const Joint& urdfJoint, const YAML::Node& node) const {
    const std::string where = "joint_limits." + urdfJoint.name;
    if (!node.IsMap()) fail(node, where + ": expected a map of limits");
    checkUniqueKeys(node, where + ": ");
    static const char* const known[] = {
        "has_velocity_limits", "max_velocity", "has_acceleration_limits", "max_acceleration",
        "has_position_limits", "min_position", "max_position",            "has_jerk_limits",
        "max_jerk",            "has_effort_limits", "max_effort",         "angle_wraparound"};
    for (const auto& entry : node) {
      const std::string key = scalar(entry.first);
      if (std::find(std::begin(known), std::end(known), key) == std::end(known)) {
        std::string list;
        for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
        fail(entry.first, where + ": unknown key '" + key + "' (MoveIt's keys: " + list + ")");
      }
    }
    YamlJoint joint;
    joint.velocity = limit(node, where, "has_velocity_limits", "max_velocity", true);
    joint.acceleration = limit(node, where, "has_acceleration_limits", "max_acceleration", true);
    // Timing bounds no jerk or effort (nor does MoveIt's time-optimal parameterisation): each is
    // still a positive number where its flag is true.
    limit(node, where, "has_jerk_limits", "max_jerk", false);
    limit(node, where, "has_effort_limits", "max_effort", false);
    // MoveIt wraps a joint's angle only where it has no bounds: on a limited joint the flag
    // would let a move take the short way round, through its stops.
    if (flag(node, where, "angle_wraparound") && urdfJoint.type != JointType::Continuous)
      fail(node["angle_wraparound"],
           where + ".angle_wraparound: true on a " + toString(urdfJoint.type) +
               " joint; MoveIt wraps continuous joints alone (the URDF bounds this one to [" +
               decimalText(urdfJoint.lower) + ", " + decimalText(urdfJoint.upper) + "])");
    checkPositionLimits(urdfJoint, node, where);
    return joint;
  }

  /// The limit `value` of a joint's map, applied only when its flag `has` is true, as MoveIt
  /// does: then a positive number and, for a `rate` the timing applies (velocity, acceleration),
  /// one within [kMinJointRate, kMaxJointRate]. With the flag false a value given is still a
  /// number and not negative (`max_acceleration: -4` was taken): MoveIt's setup assistant writes
  /// 0 there.
  YamlLimit limit(const YAML::Node& joint, const std::string& where, const char* has,
                  const char* value, bool rate) const {
    YamlLimit limit;
    limit.has = flag(joint, where, has);
    const YAML::Node node = joint[value];
    if (!limit.has) {
      if (node && number(node, where + "." + value) < 0.0)
        fail(node, where + "." + value + ": must not be negative, even with " + has + " false");
      return limit;
    }
    if (!node) fail(joint, where + ": " + has + " is true but there is no " + value);
    limit.value = number(node, where + "." + value);
    if (!(limit.value > 0.0)) fail(node, where + "." + value + ": must be positive");
    if (rate && !(limit.value >= kMinJointRate && limit.value <= kMaxJointRate))
      fail(node,
           where + "." + value + ": " + outOfRange(limit.value, kMinJointRate, kMaxJointRate));
    return limit;
  }

  /// MoveIt's position limits replace the URDF's; plans here keep within the URDF's, so limits
  /// narrower than those are refused (they were taken and ignored: a plan moved the joint past
  /// them). Wider ones change nothing, as a joint never leaves its URDF limits.
  void checkPositionLimits(const Joint& joint, const YAML::Node& node,
                           const std::string& where) const {
    if (!flag(node, where, "has_position_limits")) return;
    double bounds[2] = {0.0, 0.0};
    const char* keys[2] = {"min_position", "max_position"};
    for (int i = 0; i < 2; ++i) {
      const YAML::Node value = node[keys[i]];
      if (!value) fail(node, where + ": has_position_limits is true but there is no " + keys[i]);
      bounds[i] = number(value, where + "." + keys[i]);
    }
    if (!(bounds[0] <= bounds[1]))
      fail(node, where + ": min_position " + decimalText(bounds[0]) + " is above max_position " +
                     decimalText(bounds[1]));
    if (bounds[0] > joint.lower || bounds[1] < joint.upper)
      fail(node, where + ": the position limits [" + decimalText(bounds[0]) + ", " +
                     decimalText(bounds[1]) + "] are narrower than the URDF's [" +
                     decimalText(joint.lower) + ", " + decimalText(joint.upper) +
                     "], which plans keep within; give them in the URDF");
  }

  /// The flag `key` of `map`, false where it is not given.
  bool flag(const YAML::Node& map, const std::string& where, const char* key) const {
    bool value = false;
    const YAML::Node node = map[key];
    if (node && (!plainOr(node, "bool") || !YAML::convert<bool>::decode(node, value)))
      fail(node, where + "." + key + ": expected true or false");
    return value;
  }

  /// `node` as a finite number (a plain scalar, or one tagged !!float or !!int, the latter
  /// digits alone: `!!int 2.5` was read as 2.5).
  double number(const YAML::Node& node, const std::string& what) const {
    double value = 0.0;
    if (!isNumber(node) || !YAML::convert<double>::decode(node, value))
      fail(node, what + ": expected a number");
    if (node.Tag() == "tag:yaml.org,2002:int") {
      const std::string& text = node.Scalar();
      const std::size_t digits = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
      if (digits == text.size() || text.find_first_not_of("0123456789", digits) != std::string::npos)
        fail(node, what + ": '" + text + "' is tagged !!int but is not an integer");
    }
    if (!std::isfinite(value)) fail(node, what + ": not finite", ErrorKind::NonFinite);
    return value;
  }

  /// True when `node` is a scalar written plain or tagged as the YAML type `type` ("bool"): a
  /// string ("2.0" quoted, `!!str 2.0`) is no number or flag to MoveIt, and yaml-cpp read it as
  /// one.
  static bool plainOr(const YAML::Node& node, const char* type) {
    return node.IsScalar() &&
           (node.Tag() == "?" || node.Tag() == std::string("tag:yaml.org,2002:") + type);
  }
  static bool isNumber(const YAML::Node& node) {
    return plainOr(node, "float") || plainOr(node, "int");
  }

  const RobotModel& model_;
  std::string path_;
};

}  // namespace

std::string jointLimitsYamlPath(const std::string& planningFile) {
  return (std::filesystem::absolute(planningFile).parent_path() / "joint_limits.yaml")
      .lexically_normal()
      .string();
}

JointLimits JointLimits::load(const RobotModel& model, const std::string& planningFile,
                              const std::string& yamlFile) {
  const std::size_t n = model.joints().size();
  JointLimits limits;
  limits.velocity = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  limits.acceleration = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < n; ++j) {
    if (!model.joints()[j].movable()) continue;
    limits.velocity[j] = model.joints()[j].velocity;
    limits.acceleration[j] = kDefaultAcceleration;
  }
  // Lowest precedence first, so each source overrides the one before.
  if (!isSrdfPath(planningFile))
    for (const auto& [name, value] : readPlanningJson(planningFile).accelerationLimits) {
      const int j = model.findJoint(name);
      if (j < 0)
        throw Error(ErrorKind::UnknownName, planningFile,
                    "acceleration_limits: '" + name + "' is not a joint of the robot (" +
                        model.source() + ")");
      if (model.joint(j).movable()) limits.acceleration[j] = value;
    }
  const std::string yaml = yamlFile.empty() ? jointLimitsYamlPath(planningFile) : yamlFile;
  // A link to nothing is read (and refused as missing), not taken for no file.
  std::error_code ec;
  if (yamlFile.empty() && !std::filesystem::exists(std::filesystem::symlink_status(yaml, ec)))
    return limits;
  limits.yamlFile = yaml;
  for (const auto& [j, joint] : JointLimitsYaml(model, yaml).read()) {
    if (!model.joint(j).movable()) continue;
    if (joint.velocity.has)
      limits.velocity[j] = limits.velocity[j] > 0.0
                               ? std::min(limits.velocity[j], joint.velocity.value)
                               : joint.velocity.value;
    if (joint.acceleration.has) limits.acceleration[j] = joint.acceleration.value;
  }
  // A mimic joint is not timed itself (no trajectory joint): it moves with its master at
  // |multiplier| times its speed, so its limits bound the master's, as its position limits cut the
  // master's range (PlanningGroup). MoveIt's files give limits for mimic joints too.
  for (std::size_t j = 0; j < n; ++j) {
    const Joint& mimic = model.joints()[j];
    if (mimic.mimicJoint < 0 || mimic.mimicMultiplier == 0.0) continue;
    const auto master = static_cast<Eigen::Index>(mimic.mimicJoint);
    const double factor = std::abs(mimic.mimicMultiplier);
    const auto i = static_cast<Eigen::Index>(j);
    if (limits.velocity[i] > 0.0)
      limits.velocity[master] = limits.velocity[master] > 0.0
                                    ? std::min(limits.velocity[master], limits.velocity[i] / factor)
                                    : limits.velocity[i] / factor;
    limits.acceleration[master] =
        std::min(limits.acceleration[master], limits.acceleration[i] / factor);
  }
  return limits;
}

}  // namespace rearrange::robot
