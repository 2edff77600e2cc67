#include "rearrange/robot/robot_setup.hpp"

#include <algorithm>

#include "planning_description.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/robot/srdf.hpp"
#include "world/text.hpp"

namespace rearrange::robot {

namespace {

/// The robot of a planning description, checked against its URDF.
RobotSetup build(PlanningDescription& d, const world::RobotFiles& robot) {
  auto fail = [&](const std::string& reason) { throw Error(ErrorKind::Schema, d.source, reason); };
  if (!d.srdf && (!robot.group.empty() || !robot.homeState.empty() || !robot.states.empty()))
    fail(
        "is a JSON planning file: a planning group, home state or states chosen by name need an "
        "SRDF");
  std::vector<std::string> packages = d.packagePaths;
  packages.insert(packages.end(), robot.packagePaths.begin(), robot.packagePaths.end());
  if (robot.urdf.empty() && d.urdf.empty()) fail("missing field 'urdf' (the robot's URDF file)");
  RobotModel urdf = RobotModel::loadUrdf(robot.urdf.empty() ? d.urdf : robot.urdf, packages);
  if (robot.tcp) {
    try {
      urdf = urdf.withFrame(robot.tcp->name, robot.tcp->link, robot.tcp->X_LT);
    } catch (const Error& e) {
      throw Error(e.kind(), d.source,
                  "the TCP frame '" + robot.tcp->name + "' on link '" + robot.tcp->link +
                      "': " + e.source() + ": " + e.reason());
    }
  }
  if (d.srdf)
    resolveSrdf(d, urdf, robot, robot.tcp ? robot.tcp->name : "");
  else if (robot.tcp)
    d.tipLink = robot.tcp->name;
  RobotSetup setup;
  setup.source = d.source;
  setup.groupName = d.groupName;
  auto model = std::make_shared<const RobotModel>(std::move(urdf));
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
  for (int i = 0; i < setup.group->dof(); ++i)
    if (!(setup.home[i] >= setup.group->lower()[i] && setup.home[i] <= setup.group->upper()[i]))
      fail("home of joint '" + joints[i] + "' is " + world::formatNumber(setup.home[i]) +
           ", outside its limits [" + world::formatNumber(setup.group->lower()[i]) + ", " +
           world::formatNumber(setup.group->upper()[i]) + "]");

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
  world::RobotFiles robot;
  robot.planning = path;
  robot.urdf = urdf;
  robot.packagePaths = packageDirs;
  return load(robot);
}

RobotSetup RobotSetup::load(const world::RobotFiles& robot) {
  PlanningDescription d =
      isSrdfPath(robot.planning) ? readSrdf(robot.planning) : readPlanningJson(robot.planning);
  try {
    return build(d, robot);
  } catch (const Error& e) {
    // An error of the URDF the description names, or of a name it gives (a link, a joint),
    // names the description too: the user edits that file.
    if (e.source() == d.source) throw;
    throw Error(e.kind(), d.source, e.source() + ": " + e.reason());
  }
}

}  // namespace rearrange::robot
