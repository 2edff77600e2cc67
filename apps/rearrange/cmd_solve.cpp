// `rearrange solve PROBLEM.json --method M`: loads the problem and its scene, builds (or loads from
// the disk cache) the arm environment of the scene, adds the problem's poses, runs the method,
// replays the plan with the PlanValidator and, if it is solved and valid, writes it (atomically)
// to --out. Progress goes to stderr; the last line of stdout is one JSON object (solved, valid,
// method, mcr, status, moves, seconds, first_moves and first_seconds (the first solution, before
// --improve shortened it), duration (seconds of arm motion as `export` times it), labels_computed: the labels the searches computed on
// request, about one per edge reached, kept in the cache afterwards, ...). Exit codes: 0 solved
// and valid, 1 not solved, 2 bad input, 3 a plan the validator rejected (nothing is written
// then).

#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "numeric_options.hpp"
#include "output_check.hpp"
#include "problem_environment.hpp"
#include "rearrange/bench/solve_problem.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/planners/method_factory.hpp"
#include "rearrange/world/json_text.hpp"
#include "rearrange/world/plan_io.hpp"

namespace rearrange::cli {
namespace {

namespace fs = std::filesystem;

struct SolveOptions {
  ProblemArguments input;
  std::string method;
  std::string mcr = "greedy";
  const CLI::Option* mcrOption = nullptr;  ///< to tell a given --mcr from the default
  std::uint64_t seed = 1;
  double timeLimit = 60.0;
  std::uint64_t workLimit = 0;
  double improveSeconds = kDefaultImproveSeconds;
  std::string out;
};

int run(const SolveOptions& o) {
  // The method is checked before the environment is built (which may take minutes).
  requireMethod(o.method, "--method");
  rearrange::MethodOptions methodOptions;
  methodOptions.mcr = rearrange::parseMcrStrategy(o.mcr);
  methodOptions.improve.seconds = o.improveSeconds;
  checkMcrTakesEffect(*o.mcrOption, {o.method}, o.improveSeconds);
  const bool usesMcr = rearrange::usesMcr(o.method);
  // A plan that could not be written would be found out only after the solve.
  if (!o.out.empty()) checkOutputFile(o.out);
  checkOutputIsNoInput("--out", o.out, {o.input.problem});
  const ProblemEnvironment env = loadProblemEnvironment(o.input, [&](const world::Problem& p) {
    checkOutputIsNoInput("--out", o.out, sceneInputFiles(*p.scene));
  });
  const world::Problem& problem = env.problem;
  ArmSpace& space = *env.space;
  // The package.xml files the robot's package search read are known once it is loaded.
  checkOutputIsNoInput("--out", o.out, robotInputFiles(space.armWorld().model()));

  std::cerr << "solving " << problem.objects.size() << " objects with " << o.method
            << (usesMcr ? " (MCR " + o.mcr + ")" : "") << std::endl;
  const bench::ProblemSolution solution =
      bench::solveProblem(space, problem, env.instance, o.method, o.seed, methodOptions,
                          RunLimits{o.timeLimit, o.workLimit});
  const MethodRun& run = solution.run;
  keepComputedLabels(env);

  nlohmann::json out = {{"problem", o.input.problem},
                        {"method", o.method},
                        {"mcr", usesMcr ? nlohmann::json(o.mcr) : nlohmann::json(nullptr)},
                        {"seed", o.seed},
                        {"solved", run.solved()},
                        {"status", toString(run.status)},
                        {"moves", run.plan.moves.size()},
                        {"seconds", run.seconds},
                        {"first_moves", run.data.firstSolutionMoves},
                        {"first_seconds", run.data.firstSolutionSeconds},
                        {"precompute_seconds", space.info().seconds},
                        {"from_cache", space.info().fromCache},
                        {"labels_computed", space.labels().labelsComputed()},
                        {"valid", nullptr},
                        {"plan", nullptr}};
  int code = 1;
  if (solution.validation) {
    const validate::ValidationReport& report = *solution.validation;
    out["valid"] = report.valid();
    out["states_checked"] = report.statesChecked;
    out["duration"] = *solution.duration;
    if (report.valid()) {
      code = 0;
      if (!o.out.empty()) {
        world::writePlan(o.out, run.plan, problem, space.posePool());
        out["plan"] = o.out;
      }
    } else {
      code = 3;
      out["violation"] = report.violation->message();
      std::cerr << "invalid plan: " << printable(report.violation->message()) << std::endl;
    }
  }
  std::cout << world::jsonText(out) << std::endl;
  return code;
}

const CommandRegistrar registrar([](CLI::App& app) -> std::function<int()> {
  auto options = std::make_shared<SolveOptions>();
  CLI::App* sub = app.add_subcommand("solve",
                                     "Solve a problem file with one method; validate the plan and "
                                     "write it (exit 0 solved, 1 not, 3 invalid)");
  options->input.addTo(*sub);
  sub->add_option("--method", options->method, "The method: " + joinedNames(methodNames()))
      ->required();
  options->mcrOption = addMcrOption(*sub, options->mcr);
  addInteger(*sub, "--seed", options->seed, "Seed of the method's random choices");
  addSeconds(*sub, "--time-limit", options->timeLimit,
             "Seconds the method may run (0 or inf: no limit)");
  addInteger(*sub, "--work-limit", options->workLimit,
             "Work units the method may count (0: no limit; deterministic)");
  addImproveOption(*sub, options->improveSeconds);
  sub->add_option("--out", options->out, "Plan file to write if solved and valid");
  return [options] { return run(*options); };
});

}  // namespace
}  // namespace rearrange::cli
