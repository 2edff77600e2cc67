// `rearrange view FILE.json [PLAN.json] --out PAGE.html [--explain]`: one self-contained HTML
// page (viz/viewer_page.hpp) that opens from disk in any browser.
//   - a scene file: the robot at home, static obstacles, support regions and the pose pool, each
//     candidate marked reachable (a grasp joined to the roadmap's home component) or not;
//   - a problem file: the objects at their starts and their goals as ghosts; with a plan file,
//     the plan animated; with --explain, each object's MCR move (as `rearrange explain` finds
//     it) drawn as its TCP path, and the start and goal poses it touches ringed.
// The plan is replayed by the PlanValidator and drawn as it is, valid or not: an invalid plan's
// page names its first violation. The last line of stdout is one JSON object. Exit codes:
// 0 written, 2 bad input.

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "command.hpp"
#include "explanation.hpp"
#include "numeric_options.hpp"
#include "output_check.hpp"
#include "problem_environment.hpp"
#include "rearrange/arm/arm_world.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/trajectory/joint_trajectory.hpp"
#include "rearrange/validate/plan_validator.hpp"
#include "rearrange/viz/viewer_page.hpp"
#include "rearrange/world/json_text.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::cli {
namespace {

struct ViewOptions {
  ProblemArguments input;  // the scene or problem file, --cache-dir, --vertices
  std::string plan;
  std::string out;
  bool explain = false;
  double fps = viz::ViewerInput().fps;
  double velocityScale = 1.0;
  double accelerationScale = 1.0;
  std::vector<const CLI::Option*> animationOptions;  ///< --fps and the scales: a plan's
  std::vector<const CLI::Option*> roadmapOptions;    ///< --cache-dir, --vertices: a roadmap's
};

std::string titleOf(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

int run(const ViewOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  checkOutputFile(o.out);
  checkOutputIsNoInput("--out", o.out, {o.input.problem, o.plan});
  const std::string& input = o.input.problem;
  const bool problemMode = world::Problem::isProblemFile(input);
  // Nor a file the scene reads (its robot files, its meshes): checked once the scene is read,
  // before the environment is built.
  const auto checkScene = [&](const world::Scene& scene) {
    checkOutputIsNoInput("--out", o.out, sceneInputFiles(scene));
  };
  if (!problemMode && !o.plan.empty())
    throw Error(ErrorKind::InvalidArgument, o.plan, "a plan needs a problem file, not a scene");
  if (!problemMode && o.explain)
    throw Error(ErrorKind::InvalidArgument, "--explain", "needs a problem file, not a scene");
  if (!o.plan.empty() && o.explain)
    throw Error(ErrorKind::InvalidArgument, "--explain", "draws a problem's MCR moves, not a plan");
  // Options that change nothing are refused, as everywhere: these time a plan's animation.
  if (o.plan.empty())
    for (const CLI::Option* option : o.animationOptions)
      if (option->count() > 0)
        throw Error(ErrorKind::InvalidArgument, option->get_name(),
                    "times a plan's animation; give the plan file, or leave the option out");
  if (problemMode && !o.explain)
    for (const CLI::Option* option : o.roadmapOptions)
      if (option->count() > 0)
        throw Error(ErrorKind::InvalidArgument, option->get_name(),
                    "sets the roadmap a scene view or --explain draws; a problem or plan view "
                    "draws none: leave the option out");

  viz::ViewerInput view;
  view.title = titleOf(input) + (o.plan.empty() ? "" : " + " + titleOf(o.plan));
  view.fps = o.fps;
  std::unique_ptr<ArmSpace> space;                    // scene mode
  std::optional<ProblemEnvironment> environment;      // --explain
  std::shared_ptr<const arm::ArmWorld> armWorld;      // problem and plan modes
  std::optional<world::Problem> problem;
  nlohmann::json data;
  if (!problemMode) {
    checkScene(world::Scene::load(input));  // ArmSpace::load() takes the path, not the scene
    ArmSpaceOptions options;
    options.cacheDirectory = o.input.cacheDir;
    options.roadmap.vertices = o.input.vertices;
    options.log = progressToStderr;
    space = ArmSpace::load(input, options);
    const arm::ArmWorld& s = space->armWorld();
    view.armWorld = &s;
    // Every candidate of the pool, reachable or not: the pool without its reachability test.
    const world::PosePool candidates = world::PosePool::generate(s.scenePtr());
    std::vector<std::vector<char>> reachable(s.typeCount());
    for (TypeId type = 0; type < static_cast<TypeId>(s.typeCount()); ++type) {
      reachable[type].assign(space->poseCount(), 0);
      for (PoseId p : space->reachablePoses(type)) reachable[type][p] = 1;
    }
    for (PoseId c = 0; c < static_cast<PoseId>(candidates.size()); ++c) {
      const TypeId type = candidates.type(c);
      const PoseId p = space->posePool().findPose(type, candidates.X_WO(c));
      view.pool.push_back({type, candidates.X_WO(c), p != kInvalidId && reachable[type][p] != 0});
    }
    view.title += ": " + std::to_string(candidates.size()) + " candidate poses";
  } else if (o.explain) {
    environment.emplace(
        loadProblemEnvironment(o.input, [&](const world::Problem& p) { checkScene(*p.scene); }));
    view.armWorld = &environment->space->armWorld();
    view.problem = &environment->problem;
    const Explanation explanation = explainProblem(*environment);
    keepComputedLabels(*environment);
    const auto name = [&](ObjectId object) { return environment->problem.objects[object].name; };
    for (const ObjectExplanation& e : explanation.perObject) {
      viz::ExplainedObject shown;
      shown.object = e.object;
      shown.found = e.mcr.found;
      shown.move = e.mcr.move;
      for (const TouchedPose& t : e.touches) shown.touches.push_back({t.object, t.goal});
      shown.text = name(e.object) + ": " + explanationLine(e, name);
      view.explanation.push_back(std::move(shown));
    }
    view.cycles = explanation.cycles;
  } else {
    problem.emplace(world::Problem::load(input));
    checkScene(*problem->scene);
    armWorld = arm::ArmWorld::load(problem->scene->source);
    view.armWorld = armWorld.get();
    view.problem = &*problem;
    if (!o.plan.empty()) {
      const world::PlanFile file = world::readPlan(o.plan);
      trajectory::TrajectoryOptions options;
      options.velocityScale = o.velocityScale;
      options.accelerationScale = o.accelerationScale;
      const validate::PlanValidator validator(*armWorld);
      data = viz::planViewerData(view, file, validator, options);
      if (data.contains("violation"))
        std::cerr << "note: the plan is not valid ("
                  << printable(data.at("violation").get<std::string>())
                  << "); the page shows it as it is\n";
    }
  }
  if (data.is_null()) data = viz::viewerData(view);
  const bool valid = !data.contains("violation");
  const std::string page = viz::viewerPage(data);
  writeFileAtomically(o.out, page);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "wrote " << printable(o.out) << " (" << data.at("mode").get<std::string>() << ", "
            << data.at("frames").at("count").get<std::size_t>() << " frames, " << page.size()
            << " bytes)\n";
  std::cout << world::jsonText(nlohmann::json{
                   {"out", o.out},
                   {"mode", data.at("mode")},
                   {"explain", o.explain},
                   {"valid", o.plan.empty() ? nlohmann::json() : nlohmann::json(valid)},
                   {"frames", data.at("frames").at("count")},
                   {"duration", data.at("frames").at("duration")},
                   {"bytes", page.size()},
                   {"seconds", seconds}})
            << std::endl;
  return 0;
}

const CommandRegistrar registrar([](CLI::App& app) -> std::function<int()> {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* sub = app.add_subcommand(
      "view",
      "Write one self-contained HTML page showing a scene, a problem, a plan (animated) or, with "
      "--explain, a problem's MCR moves");
  sub->add_option("file", options->input.problem, "Scene or problem file (JSON)")->required();
  sub->add_option("plan", options->plan, "Plan file of the problem (JSON), to animate");
  sub->add_option("--out", options->out, "The HTML page to write")->required();
  sub->add_flag("--explain", options->explain,
                "Draw each object's minimum-constraint-removal move and the poses it touches");
  options->roadmapOptions = {
      addCacheDirOption(*sub, options->input.cacheDir),
      addInteger(*sub, "--vertices", options->input.vertices,
                 "Roadmap samples of the environment (scene mode and --explain)", 1,
                 kMaxRoadmapVertices)};
  options->animationOptions = {
      addReal(*sub, "--fps", options->fps, "Animation frames per second of plan time", 1.0, 120.0),
      addReal(*sub, "--velocity-scale", options->velocityScale,
              "Fraction of the velocity limits the animation's timing uses, in [0.001, 1]", 1e-3,
              1.0),
      addReal(*sub, "--acceleration-scale", options->accelerationScale,
              "Fraction of the acceleration limits the animation's timing uses, in [0.001, 1]",
              1e-3, 1.0)};
  return [options] { return run(*options); };
});

}  // namespace
}  // namespace rearrange::cli
