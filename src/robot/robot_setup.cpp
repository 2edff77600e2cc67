#include "rearrange/robot/robot_setup.hpp"

#include <algorithm>

#include "planning_description.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/robot/srdf.hpp"
#include "world/text.hpp"

namespace rearrange::robot {

namespace {

/// The home `d` gives, in `group`'s joint order, checked against the group. An SRDF's errors
/// name its home state's element, as the reader's do.
GroupConfiguration descriptionHome(const PlanningDescription& d, const PlanningGroup& group) {
  const std::string at = d.homeElement.empty() ? "" : d.homeElement + " ";
  auto fail = [&](const std::string& reason) {
    throw Error(ErrorKind::Schema, d.source, at + reason);
  };
  const std::vector<std::string>& joints = group.jointNames();
  GroupConfiguration home(group.dof());
  for (int i = 0; i < group.dof(); ++i) {
    const auto it = d.home.find(joints[i]);
    if (it == d.home.end()) fail("home has no value for group joint '" + joints[i] + "'");
    home[i] = it->second;
  }
  for (const auto& [name, value] : d.home)
    if (std::find(joints.begin(), joints.end(), name) == joints.end())
      fail("home names '" + name + "', which is not a group joint");
  for (int i = 0; i < group.dof(); ++i)
    if (!(home[i] >= group.lower()[i] && home[i] <= group.upper()[i]))
      fail("home of joint '" + joints[i] + "' is " + decimalText(home[i]) +
           ", outside its limits [" + decimalText(group.lower()[i]) + ", " +
           decimalText(group.upper()[i]) + "]");
  return home;
}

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
      fail("fixed joint '" + name + "' = " + decimalText(value) +
           " is outside its limits [" + decimalText(joint.lower) + ", " +
           decimalText(joint.upper) + "]");
  }
  Eigen::VectorXd fixed;
  try {
    fixed = model->configuration(d.fixedJoints);
  } catch (const Error& e) {  // e.g. a mimic joint's value its master's does not give
    const auto element = d.fixedJointElements.find(e.source());
    if (element == d.fixedJointElements.end()) throw;
    throw Error(e.kind(), d.source, element->second + " " + e.source() + ": " + e.reason());
  }
  try {
    setup.group =
        std::make_shared<const PlanningGroup>(model, d.baseLink, d.tipLink, d.joints, fixed);
  } catch (const Error& e) {
    if (d.groupElement.empty()) throw;
    throw Error(e.kind(), d.source, d.groupElement + " " + e.source() + ": " + e.reason());
  }
  // A caller's home (a scene's robot.home) stands for a missing home state: applyHome().
  if (!robot.home || !d.home.empty()) setup.home = descriptionHome(d, *setup.group);

  for (const PlanningDescription::Pair& pair : d.allowedCollisions) {
    model->linkIndex(pair.link1);
    model->linkIndex(pair.link2);
    setup.allowedCollisions.emplace_back(pair.link1, pair.link2);
    setup.allowedCollisionReasons.push_back(pair.reason);
  }
  return setup;
}

}  // namespace

void RobotSetup::applyHomeOf(const world::Scene& scene) {
  if (!scene.robot.home) return;
  const Eigen::VectorXd& values = *scene.robot.home;
  const std::vector<std::string>& joints = group->jointNames();
  const auto fail = [&](const std::string& reason) {
    throw Error(ErrorKind::Schema, scene.source, "robot.home: " + reason);
  };
  if (values.size() != group->dof())
    fail(std::to_string(values.size()) + " values, the planning group '" + groupName + "' has " +
         std::to_string(group->dof()) + " joints (" + joinedNames(joints) + ")");
  for (int i = 0; i < group->dof(); ++i)
    if (!(values[i] >= group->lower()[i] && values[i] <= group->upper()[i]))
      fail("joint '" + joints[i] + "' = " + decimalText(values[i]) +
           " is outside its limits [" + decimalText(group->lower()[i]) + ", " +
           decimalText(group->upper()[i]) + "]");
  home = values;
}

JointLimits RobotSetup::jointLimitsOf(const world::Scene& scene) const {
  try {
    return JointLimits::load(*model, planningFileOf(scene), scene.robot.jointLimits);
  } catch (const Error& e) {
    throw Error(e.kind(), scene.source,
                (scene.robot.jointLimits.empty() ? "its robot's joint limits"
                                                 : std::string("robot.joint_limits")) +
                    ": " + e.what());
  }
}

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
