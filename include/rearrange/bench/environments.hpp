#pragma once
/// @file
/// The benchmark environments by name: tabletop, shelf and beer (the arm, from data/scenes) and
/// planar (a disc gripper, for fast pipeline tests and large k).

#include <memory>
#include <string>
#include <vector>

#include "rearrange/bench/environment.hpp"

namespace rearrange::bench {

/// Options of the named environments: data and cache folders, roadmap size and seed, quiet.
struct EnvironmentOptions {
  std::string dataDir;   ///< folder holding scenes/ and robots/
  std::string cacheDir;  ///< roadmap cache folder ("" = the default cache folder)
  int roadmapVertices = 0;  ///< 0 = the environment's default
  std::uint64_t seed = 1;   ///< roadmap seed
  bool quiet = false;       ///< no progress output on stderr
};

/// Names of the environments, in the paper's order, then planar.
const std::vector<std::string>& environmentNames();

/// The default k values of the reproduction for an environment (tabletop 2..16, shelf 2..12,
/// beer 6, planar 2..16).
std::vector<int> defaultObjectCounts(const std::string& name);

/// Checks, before the environment `name` is built, that it takes each object count of `counts`
/// (ArmBenchmarkEnvironment::objectCounts(), PlanarBenchmarkEnvironment::kGoals).
/// @throws Error(UnknownName, "--env") for an unknown name; Error(InvalidArgument, "--objects")
///         naming the first k it does not take and the range it does.
void checkObjectCounts(const std::string& name, const std::vector<int>& counts);

/// Builds (or loads from the cache) the environment `name`.
/// @throws Error (UnknownName) for an unknown name, and whatever loading the scene throws.
std::unique_ptr<Environment> makeEnvironment(const std::string& name, const EnvironmentOptions& options);

}  // namespace rearrange::bench
