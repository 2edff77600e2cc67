// mRS (plain, and skipping visited sets of moved objects), fmRS and buffer allocation as
// standalone solvers on PlanarSpace fields of growing k: arguments k and the field (0:
// planarOpenField, 1: planarClutteredField). For each the instances are the fields of seeds 1..6
// that mRS solves within 5000 queries (so every primitive faces monotone instances); one
// benchmark iteration solves all of them.
// Counters per instance: solved (fraction reaching the goal), queries and nodes expanded. Each
// space's label cache is warmed by one call of each primitive before timing.
// BM_BufferOrder: the search of bufferOrder() alone on n objects with random labels (each start
// on another's path with probability 0.35, a goal 0.2), the 2^n subsets exact.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include "rearrange/core/rng.hpp"
#include "rearrange/primitives/buffer_allocation.hpp"
#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/mrs.hpp"
#include "rearrange/space/planar_scenes.hpp"

using namespace rearrange;

namespace {

struct Case {
  Instance instance;
  std::unique_ptr<PlanarSpace> space;
};

const std::vector<Case>& monotoneFields(int k, bool cluttered) {
  static std::map<std::pair<int, bool>, std::vector<Case>> cache;
  auto it = cache.find({k, cluttered});
  if (it != cache.end()) return it->second;
  std::vector<Case>& cases = cache[{k, cluttered}];
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    PlanarProblem p = cluttered ? planarClutteredField(k, seed) : planarOpenField(k, seed);
    auto space = std::make_unique<PlanarSpace>(p.scene);
    MRS mrs(*space);
    FMRS fmrs(*space);
    const Instance& in = p.instance;
    if (!mrs.extend(in.start, in.goal, false, Termination::afterWork(5000)).complete) continue;
    fmrs.extend(in.start, in.goal, false, Termination::never());
    cases.push_back(Case{in, std::move(space)});
  }
  return cases;
}

template <typename P, typename... Options>
void run(benchmark::State& state, Options... options) {
  const std::vector<Case>& cases =
      monotoneFields(static_cast<int>(state.range(0)), state.range(1) != 0);
  std::vector<P> primitives;
  for (const Case& c : cases) primitives.emplace_back(*c.space, options...);
  double solved = 0, queries = 0, nodes = 0;
  for (auto _ : state) {
    solved = queries = nodes = 0;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const Instance& in = cases[i].instance;
      const ExtendResult r = primitives[i].extend(in.start, in.goal, false, Termination::never());
      solved += r.complete ? 1 : 0;
      queries += static_cast<double>(r.counters.queries);
      nodes += static_cast<double>(r.counters.nodesExpanded);
      benchmark::DoNotOptimize(r.moves.data());
    }
  }
  const double n = std::max<double>(1.0, static_cast<double>(cases.size()));
  state.counters["instances"] = n;
  state.counters["solved"] = solved / n;
  state.counters["queries"] = queries / n;
  state.counters["nodes"] = nodes / n;
}

void BM_Mrs(benchmark::State& state) { run<MRS>(state); }
void BM_MrsSkipVisited(benchmark::State& state) { run<MRS>(state, MrsOptions{true}); }
void BM_Fmrs(benchmark::State& state) { run<FMRS>(state); }
void BM_BufferAllocation(benchmark::State& state) { run<BufferAllocation>(state); }

void BM_BufferOrder(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Rng rng(3);
  std::vector<ObjectId> objects;
  std::vector<PoseId> start, goal;
  for (std::size_t i = 0; i < n; ++i) {
    objects.push_back(static_cast<ObjectId>(i));
    start.push_back(static_cast<PoseId>(i));
    goal.push_back(static_cast<PoseId>(1000 + i));
  }
  std::vector<PathLabels> paths(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      if (rng.bernoulli(0.35)) paths[i].move.push_back(start[j]);
      if (rng.bernoulli(0.2)) paths[i].move.push_back(goal[j]);
    }
    std::sort(paths[i].move.begin(), paths[i].move.end());
  }
  BufferOrder order;
  for (auto _ : state) {
    order = bufferOrder(objects, paths, Arrangement(start), Arrangement(goal));
    benchmark::DoNotOptimize(order.order.data());
  }
  state.counters["buffered"] = static_cast<double>(order.buffered.size());
}

}  // namespace

BENCHMARK(BM_Mrs)->ArgsProduct({{2, 4, 6, 8}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MrsSkipVisited)->ArgsProduct({{2, 4, 6, 8}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fmrs)->ArgsProduct({{2, 4, 6, 8}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BufferAllocation)->ArgsProduct({{2, 4, 6, 8}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BufferOrder)->Arg(8)->Arg(12)->Arg(16)->Arg(20)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
