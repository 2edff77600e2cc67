#pragma once
// A problem file with its scene's arm environment (built or loaded from the disk cache, with
// its labels: cached, computed up front, or computed by the searches and then kept) and its
// instance in pose ids: what `solve`, `explain` and `view --explain` start from. Progress goes
// to stderr.

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "numeric_options.hpp"
#include "rearrange/arm/arm_space.hpp"
#include "rearrange/arm/problem_space.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::cli {

/// The command-line arguments that choose a problem and its environment.
struct ProblemArguments {
  std::string problem;
  std::string cacheDir;
  int vertices = arm::ArmRoadmapOptions().vertices;
  bool precompute = false;

  /// Adds the positional problem file, --cache-dir, --vertices and --precompute to `command`.
  void addTo(CLI::App& command) {
    command.add_option("problem", problem, "Problem file (JSON)")->required();
    addCacheDirOption(command, cacheDir);
    addInteger(command, "--vertices", vertices, "Roadmap samples of the environment", 1,
               kMaxRoadmapVertices);
    command.add_flag("--precompute", precompute,
                     "Label every roadmap edge before planning where the scene's labels are not "
                     "cached (by default the searches label what they reach, and the cache "
                     "keeps it)");
  }
};

struct ProblemEnvironment {
  world::Problem problem;
  std::unique_ptr<ArmSpace> space;
  Instance instance;
};

/// `checkProblem` runs once the problem and its scene are read, before the environment is built.
/// The environment and its labels are loadProblemSpace()'s (arm/problem_space.hpp).
/// @throws Error as world::Problem::load() and loadProblemSpace() do.
inline ProblemEnvironment loadProblemEnvironment(
    const ProblemArguments& arguments,
    const std::function<void(const world::Problem&)>& checkProblem = {}) {
  ProblemEnvironment env{world::Problem::load(arguments.problem), nullptr, {}};
  if (checkProblem) checkProblem(env.problem);
  ArmSpaceOptions options;
  options.cacheDirectory = arguments.cacheDir;
  options.roadmap.vertices = arguments.vertices;
  options.log = progressToStderr;
  std::cerr << "environment: " << printable(env.problem.scene->source) << std::endl;
  ProblemSpace loaded = loadProblemSpace(
      env.problem, options,
      arguments.precompute ? ArmSpace::LabelPolicy::Everything : ArmSpace::LabelPolicy::Automatic);
  env.space = std::move(loaded.space);
  env.instance = std::move(loaded.instance);
  const ArmSpace::PreparedLabels& labels = loaded.labels;
  if (labels.environmentSaved > 0)
    std::cerr << "cache: saved " << labels.environmentSaved << " label entries" << std::endl;
  if (labels.loaded > 0 || labels.computed > 0)
    std::cerr << "labels: " << labels.loaded << " entries loaded, " << labels.computed
              << " computed" << std::endl;
  if (labels.policy == ArmSpace::LabelPolicy::OnRequest)
    std::cerr << "labels: the searches label the edges they reach that are not cached "
                 "(--precompute: every edge first)"
              << std::endl;
  return env;
}

/// Keeps in the cache what the searches labelled (nothing to do if they labelled nothing).
inline void keepComputedLabels(const ProblemEnvironment& env) {
  if (env.space->labels().labelsComputed() == 0) return;
  if (const std::size_t saved = env.space->saveComputedLabels(progressToStderr))
    std::cerr << "cache: saved " << saved << " label entries" << std::endl;
}

}  // namespace rearrange::cli
