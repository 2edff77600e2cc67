#include "rearrange/robot/robot_setup.hpp"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"

namespace rearrange::robot {

namespace {

using nlohmann::json;

/// Field access that names the file and the field in its errors.
class Fields {
 public:
  explicit Fields(std::string source) : source_(std::move(source)) {}

  const json& member(const json& object, const std::string& key, const std::string& where) const {
    if (!object.is_object()) fail(where + " must be an object");
    const auto it = object.find(key);
    if (it == object.end())
      fail("missing field '" + (where.empty() ? key : where + "." + key) + "'");
    return *it;
  }
  std::string string(const json& value, const std::string& what) const {
    if (!value.is_string()) fail(what + " must be a string");
    return value.get<std::string>();
  }
  double number(const json& value, const std::string& what) const {
    if (!value.is_number()) fail(what + " must be a number");
    const double v = value.get<double>();
    if (!std::isfinite(v)) throw Error(ErrorKind::NonFinite, source_, what + " is not finite");
    return v;
  }
  std::vector<std::string> strings(const json& value, const std::string& what) const {
    if (!value.is_array()) fail(what + " must be an array of strings");
    std::vector<std::string> out;
    for (const json& v : value) out.push_back(string(v, what + " entry"));
    return out;
  }
  std::map<std::string, double> numbers(const json& value, const std::string& what) const {
    if (!value.is_object()) fail(what + " must be an object of joint values");
    std::map<std::string, double> out;
    for (auto it = value.begin(); it != value.end(); ++it)
      out[it.key()] = number(it.value(), what + "." + it.key());
    return out;
  }
  [[noreturn]] void fail(const std::string& reason) const {
    throw Error(ErrorKind::Schema, source_, reason);
  }

 private:
  std::string source_;
};

}  // namespace

RobotSetup RobotSetup::load(const std::string& path, const std::vector<std::string>& packageDirs,
                            const std::string& urdf) {
  const std::string text = readTextFile(path);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw Error(ErrorKind::Parse, path, std::string("malformed JSON: ") + e.what());
  }
  const Fields f(path);
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  auto resolve = [&](const std::string& p) {
    return std::filesystem::path(p).is_relative() ? (dir / p).lexically_normal().string() : p;
  };

  RobotSetup setup;
  setup.source = path;
  std::vector<std::string> packages;
  if (root.is_object() && root.contains("package_paths"))
    for (const std::string& p : f.strings(root["package_paths"], "package_paths"))
      packages.push_back(resolve(p));
  packages.insert(packages.end(), packageDirs.begin(), packageDirs.end());
  auto model = std::make_shared<const RobotModel>(RobotModel::loadUrdf(
      urdf.empty() ? resolve(f.string(f.member(root, "urdf", ""), "urdf")) : urdf, packages));
  setup.model = model;

  const json& group = f.member(root, "group", "");
  const std::string base = f.string(f.member(group, "base_link", "group"), "group.base_link");
  const std::string tip = f.string(f.member(group, "tip_link", "group"), "group.tip_link");
  const std::vector<std::string> joints =
      f.strings(f.member(group, "joints", "group"), "group.joints");
  if (joints.empty()) f.fail("group.joints is empty");
  std::map<std::string, double> fixed;
  if (root.contains("fixed_joints")) fixed = f.numbers(root["fixed_joints"], "fixed_joints");
  setup.group =
      std::make_shared<const PlanningGroup>(model, base, tip, joints, model->configuration(fixed));

  const std::map<std::string, double> home = f.numbers(f.member(root, "home", ""), "home");
  setup.home.resize(setup.group->dof());
  for (int i = 0; i < setup.group->dof(); ++i) {
    const auto it = home.find(joints[i]);
    if (it == home.end()) f.fail("home has no value for group joint '" + joints[i] + "'");
    setup.home[i] = it->second;
  }
  for (const auto& [name, value] : home)
    if (std::find(joints.begin(), joints.end(), name) == joints.end())
      f.fail("home names '" + name + "', which is not a group joint");
  if (!setup.group->withinLimits(setup.home)) f.fail("home is outside the joint limits");

  if (root.contains("allowed_collisions")) {
    const json& pairs = root["allowed_collisions"];
    if (!pairs.is_array()) f.fail("allowed_collisions must be an array of [link, link] pairs");
    for (const json& pair : pairs) {
      const std::vector<std::string> links = f.strings(pair, "allowed_collisions entry");
      if (links.size() != 2) f.fail("an allowed_collisions entry must name two links");
      model->linkIndex(links[0]);
      model->linkIndex(links[1]);
      setup.allowedCollisions.emplace_back(links[0], links[1]);
    }
  }
  return setup;
}

}  // namespace rearrange::robot
