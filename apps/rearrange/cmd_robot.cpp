// `rearrange robot FILE`: inspects a robot. FILE is a URDF, a planning description (.json, or
// an SRDF, .srdf), or a scene (its robot as the scene names it: files, group, states, TCP).
// Prints the links (with their collision shapes), the joints (type, limits, velocity) and the
// planning chain; `--fk LINK` prints only `LINK x y z qx qy qz qw`, the link's pose in the root
// frame (metres, unit quaternion with qw >= 0) at the configuration given by --q (other joints at
// 0, or for a planning file at its fixed values and home). `--compute-acm N` (planning file only)
// prints the allowed-collision pairs sampled from N configurations, as the file's
// "allowed_collisions" array. `--write-srdf OUT` writes the robot as an SRDF (robot/srdf.hpp):
// for a planning file its group, home, fixed joints and allowed pairs; for a URDF the chain to
// --tip with home and fixed values from --q. Each pair carries its reason: with --compute-acm N
// the pairs are sampled and the reasons are "Adjacent", "Never" or "Always"; else a planning
// file's pairs keep the reason their file gives, "Adjacent" for links joined by a joint, "User"
// otherwise (a URDF alone then gets the adjacent pairs only). `--check` (a scene or planning file)
// lists what the user still has to fix, each with the line to add, and exits 1 if anything.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "command.hpp"
#include "numeric_options.hpp"
#include "output_check.hpp"
#include "rearrange/collision/collision_checker.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/robot/inverse_kinematics.hpp"
#include "rearrange/robot/joint_limits.hpp"
#include "rearrange/robot/robot_setup.hpp"
#include "rearrange/robot/srdf.hpp"
#include "rearrange/world/grasp_set.hpp"
#include "rearrange/world/json_text.hpp"
#include "rearrange/world/scene.hpp"

namespace rearrange::cli {
namespace {

struct RobotOptions {
  std::string file;
  std::vector<std::string> packagePaths;
  std::string q;
  std::string fk;
  std::string tip;
  int acmSamples = 0;
  std::uint64_t seed = 1;
  std::string writeSrdf;
  bool check = false;
  const CLI::App* command = nullptr;  ///< what was given (refuseIgnoredOptions)
};

bool isJsonPath(const std::string& path) {
  return path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
}

bool isPlanningFile(const std::string& path) { return isJsonPath(path) || robot::isSrdfPath(path); }

/// True when the JSON file `path` is a scene (an object with "support_regions"), whose robot is
/// read as the scene names it (world/scene.hpp). Read by the bounded JSON reader, whose errors
/// the planning file's reader would give too: an unbounded parse of 60 MB of `[` took 4.3 GB.
bool isSceneFile(const std::string& path) {
  return isJsonPath(path) && world::Scene::isSceneFile(path);
}

/// The robot of a planning file, or of a scene with the scene's choices and home (its joint
/// limits read too, as every command that loads the scene reads them); `inputs` gets the files
/// the scene or planning file names (planning file, joint limits, meshes).
robot::RobotSetup loadSetup(const RobotOptions& options, std::vector<std::string>& inputs) {
  if (!isSceneFile(options.file)) {
    inputs = {options.file, robot::jointLimitsYamlPath(options.file)};
    return robot::RobotSetup::load(options.file, options.packagePaths);
  }
  const world::Scene scene = world::Scene::load(options.file);
  inputs = sceneInputFiles(scene);
  world::RobotFiles files = scene.robot;
  files.packagePaths.insert(files.packagePaths.end(), options.packagePaths.begin(),
                            options.packagePaths.end());
  robot::RobotSetup setup;
  try {
    setup = robot::RobotSetup::load(files);
  } catch (const Error& e) {
    throw Error(e.kind(), options.file, "its robot: " + std::string(e.what()));
  }
  setup.applyHomeOf(scene);
  setup.jointLimitsOf(scene);  // read for its errors, as every command reading the scene does
  return setup;
}

/// "name=value,name=value" into joint values of `model`: each value a number within its joint's
/// limits (the numeric options' one parser), each joint named once.
/// @throws Error(InvalidArgument, "--q joint 'NAME'") naming the joint and its limits, or as
///         RobotModel::jointIndex() for a joint the model does not have.
std::map<std::string, double> parseJointValues(const robot::RobotModel& model,
                                               const std::string& text) {
  std::map<std::string, double> values;
  if (text.empty()) return values;  // no --q
  std::stringstream in(text + ",");  // a trailing comma leaves an empty last item
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty())
      throw Error(ErrorKind::InvalidArgument, "--q",
                  "'" + text + "' has an empty item; give name=value pairs comma-separated");
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error(ErrorKind::InvalidArgument, "--q", "expected name=value, got '" + item + "'");
    const std::string name = item.substr(0, eq);
    const robot::Joint& joint = model.joint(model.jointIndex(name));
    const std::string option = "--q joint '" + name + "'";
    if (values.count(name))
      throw Error(ErrorKind::InvalidArgument, option, "given twice; a joint takes one value");
    values[name] = parseReal(option, item.substr(eq + 1), joint.lower, joint.upper);
  }
  return values;
}

