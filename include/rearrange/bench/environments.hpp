#pragma once
/// @file
/// The benchmark environments by name: tabletop, shelf and beer (the arm, from data/scenes) and
/// planar (a disc gripper, for fast pipeline tests and large k).

#include <map>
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
  /// Scene files run as environments (`--env path/to/scene.json`), by their labels
  /// (sceneEnvironmentLabel()).
  std::map<std::string, std::string> sceneFiles;
};

/// True when the --env item `item` is a scene file (it ends in ".json"), not a name.
bool isSceneFile(const std::string& item);

/// True when `label` can name a scene file's environment: letters, digits, '-' and '_' only (it
/// names report files), and no named environment's name.
bool isSceneLabel(const std::string& label);

/// The name a scene file runs under in reports and file names: its stem.
/// @throws Error(InvalidArgument, "--env") for a stem that is a named environment's, or holds
///         other characters than letters, digits, '-' and '_' (it names report files).
std::string sceneEnvironmentLabel(const std::string& path);

/// Names of the environments, in the paper's order, then planar.
const std::vector<std::string>& environmentNames();

/// The default k values of the reproduction for an environment (tabletop 2..16, shelf 2..12,
/// beer 6, planar 2..16; a scene file of `options`: 2 and 4).
std::vector<int> defaultObjectCounts(const std::string& name,
                                     const EnvironmentOptions& options = {});

/// Checks, before the environment `name` is built, that it takes each object count of `counts`
/// (ArmBenchmarkEnvironment::objectCounts(), PlanarBenchmarkEnvironment::kGoals; a scene file
/// of `options`, 1 to ArmBenchmarkEnvironment::kMaxSceneGoals: how many goals it has is known
/// once it is built).
/// @throws Error(UnknownName, "--env") for an unknown name; Error(InvalidArgument, "--objects")
///         naming the first k it does not take and the range it does.
void checkObjectCounts(const std::string& name, const std::vector<int>& counts,
                       const EnvironmentOptions& options = {});

/// Builds (or loads from the cache) the environment `name` (a scene file's label among them).
/// @throws Error (UnknownName) for an unknown name, and whatever loading the scene throws.
std::unique_ptr<Environment> makeEnvironment(const std::string& name, const EnvironmentOptions& options);

}  // namespace rearrange::bench
