// Greedy against exact MCR move queries on PlanarSpace scenes with 12 and 16 objects, and on
// the arm's tabletop environment with 16 objects (BM_Arm*: five instances, the environment
// loaded from the roadmap cache or built there first, which takes minutes once; greedy, exact
// and the queries' feasible form; argument 0: forwards with landmark bounds alone, 1: forwards
// with the pose distance bounds, 2: the default search, which also searches the transit-in from
// the object's grasps back to home).
// The queries are fmRS's (Alg. 2, line 2): for every object, its move from αI to αF with
// soft = αI and αF of all other objects, no hard poses. One iteration runs the queries of every
// object of the scene. The label cache is warmed before timing, so the time is the search
// alone (the performance model's "graph search over cached data"). Counters, per query: nodes
// expanded, |labels| found, and (exact only) how often greedy's answer was as good.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "rearrange/bench/arm_benchmark_environment.hpp"
#include "rearrange/mcr/move_search.hpp"
#include "rearrange/primitives/move_check.hpp"
#include "rearrange/space/planar_scenes.hpp"

using namespace rearrange;

namespace {

/// fmRS's queries of every object of `in` (see the file comment).
std::vector<MoveQuery> fmrsQueries(const Instance& in) {
  std::vector<MoveQuery> queries;
  for (ObjectId o = 0; o < static_cast<ObjectId>(in.objectCount()); ++o) {
    MoveQuery q{o, in.start[o], in.goal[o], {}, {}};
    for (ObjectId j = 0; j < static_cast<ObjectId>(in.objectCount()); ++j)
      if (j != o) q.soft.insert(q.soft.end(), {in.start[j], in.goal[j]});
    queries.push_back(q);
  }
  return queries;
}

struct Scene {
  std::unique_ptr<PlanarSpace> space;
  std::vector<MoveQuery> queries;
  std::vector<std::size_t> greedyLabels;  ///< |labels| of the greedy answer per query
};

/// scene 0: open field, 1: cluttered field; seed 1.
Scene& scene(int kind, int k) {
  static std::map<std::pair<int, int>, Scene> cache;
  auto it = cache.find({kind, k});
  if (it != cache.end()) return it->second;
  Scene& s = cache[{kind, k}];
  const PlanarProblem p = kind == 0 ? planarOpenField(k, 1) : planarClutteredField(k, 1);
  s.space = std::make_unique<PlanarSpace>(p.scene);
  s.queries = fmrsQueries(p.instance);
  for (const MoveQuery& q : s.queries) {
    // Warms the label cache for both strategies.
    s.greedyLabels.push_back(
        s.space->findMove(q.with(mcr::Strategy::Greedy), Termination::never()).labels.size());
    s.space->findMove(q.with(mcr::Strategy::Exact), Termination::never());
  }
  return s;
}

void mcrQueries(benchmark::State& state, mcr::Strategy strategy) {
  Scene& s = scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::vector<MoveQuery> queries;
  for (const MoveQuery& q : s.queries) queries.push_back(q.with(strategy));
  double nodes = 0, labels = 0, greedyOptimal = 0;
  for (auto _ : state) {
    nodes = labels = greedyOptimal = 0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const MoveResult r = s.space->findMove(queries[i], Termination::never());
      nodes += static_cast<double>(r.counters.nodesExpanded);
      labels += static_cast<double>(r.labels.size());
      greedyOptimal += r.labels.size() == s.greedyLabels[i] ? 1 : 0;
      benchmark::DoNotOptimize(r.move.transfer.data());
    }
  }
  const double n = static_cast<double>(s.queries.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.queries.size()));
  state.counters["nodes/query"] = nodes / n;
  state.counters["labels/query"] = labels / n;
  if (strategy == mcr::Strategy::Exact) state.counters["greedy=exact"] = greedyOptimal / n;
  state.SetLabel(state.range(0) == 0 ? "open" : "cluttered");
}

struct ArmScene {
  std::unique_ptr<bench::ArmBenchmarkEnvironment> environment;
  std::vector<MoveQuery> queries;
  std::vector<MoveQuery> feasible;  ///< queries[i] as mRS asks it, the others' starts hard
};

ArmScene& armScene() {
  static ArmScene s = [] {
    ArmScene scene;
    bench::EnvironmentOptions options;
    options.dataDir = REARRANGE_DATA_DIR;
    options.quiet = true;
    scene.environment = std::make_unique<bench::ArmBenchmarkEnvironment>("tabletop", options);
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const Instance in = scene.environment->makeInstance(16, seed);
      for (const MoveQuery& q : fmrsQueries(in)) {
        scene.queries.push_back(q);
        scene.feasible.push_back(feasibleQuery(in.start, q.object, q.to));
      }
    }
    return scene;
  }();
  return s;
}

/// Whole-move queries on the arm, `strategy` (Feasible: their feasible form), by one
/// LayeredSearch set up as state.range(0) says (see the file comment): queries/s (items) and
/// expanded states/s.
void armMoveQueries(benchmark::State& state, mcr::Strategy strategy) {
  const auto setting = state.range(0);
  ArmScene& s = armScene();
  std::vector<MoveQuery> queries = s.feasible;
  if (strategy != mcr::Strategy::Feasible)
    for (std::size_t i = 0; i < queries.size(); ++i) queries[i] = s.queries[i].with(strategy);
  ArmSpace& space = s.environment->armSpace();
  mcr::LayeredSearch search;
  search.setPoseDistanceBounds(setting >= 1);
  search.setStartLayerFromItsEnds(setting >= 2);
  double nodes = 0;
  for (auto _ : state) {
    nodes = 0;
    for (const MoveQuery& q : queries) {
      const TypeId type = space.posePool().type(q.from);
      const MoveResult r = mcr::findMove(search, space.graph(), space.labels(), q, type,
                                         space.graspSet(type).graspClasses());
      nodes += static_cast<double>(r.counters.nodesExpanded);
      benchmark::DoNotOptimize(r.move.transfer.data());
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.queries.size()));
  state.counters["nodes/query"] = nodes / static_cast<double>(s.queries.size());
  state.counters["states/s"] = benchmark::Counter(nodes * static_cast<double>(state.iterations()),
                                                  benchmark::Counter::kIsRate);
  state.SetLabel(setting == 0   ? "forwards, landmarks only"
                 : setting == 1 ? "forwards, pose bounds"
                                : "transit-in from the grasps, pose bounds");
}

void BM_ArmGreedyMcr(benchmark::State& state) { armMoveQueries(state, mcr::Strategy::Greedy); }
void BM_ArmExactMcr(benchmark::State& state) { armMoveQueries(state, mcr::Strategy::Exact); }
void BM_ArmFeasible(benchmark::State& state) { armMoveQueries(state, mcr::Strategy::Feasible); }

void BM_GreedyMcr(benchmark::State& state) { mcrQueries(state, mcr::Strategy::Greedy); }
void BM_ExactMcr(benchmark::State& state) { mcrQueries(state, mcr::Strategy::Exact); }

void sceneArgs(benchmark::internal::Benchmark* b) {
  for (int kind : {0, 1})
    for (int k : {12, 16}) b->Args({kind, k});
  b->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(BM_GreedyMcr)->Apply(sceneArgs);
BENCHMARK(BM_ExactMcr)->Apply(sceneArgs);
BENCHMARK(BM_ArmGreedyMcr)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArmExactMcr)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);  // forwards either way
BENCHMARK(BM_ArmFeasible)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