/// The default tip of the chain shown for a URDF: the leaf link with the most movable joints above
/// it; among those the first, in link order, without collision geometry (a tool frame), else the
/// first.
int defaultTip(const robot::RobotModel& model) {
  std::vector<int> movable(model.links().size(), 0);
  int best = 0;
  auto better = [&](int l, int than) {
    if (movable[l] != movable[than]) return movable[l] > movable[than];
    return model.link(l).collision.empty() && !model.link(than).collision.empty();
  };
  for (std::size_t l = 1; l < model.links().size(); ++l) {
    const robot::Joint& joint = model.joint(model.link(static_cast<int>(l)).parentJoint);
    movable[l] = movable[joint.parentLink] + (joint.variable >= 0 ? 1 : 0);
    if (model.link(static_cast<int>(l)).childJoints.empty() && better(static_cast<int>(l), best))
      best = static_cast<int>(l);
  }
  return best;
}

void printModel(const robot::RobotModel& model) {
  std::cout << "robot " << printable(model.name()) << " (" << printable(model.source())
            << "): " << model.links().size() << " links, " << model.joints().size() << " joints, "
            << model.variableCount() << " joint variables\n";
  std::cout << "links:\n";
  for (const robot::Link& link : model.links()) {
    std::cout << "  " << printable(link.name);
    for (std::size_t s = 0; s < link.collision.size(); ++s)
      std::cout << (s == 0 ? "  [" : ", ")
                << printable(geometry::shapeText(link.collision[s].shape))
                << (s + 1 == link.collision.size() ? "]" : "");
    std::cout << "\n";
  }
  std::cout << "joints:\n";
  for (const robot::Joint& joint : model.joints()) {
    std::cout << "  " << printable(joint.name) << "  " << robot::toString(joint.type) << "  "
              << printable(model.link(joint.parentLink).name) << " -> "
              << printable(model.link(joint.childLink).name);
    if (joint.movable()) {
      const char* unit = joint.type == robot::JointType::Prismatic ? "m" : "rad";
      std::cout << "  limits [" << joint.lower << ", " << joint.upper << "] " << unit
                << "  velocity " << joint.velocity << " " << unit << "/s";
      if (joint.mimicJoint >= 0)
        std::cout << "  mimics " << printable(model.joint(joint.mimicJoint).name);
    }
    std::cout << "\n";
  }
}

void printChain(const robot::PlanningGroup& group) {
  const robot::RobotModel& model = group.model();
  std::cout << "planning chain " << printable(model.link(group.baseLink()).name) << " -> "
            << printable(model.link(group.tipLink()).name) << ": " << group.dof() << " joints\n";
  for (int i = 0; i < group.dof(); ++i)
    std::cout << "  " << printable(group.jointNames()[i]) << "  [" << group.lower()[i] << ", "
              << group.upper()[i] << "]\n";
}

