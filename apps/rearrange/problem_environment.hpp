#pragma once
// A problem file with its scene's arm environment (built or loaded from the disk cache, every
// label of the scene's roadmap and of the problem's own poses computed once) and its instance in
// pose ids: what `solve` and `explain` both start from. Progress goes to stderr.

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include "numeric_options.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/space/arm_space.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::cli {

/// The command-line arguments that choose a problem and its environment.
struct ProblemArguments {
  std::string problem;
  std::string cacheDir;
  int vertices = roadmap::ArmRoadmapOptions().vertices;

  /// Adds the positional problem file, --cache-dir and --vertices to `command`.
  void addTo(CLI::App& command) {
    command.add_option("problem", problem, "Problem file (JSON)")->required();
    command.add_option(
        "--cache-dir", cacheDir,
        "Environment cache directory (default $XDG_CACHE_HOME/rearrange or ~/.cache/rearrange)");
    addInteger(command, "--vertices", vertices, "Roadmap samples of the environment", 1,
               kMaxRoadmapVertices);
  }
};

struct ProblemEnvironment {
  world::Problem problem;
  std::unique_ptr<ArmSpace> space;
  Instance instance;
};

/// @throws Error as world::Problem::load(), ArmSpace::load() and ArmSpace::instance() do.
inline ProblemEnvironment loadProblemEnvironment(const ProblemArguments& arguments) {
  ProblemEnvironment env{world::Problem::load(arguments.problem), nullptr, {}};
  ArmSpaceOptions options;
  options.cacheDirectory = arguments.cacheDir;
  options.roadmap.vertices = arguments.vertices;
  options.log = [](const std::string& line) { std::cerr << printable(line) << std::endl; };
  std::cerr << "environment: " << printable(env.problem.scene->source) << std::endl;
  env.space = ArmSpace::load(env.problem.scene->source, options);
  env.instance = env.space->instance(env.problem);
  // Every label is computed before planning, timed with the environment: on a new scene the
  // environment's and the problem's own poses in one pass; else the problem's poses alone
  // (loaded when a run of a problem with the same poses saved them).
  const auto started = std::chrono::steady_clock::now();
  const ArmSpace::AddedLabels added = env.space->labelEnvironmentAndAddedPoses(options.log);
  if (added.environmentSaved > 0)
    std::cerr << "cache: saved " << added.environmentSaved << " label entries" << std::endl;
  if (added.loaded > 0 || added.computed > 0)
    std::cerr << "labels: " << added.loaded << " entries loaded, " << added.computed
              << " computed" << std::endl;
  env.space->info().labelsPrecomputed += added.computed;
  env.space->info().seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return env;
}

}  // namespace rearrange::cli
