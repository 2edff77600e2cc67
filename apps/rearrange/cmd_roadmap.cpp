// `rearrange roadmap SCENE.json`: builds the arm environment of a scene (pose pool, grasp IK,
// C-space roadmap), or loads it from the disk cache, printing progress on stderr and, as the last
// line of stdout, one JSON object: vertices, edges, grasp_nodes, poses, reachable_poses, seconds,
// from_cache, cache_file and the label entries loaded and precomputed. `--precompute-labels` also
// computes every edge's labels in every mode (ArmSpace::LabelPolicy::Everything) and saves them.

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "numeric_options.hpp"
#include "rearrange/arm/arm_space.hpp"
#include "rearrange/arm/roadmap_cache.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/world/json_text.hpp"

namespace rearrange::cli {
namespace {

namespace fs = std::filesystem;

struct RoadmapCommandOptions {
  std::string scene;
  std::string cacheDir;
  bool noCache = false;
  int vertices = arm::ArmRoadmapOptions().vertices;
  int neighbors = arm::ArmRoadmapOptions().neighbors;
  std::uint64_t seed = arm::ArmRoadmapOptions().seed;
  int threads = arm::ArmRoadmapOptions().threads;
  bool precomputeLabels = false;
};

int run(const RoadmapCommandOptions& o) {
  if (o.noCache && !o.cacheDir.empty())
    throw Error(ErrorKind::InvalidArgument, "--cache-dir",
                "is neither read nor written with --no-cache; leave one of them out");
  // The cache is what this command makes: a directory it cannot write, or would not use (where
  // other commands warn and go on), is refused up front.
  if (!o.noCache) {
    const std::string directory =
        o.cacheDir.empty() ? arm::RoadmapCache::defaultDirectory() : o.cacheDir;
    checkOutputDirectory(directory);
    const std::string why = arm::RoadmapCache::distrust(directory);
    if (!why.empty())
      throw Error(ErrorKind::Io, directory, "cannot use the cache directory: " + why);
  }
  ArmSpaceOptions options;
  options.useCache = !o.noCache;
  options.cacheDirectory = o.cacheDir;
  options.roadmap.vertices = o.vertices;
  options.roadmap.neighbors = o.neighbors;
  options.roadmap.seed = o.seed;
  options.roadmap.threads = o.threads;
  options.log = progressToStderr;
  const std::unique_ptr<ArmSpace> space = ArmSpace::load(o.scene, options);
  // The file's name is the environment's key, known only once the scene is read: something
  // other than a file in its place (a FIFO, a directory) is found when the save fails.
  const std::string& cacheFile = space->info().cacheFile;
  std::error_code ignored;
  if (!o.noCache && !fs::is_regular_file(fs::symlink_status(cacheFile, ignored)))
    throw Error(ErrorKind::Io, cacheFile,
                "the roadmap was built but could not be saved there (see the warning above)");
  std::size_t labelsComputed = 0;
  if (o.precomputeLabels) {
    const ArmSpace::PreparedLabels labels =
        space->prepareLabels(ArmSpace::LabelPolicy::Everything, options.log);
    labelsComputed = labels.computed;
    if (labels.environmentSaved > 0)
      std::cerr << "cache: saved " << labels.environmentSaved << " label entries" << std::endl;
  }

  const roadmap::LabeledGraph& graph = space->graph();
  std::size_t graspNodes = 0, roadmapNodes = 0;
  for (VertexId v = 0; v < static_cast<VertexId>(graph.vertexCount()); ++v) {
    if (graph.kind(v) == roadmap::VertexKind::Grasp) ++graspNodes;
    if (graph.kind(v) == roadmap::VertexKind::Roadmap) ++roadmapNodes;
  }
  std::size_t reachable = 0;
  for (TypeId t = 0; t < static_cast<TypeId>(space->scene().types.size()); ++t)
    reachable += space->reachablePoses(t).size();
  const ArmSpaceInfo& info = space->info();
  const nlohmann::json out = {
      {"scene", o.scene},
      {"vertices", graph.vertexCount()},
      {"edges", graph.edgeCount()},
      {"roadmap_vertices", roadmapNodes},
      {"grasp_nodes", graspNodes},
      {"poses", space->poseCount()},
      {"reachable_poses", reachable},
      {"seconds", info.seconds},
      {"from_cache", info.fromCache},
      {"cache_file", info.cacheFile},
      {"labels_loaded", info.labelsLoaded},
      {"labels_precomputed", labelsComputed},
  };
  std::cout << world::jsonText(out) << std::endl;
  return 0;
}

const CommandRegistrar registrar([](CLI::App& app) -> std::function<int()> {
  auto options = std::make_shared<RoadmapCommandOptions>();
  CLI::App* sub =
      app.add_subcommand("roadmap", "Build (or load from the cache) the arm roadmap of a scene");
  sub->add_option("scene", options->scene, "Scene file (JSON)")->required();
  addCacheDirOption(*sub, options->cacheDir);
  sub->add_flag("--no-cache", options->noCache, "Neither read nor write the cache");
  addInteger(*sub, "--vertices", options->vertices, "Roadmap samples", 1, kMaxRoadmapVertices);
  addInteger(*sub, "--neighbors", options->neighbors,
             "Nearest vertices each vertex tries to join (at most " +
                 std::to_string(arm::kMaxNeighbors) +
                 ": the candidate edges grow with it times every pre-grasp and retreat vertex)",
             1, arm::kMaxNeighbors);
  addInteger(*sub, "--seed", options->seed, "Seed of every random choice");
  addInteger(*sub, "--threads", options->threads, "Worker threads", 1, 1024);
  sub->add_flag("--precompute-labels", options->precomputeLabels,
                "Compute and cache every edge's labels in every mode a search can ask for (what "
                "bench does; solve --precompute does it for a problem)");
  return [options] { return run(*options); };
});

}  // namespace
}  // namespace rearrange::cli