/// --write-srdf: the setup (for a URDF, the chain to --tip at the --q configuration) as an SRDF.
int writeSrdf(const RobotOptions& options, robot::RobotSetup setup,
              const std::shared_ptr<const robot::RobotModel>& model, bool planning) {
  if (!planning) {
    const Eigen::VectorXd q = model->configuration(parseJointValues(*model, options.q));
    const std::string tip =
        options.tip.empty() ? model->link(defaultTip(*model)).name : options.tip;
    setup.model = model;
    setup.groupName = "arm";
    setup.group = std::make_shared<const robot::PlanningGroup>(model, model->link(0).name, tip,
                                                               std::vector<std::string>{}, q);
    setup.home = setup.group->groupConfiguration(q);
    if (!setup.group->withinLimits(setup.home))
      throw Error(ErrorKind::InvalidArgument, "--q",
                  "the home configuration (the --q values, other joints 0) is outside the joint "
                  "limits of the chain to '" +
                      tip + "'");
  }
  std::vector<robot::DisabledCollision> disabled;
  if (options.acmSamples > 0) {
    Rng rng(options.seed);
    std::map<collision::AllowedCollisions::Pair, std::string> reasons;
    for (const auto& [a, b] :
         collision::computeAllowedCollisions(setup.group, options.acmSamples, rng, &reasons)
             .pairs())
      disabled.push_back({a, b, reasons[{a, b}]});
  } else {
    const collision::AllowedCollisions adjacent =
        collision::CollisionChecker(setup.group).allowedCollisions();
    if (planning) {
      for (std::size_t i = 0; i < setup.allowedCollisions.size(); ++i) {
        const auto& [a, b] = setup.allowedCollisions[i];
        std::string reason = setup.allowedCollisionReasons[i];
        if (reason.empty()) reason = adjacent.allowed(a, b) ? "Adjacent" : "User";
        disabled.push_back({a, b, reason});
      }
    } else {
      for (const auto& [a, b] : adjacent.pairs()) disabled.push_back({a, b, "Adjacent"});
    }
  }
  writeFileAtomically(options.writeSrdf, robot::toSrdf(setup, disabled));
  std::cout << "wrote " << printable(options.writeSrdf) << ": group " << printable(setup.groupName)
            << " (" << setup.group->dof() << " joints), home, " << disabled.size()
            << " disabled collision pairs\n";
  return 0;
}

