#pragma once
// A problem file with its scene's arm environment (built or loaded from the disk cache, every
// label of the scene's roadmap precomputed once) and its instance in pose ids: what `solve` and
// `explain` both start from. Progress goes to stderr.

#include <iostream>
#include <memory>
#include <string>

#include "rearrange/space/arm_environment.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::cli {

struct ProblemEnvironment {
  world::Problem problem;
  std::unique_ptr<ArmSpace> space;
  Instance instance;
};

/// @throws Error as world::Problem::load(), loadArmSpace() and ArmSpace::instance() do.
inline ProblemEnvironment loadProblemEnvironment(const std::string& problemPath,
                                                 const std::string& cacheDirectory,
                                                 int vertices) {
  ProblemEnvironment env{world::Problem::load(problemPath), nullptr, {}};
  ArmEnvironmentOptions options;
  options.cacheDirectory = cacheDirectory;
  options.roadmap.vertices = vertices;
  // The problem's own poses are labelled incrementally, only on the edges that pass near them.
  options.precomputeTransitLabels = true;
  options.precomputeTransferLabels = true;
  options.log = [](const std::string& line) { std::cerr << line << std::endl; };
  std::cerr << "environment: " << env.problem.scene->source << std::endl;
  env.space = loadArmSpace(env.problem.scene->source, options);
  env.instance = env.space->instance(env.problem);
  return env;
}

}  // namespace rearrange::cli
