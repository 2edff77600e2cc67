#include "rearrange/robot/robot_setup.hpp"

#include <algorithm>

#include "planning_description.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/robot/srdf.hpp"
#include "world/text.hpp"

namespace rearrange::robot {

namespace {

/// The robot of a planning description, checked against its URDF.
RobotSetup build(const PlanningDescription& d, const std::vector<std::string>& packageDirs,
                 const std::string& urdf) {
  auto fail = [&](const std::string& reason) { throw Error(ErrorKind::Schema, d.source, reason); };
  RobotSetup setup;
  setup.source = d.source;
  setup.groupName = d.groupName;
  std::vector<std::string> packages = d.packagePaths;
  packages.insert(packages.end(), packageDirs.begin(), packageDirs.end());
  if (urdf.empty() && d.urdf.empty()) fail("missing field 'urdf' (the robot's URDF file)");
  auto model = std::make_shared<const RobotModel>(
      RobotModel::loadUrdf(urdf.empty() ? d.urdf : urdf, packages));
  setup.model = model;

  // As home values are: a fixed joint held outside its limits is a pose the robot cannot take.
  for (const auto& [name, value] : d.fixedJoints) {
    const Joint& joint = model->joint(model->jointIndex(name));
    if (!(value >= joint.lower && value <= joint.upper))
      fail("fixed joint '" + name + "' = " + world::formatNumber(value) +
           " is outside its limits [" + world::formatNumber(joint.lower) + ", " +
           world::formatNumber(joint.upper) + "]");
  }
  setup.group = std::make_shared<const PlanningGroup>(model, d.baseLink, d.tipLink, d.joints,
                                                      model->configuration(d.fixedJoints));
  const std::vector<std::string>& joints = setup.group->jointNames();
  setup.home.resize(setup.group->dof());
  for (int i = 0; i < setup.group->dof(); ++i) {
    const auto it = d.home.find(joints[i]);
    if (it == d.home.end()) fail("home has no value for group joint '" + joints[i] + "'");
    setup.home[i] = it->second;
  }
  for (const auto& [name, value] : d.home)
    if (std::find(joints.begin(), joints.end(), name) == joints.end())
      fail("home names '" + name + "', which is not a group joint");
  if (!setup.group->withinLimits(setup.home)) fail("home is outside the joint limits");

  for (const PlanningDescription::Pair& pair : d.allowedCollisions) {
    model->linkIndex(pair.link1);
    model->linkIndex(pair.link2);
    setup.allowedCollisions.emplace_back(pair.link1, pair.link2);
    setup.allowedCollisionReasons.push_back(pair.reason);
  }
  return setup;
}

}  // namespace

RobotSetup RobotSetup::load(const std::string& path, const std::vector<std::string>& packageDirs,
                            const std::string& urdf) {
  const PlanningDescription d = isSrdfPath(path) ? readSrdf(path) : readPlanningJson(path);
  try {
    return build(d, packageDirs, urdf);
  } catch (const Error& e) {
    // An error of the URDF the description names, or of a name it gives (a link, a joint),
    // names the description too: the user edits that file.
    if (e.source() == d.source) throw;
    throw Error(e.kind(), d.source, e.source() + ": " + e.reason());
  }
}

}  // namespace rearrange::robot
