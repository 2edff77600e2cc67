// The JSON planning description (robot/robot_setup.hpp has the format), read with the same
// JsonReader as the scene, problem and plan files: unknown keys are errors, and every error names
// the file and the JSON path.

#include <filesystem>

#include "planning_description.hpp"
#include "rearrange/robot/joint_limits.hpp"
#include "world/json_reader.hpp"

namespace rearrange::robot {

namespace {

std::map<std::string, double> jointValues(const world::JsonReader& object) {
  if (!object.json().is_object())
    object.fail(ErrorKind::Schema, "expected an object of joint values (name: rad or m)");
  std::map<std::string, double> values;
  for (auto it = object.json().begin(); it != object.json().end(); ++it)
    values[it.key()] = object.field(it.key()).number();
  return values;
}

}  // namespace

PlanningDescription readPlanningJson(const std::string& path) {
  const nlohmann::json document = world::readJsonFile(path);
  const world::JsonReader root(document, path);
  root.allowOnly({"description", "urdf", "package_paths", "group", "fixed_joints", "home",
                  "acceleration_limits", "allowed_collisions", "allowed_collisions_source"});
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  auto resolve = [&](const std::string& p) {
    return std::filesystem::path(p).is_relative() ? (dir / p).lexically_normal().string() : p;
  };

  PlanningDescription d;
  d.source = path;
  if (const auto urdf = root.optionalField("urdf")) d.urdf = resolve(urdf->string());
  if (const auto packages = root.optionalField("package_paths"))
    for (const world::JsonReader& p : packages->elements())
      d.packagePaths.push_back(resolve(p.string()));

  const world::JsonReader group = root.field("group");
  group.allowOnly({"name", "base_link", "tip_link", "joints"});
  d.groupName = group.has("name") ? group.field("name").string() : "arm";
  d.baseLink = group.field("base_link").string();
  d.tipLink = group.field("tip_link").string();
  const world::JsonReader joints = group.field("joints");
  for (const world::JsonReader& j : joints.elements()) d.joints.push_back(j.string());
  if (d.joints.empty()) joints.fail(ErrorKind::Schema, "the group needs at least one joint");

  if (const auto fixed = root.optionalField("fixed_joints")) d.fixedJoints = jointValues(*fixed);
  d.home = jointValues(root.field("home"));
  if (const auto limits = root.optionalField("acceleration_limits")) {
    if (!limits->json().is_object())
      limits->fail(ErrorKind::Schema, "expected an object of joint accelerations (name: rad/s^2)");
    for (auto it = limits->json().begin(); it != limits->json().end(); ++it)
      d.accelerationLimits[it.key()] =
          limits->field(it.key()).number(kMinJointRate, kMaxJointRate);
  }

  if (const auto pairs = root.optionalField("allowed_collisions")) {
    for (const world::JsonReader& pair : pairs->elements()) {
      const std::vector<world::JsonReader> links = pair.elements();
      if (links.size() != 2)
        pair.fail(ErrorKind::Schema, "an allowed-collision pair names two links, [link, link]");
      d.allowedCollisions.push_back({links[0].string(), links[1].string(), ""});
    }
  }
  return d;
}

}  // namespace rearrange::robot