/// --check: what the user still has to supply or fix, each with the line that does it. Counts
/// problems (a moving link without collision geometry, a home in collision, an object type no
/// grasp reaches, a pair that collides in every sample) and suggestions (pairs that never
/// collide, which only save time).
int runCheck(const RobotOptions& options, const robot::RobotSetup& setup) {
  const robot::RobotModel& model = *setup.model;
  const robot::PlanningGroup& group = *setup.group;
  const bool srdf = robot::isSrdfPath(setup.source);
  int problems = 0, suggestions = 0;
  auto report = [](const std::string& finding, const std::string& fix) {
    std::cout << "check: " << printable(finding) << "\n  " << printable(fix) << "\n";
  };
  auto pairLine = [&](const std::string& a, const std::string& b, const std::string& reason) {
    return srdf ? "add to the SRDF: <disable_collisions link1=\"" + a + "\" link2=\"" + b +
                      "\" reason=\"" + reason + "\"/>"
                : "add to \"allowed_collisions\": [\"" + a + "\", \"" + b + "\"]";
  };

  for (const robot::Link& link : model.links()) {
    if (!link.collision.empty() || link.parentJoint < 0 || !model.joint(link.parentJoint).movable())
      continue;
    ++problems;
    report("link '" + link.name + "' moves with joint '" + model.joint(link.parentJoint).name +
               "' and has no collision geometry: nothing it touches is seen",
           "add to the URDF's <link name=\"" + link.name +
               "\">: <collision><geometry><box size=\"SX SY SZ\"/></geometry></collision>");
  }

  std::vector<geometry::PlacedShape> obstacles;
  std::optional<world::Scene> scene;
  if (isSceneFile(options.file)) {
    scene = world::Scene::load(options.file);
    for (const world::StaticObstacle& o : scene->obstacles)
      obstacles.push_back({o.shape, o.X_WS, o.name});
  }
  const collision::CollisionChecker checker(setup.group, obstacles,
                                            collision::AllowedCollisions(setup.allowedCollisions));
  if (!checker.isValid(setup.home)) {
    ++problems;
    const auto pairs = checker.selfCollisions(setup.home);
    for (const auto& [a, b] : pairs)
      report("at home, links '" + a + "' and '" + b + "' collide",
             pairLine(a, b, "User") + " if they cannot touch on the robot; else another home");
    if (pairs.empty())
      report("at home, the robot collides with a static obstacle of the scene",
             "choose another home (the scene's robot \"home\": a state name or joint values)");
  }

  if (scene) {
    // The link a TCP frame would be fixed to: the tip's parent.
    const int tip = group.tipLink(), tipJoint = model.link(tip).parentJoint;
    const std::string tcpParent =
        model.link(tipJoint >= 0 ? model.joint(tipJoint).parentLink : tip).name;
    Rng rng(options.seed);
    robot::IkOptions ik;
    ik.maxAttempts = 20;
    for (const world::ObjectType& type : scene->types) {
      const world::GraspSet grasps(type);
      bool reached = false;
      for (const world::SupportRegion& region : scene->regions) {
        const Eigen::Isometry3d X_WO =
            world::makePlacement(region.center.x(), region.center.y(), region.z, region.yaw);
        for (const world::Grasp& g : grasps.grasps())
          reached = reached || !robot::solveIk(group, X_WO * g.X_OG, rng, ik).empty();
      }
      if (reached) continue;
      ++problems;
      report("no grasp of object type '" + type.name + "' reaches the centre of any support " +
                 "region: the TCP may be misplaced or turned, or the regions out of reach",
             "set the scene's robot \"tcp\": {\"link\": \"" + tcpParent +
                 "\", \"xyz\": [X, Y, Z], \"rpy\": [R, P, Y]} with +z the approach axis and " +
                 "the fingers closing along y, or move the regions");
    }
  }

  Rng rng(options.seed);
  std::map<collision::AllowedCollisions::Pair, std::string> reasons;
  const int samples = options.acmSamples > 0 ? options.acmSamples : 10000;
  const collision::AllowedCollisions sampled =
      collision::computeAllowedCollisions(setup.group, samples, rng, &reasons);
  for (const auto& [a, b] : sampled.pairs()) {
    if (checker.allowedCollisions().allowed(a, b)) continue;
    const std::string& reason = reasons[{a, b}];
    if (reason == "Always") {
      ++problems;
      report("links '" + a + "' and '" + b + "' collide in every one of " +
                 std::to_string(samples) + " sampled configurations: no motion is valid",
             pairLine(a, b, reason));
    } else {
      ++suggestions;
      report("links '" + a + "' and '" + b + "' collide in none of " + std::to_string(samples) +
                 " sampled configurations (optional: checks saved)",
             pairLine(a, b, reason));
    }
  }
  std::cout << world::jsonText(nlohmann::json{
                   {"check", options.file}, {"problems", problems}, {"suggestions", suggestions}})
            << "\n";
  return problems > 0 ? 1 : 0;
}

