// Google Benchmark kernels of the arm roadmap on the shelf (data/scenes/shelf.json, default
// roadmap options, built once into the default cache directory):
//   - the labels of one edge against the whole pose pool, transit and transfer (edges cycled);
//   - an MCR move query of a back object with the 12 objects' start and goal poses as the soft
//     set, with every label computed during the query (cold) and served from the cache (warm);
//   - loading the environment from the disk cache.

#include <benchmark/benchmark.h>

#include <iostream>

#include "rearrange/arm/arm_space.hpp"
#include "rearrange/arm/roadmap_cache.hpp"

namespace rearrange {
namespace {

const std::string kScene = std::string(REARRANGE_DATA_DIR) + "/scenes/shelf.json";

ArmSpace& shelf() {
  static const std::unique_ptr<ArmSpace> space = [] {
    ArmSpaceOptions options;
    options.log = [](const std::string& line) { std::cerr << line << "\n"; };
    return ArmSpace::load(kScene, options);
  }();
  return *space;
}

/// Edges in the order the benchmark cycles through them: every 7th edge of the graph.
std::vector<EdgeId> edgeSample(const roadmap::LabeledGraph& graph) {
  std::vector<EdgeId> edges;
  for (EdgeId e = 0; e < static_cast<EdgeId>(graph.edgeCount()); e += 7) edges.push_back(e);
  return edges;
}

void labelsOfOneEdge(benchmark::State& state, const roadmap::LabelMode& mode) {
  ArmSpace& space = shelf();
  const roadmap::LabeledGraph& graph = space.graph();
  const std::vector<EdgeId> edges = edgeSample(graph);
  const auto poses = static_cast<PoseId>(space.poseCount());
  std::size_t i = 0, labels = 0, blocked = 0;
  for (auto _ : state) {
    const EdgeId e = edges[i++ % edges.size()];
    if (space.labels().edgeBlocked(e, mode)) {
      ++blocked;
      continue;
    }
    const std::vector<PoseId> found =
        space.labels().motionLabels(graph.configuration(graph.edgeSource(e)),
                                    graph.configuration(graph.edgeTarget(e)), mode, 0, poses);
    labels += found.size();
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["poses"] = static_cast<double>(poses);
  state.counters["labels_per_edge"] =
      static_cast<double>(labels) / static_cast<double>(state.iterations());
  state.counters["blocked_fraction"] =
      static_cast<double>(blocked) / static_cast<double>(state.iterations());
}

void BM_TransitLabelsOfOneEdge(benchmark::State& state) {
  labelsOfOneEdge(state, roadmap::LabelMode::transit());
}
BENCHMARK(BM_TransitLabelsOfOneEdge)->Unit(benchmark::kMicrosecond);

void BM_TransferLabelsOfOneEdge(benchmark::State& state) {
  labelsOfOneEdge(state, roadmap::LabelMode::transfer(0, 4));
}
BENCHMARK(BM_TransferLabelsOfOneEdge)->Unit(benchmark::kMicrosecond);

/// The 12 objects: starts on the 3 x 4 grid, goals mirrored front to back (the back row goes to
/// the front), so every start and goal pose is a soft obstacle of the others' moves.
struct TwelveObjects {
  std::vector<PoseId> start, goal;
};

const TwelveObjects& twelve() {
  static const TwelveObjects objects = [] {
    ArmSpace& space = shelf();
    const world::SupportRegion& bin = space.scene().regions[0];
    TwelveObjects o;
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 4; ++col) {
        auto at = [&](int r) {
          const Eigen::Vector2d xy =
              bin.toWorld(Eigen::Vector2d((r - 1) * 0.095, (col - 1.5) * 0.095));
          return space.addPose(0, world::makePlacement(xy.x(), xy.y(), bin.z));
        };
        o.start.push_back(at(row));
        o.goal.push_back(at(2 - row));
      }
    return o;
  }();
  return objects;
}

void mcrQuery(benchmark::State& state, bool cold) {
  ArmSpace& space = shelf();
  const TwelveObjects& objects = twelve();
  MoveQuery q;
  q.object = 9;  // back row, second column: its goal is at the front
  q.from = objects.start[9];
  q.to = objects.goal[9];
  for (ObjectId o = 0; o < 12; ++o)
    if (o != q.object) {
      q.soft.push_back(objects.start[o]);
      q.soft.push_back(objects.goal[o]);
    }
  std::size_t labels = 0, expanded = 0, computed = 0;
  for (auto _ : state) {
    if (cold) {
      state.PauseTiming();
      space.labels().clearCache();
      state.ResumeTiming();
    }
    const MoveResult r = space.findMove(q.with(mcr::Strategy::Greedy), Termination::never());
    if (!r.found) state.SkipWithError("no move found");
    labels += r.labels.size();
    expanded += r.counters.nodesExpanded;
    computed += r.counters.labelsComputed;
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["labels"] = static_cast<double>(labels) / n;
  state.counters["expanded"] = static_cast<double>(expanded) / n;
  state.counters["labels_computed"] = static_cast<double>(computed) / n;
}

void BM_McrMoveShelf12Cold(benchmark::State& state) { mcrQuery(state, true); }
BENCHMARK(BM_McrMoveShelf12Cold)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_McrMoveShelf12Warm(benchmark::State& state) { mcrQuery(state, false); }
BENCHMARK(BM_McrMoveShelf12Warm)->Unit(benchmark::kMillisecond);

void BM_CacheLoad(benchmark::State& state) {
  ArmSpace& space = shelf();
  const arm::RoadmapCache cache(
      arm::RoadmapCache::defaultDirectory(),
      arm::RoadmapCache::environmentKey(space.armWorld(), space.roadmapOptions()));
  std::size_t vertices = 0;
  for (auto _ : state) {
    const std::unique_ptr<arm::ArmRoadmap> loaded = cache.loadRoadmap(space.armWorld());
    if (!loaded) {
      state.SkipWithError("no cached roadmap");
      break;
    }
    vertices = loaded->graph.vertexCount();
  }
  state.counters["vertices"] = static_cast<double>(vertices);
}
BENCHMARK(BM_CacheLoad)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rearrange

BENCHMARK_MAIN();