/// Options the chosen output does not read are refused naming them, as everywhere: `--check`
/// ignored --q, --fk and --write-srdf without a word. The outputs, first given first: --check,
/// --write-srdf, --compute-acm's pairs, --fk's pose, the model.
void refuseIgnoredOptions(const RobotOptions& o, bool planning) {
  struct Output {
    bool chosen;
    std::string name, what;
    std::vector<std::string> ignored;
  };
  const bool acm = o.acmSamples > 0;
  const std::vector<Output> outputs = {
      {o.check,
       "--check",
       "checks the robot as its file gives it (its home and chain)",
       {"--q", "--fk", "--tip", "--write-srdf"}},
      {!o.writeSrdf.empty(), "--write-srdf",
       planning ? "writes the planning file's group and home" : "writes the chain to --tip at --q",
       planning ? std::vector<std::string>{"--fk", "--q", "--tip"}
                : std::vector<std::string>{"--fk"}},
      {acm,
       "--compute-acm",
       "prints the pairs of every sampled configuration",
       {"--q", "--fk", "--tip"}},
      {!o.fk.empty(), "--fk", "prints the link's pose at --q", {"--tip"}},
      {true, "robot FILE",
       planning ? "prints the model and its planning group's chain"
                : "prints the model and the chain to --tip",
       planning ? std::vector<std::string>{"--tip"} : std::vector<std::string>{}}};
  for (const Output& output : outputs) {
    if (!output.chosen) continue;
    std::vector<std::string> ignored = output.ignored;
    if (!acm && !o.check) ignored.push_back("--seed");  // it seeds the sampling alone
    std::string given;
    for (const std::string& option : ignored)
      if (o.command->count(option) > 0) given += (given.empty() ? "" : ", ") + option;
    if (!given.empty())
      throw Error(ErrorKind::InvalidArgument, given,
                  output.name + " " + output.what + " and takes no " + given + " (" +
                      (output.name == "robot FILE" ? "leave out " + given
                                                   : "run " + given + " without " + output.name) +
                      ")");
    return;
  }
}

int runRobot(const RobotOptions& options) {
  const bool planning = isPlanningFile(options.file);
  refuseIgnoredOptions(options, planning);
  // A folder that is not there was searched without a word.
  for (const std::string& folder : options.packagePaths) {
    try {
      checkInputDirectory(folder);
    } catch (const Error& e) {
      throw Error(ErrorKind::InvalidArgument, "--package-path", e.what());
    }
  }
  if (!options.writeSrdf.empty()) checkOutputFile(options.writeSrdf);
  std::shared_ptr<const robot::RobotModel> model;
  robot::RobotSetup setup;
  std::vector<std::string> inputs = {options.file};
  if (planning) {
    setup = loadSetup(options, inputs);
    model = setup.model;
  } else {
    model = std::make_shared<const robot::RobotModel>(
        robot::RobotModel::loadUrdf(options.file, options.packagePaths));
  }
  // Once the files are read (cheap; the collision matrix comes later): the planning file's URDF,
  // package manifests and meshes are inputs too, and a scene's SRDF and joint limits.
  const std::vector<std::string> modelFiles = robotInputFiles(*model);
  inputs.insert(inputs.end(), modelFiles.begin(), modelFiles.end());
  checkOutputIsNoInput("--write-srdf", options.writeSrdf, inputs);
  if (options.check) {
    if (!planning)
      throw Error(ErrorKind::InvalidArgument, "--check",
                  "needs a scene or a planning description (.json or .srdf), not a URDF");
    return runCheck(options, setup);
  }
  if (!options.writeSrdf.empty()) return writeSrdf(options, setup, model, planning);
  if (options.acmSamples > 0) {
    if (!planning)
      throw Error(ErrorKind::InvalidArgument, "--compute-acm",
                  "needs a planning description (.json or .srdf), not a URDF (or use it with "
                  "--write-srdf)");
    Rng rng(options.seed);
    const auto pairs =
        collision::computeAllowedCollisions(setup.group, options.acmSamples, rng).pairs();
    std::cout << "[\n";
    for (std::size_t i = 0; i < pairs.size(); ++i)
      std::cout << "    "
                << world::jsonText(nlohmann::json::array({pairs[i].first, pairs[i].second}))
                << (i + 1 < pairs.size() ? ",\n" : "\n");
    std::cout << "]\n";
    return 0;
  }

  // Every check comes before any output: the joint values, the --fk link, the chain to --tip.
  std::map<std::string, double> values;
  if (planning) {
    const Eigen::VectorXd full = setup.group->fullConfiguration(setup.home);
    for (int v = 0; v < model->variableCount(); ++v)
      values[model->joint(model->variableJoints()[v]).name] = full[v];
  }
  for (const auto& [name, value] : parseJointValues(*model, options.q)) values[name] = value;
  const Eigen::VectorXd q = model->configuration(values);

  if (!options.fk.empty()) {
    const int link = model->linkIndex(options.fk);
    const Eigen::Isometry3d X_WL = model->forwardKinematics(q)[link];
    Eigen::Quaterniond rotation(X_WL.linear());
    if (rotation.w() < 0) rotation.coeffs() *= -1.0;
    const Eigen::Vector3d p = X_WL.translation();
    // Values that print as zero print without a sign.
    auto clean = [](double v) { return std::abs(v) < 5e-10 ? 0.0 : v; };
    // printf does not pass std::cout's escaping: the name is escaped here.
    std::printf("%s %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", printable(options.fk).c_str(),
                clean(p.x()), clean(p.y()), clean(p.z()), clean(rotation.x()), clean(rotation.y()),
                clean(rotation.z()), clean(rotation.w()));
    return 0;
  }

  const robot::PlanningGroup chain =
      planning
          ? *setup.group
          : robot::PlanningGroup(
                model, model->link(0).name,
                options.tip.empty() ? model->link(defaultTip(*model)).name : options.tip, {}, q);
  printModel(*model);
  printChain(chain);
  if (planning) {
    std::cout << "home:";
    for (int i = 0; i < setup.group->dof(); ++i) std::cout << " " << setup.home[i];
    std::cout << "\nallowed collision pairs: " << setup.allowedCollisions.size() << "\n";
  }
  return 0;
}

const CommandRegistrar registrar([](CLI::App& app) -> std::function<int()> {
  auto options = std::make_shared<RobotOptions>();
  CLI::App* sub = app.add_subcommand(
      "robot", "Inspect a robot: links, joints, planning chain, forward kinematics");
  sub->add_option("file", options->file,
                  "URDF file, a planning description (.json, or an SRDF: .srdf), or a scene")
      ->required();
  sub->add_option("--package-path", options->packagePaths,
                  "directory searched for package:// meshes (repeatable)");
  sub->add_option("--q", options->q, "joint values, name=value,name=value (rad or m)");
  sub->add_option("--fk", options->fk, "print only the pose of this link: LINK x y z qx qy qz qw");
  sub->add_option("--tip", options->tip,
                  "tip link of the planning chain shown for a URDF (default: the deepest leaf)");
  // 10^6 samples take seconds (MoveIt's setup assistant offers 10^4 to 10^5); 10^8 took minutes.
  addInteger(
      *sub, "--compute-acm", options->acmSamples,
      "print the allowed-collision pairs sampled from this many configurations (planning file)", 0,
      1000000);
  addInteger(*sub, "--seed", options->seed, "seed of --compute-acm");
  sub->add_flag("--check", options->check,
                "list what is still to supply or fix (links without geometry, a home in "
                "collision, a TCP no grasp reaches, allowed collisions missing: sampled from "
                "--compute-acm N, default 10000), each with the line to add; exit 1 if any");
  sub->add_option("--write-srdf", options->writeSrdf,
                  "write the robot as an SRDF: group, home, fixed joints, allowed pairs with their "
                  "reason (with --compute-acm N: sampled)");
  options->command = sub;
  return [options] { return runRobot(*options); };
});

}  // namespace
}  // namespace rearrange::cli
