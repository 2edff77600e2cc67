// mRS against fmRS as standalone monotone solvers on PlanarSpace open fields of growing k.
// For each k the instances are the open fields of seeds 1..6 that mRS solves within 5000 queries
// (so both primitives face monotone instances); one benchmark iteration solves all of them.
// Counters per instance: solved (fraction reaching the goal), queries and nodes expanded. Each
// space's label cache is warmed by one call of each primitive before timing.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <vector>

#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/mrs.hpp"
#include "rearrange/space/planar_space.hpp"

using namespace rearrange;

namespace {

struct Case {
  Instance instance;
  std::unique_ptr<PlanarSpace> space;
};

const std::vector<Case>& monotoneOpenFields(int k) {
  static std::map<int, std::vector<Case>> cache;
  auto it = cache.find(k);
  if (it != cache.end()) return it->second;
  std::vector<Case>& cases = cache[k];
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    PlanarProblem p = planarOpenField(k, seed);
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

template <typename P>
void run(benchmark::State& state) {
  const std::vector<Case>& cases = monotoneOpenFields(static_cast<int>(state.range(0)));
  std::vector<P> primitives;
  for (const Case& c : cases) primitives.emplace_back(*c.space);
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
  const double n = static_cast<double>(cases.size());
  state.counters["instances"] = n;
  state.counters["solved"] = solved / n;
  state.counters["queries"] = queries / n;
  state.counters["nodes"] = nodes / n;
}

void BM_Mrs(benchmark::State& state) { run<MRS>(state); }
void BM_Fmrs(benchmark::State& state) { run<FMRS>(state); }

}  // namespace

BENCHMARK(BM_Mrs)->DenseRange(2, 8, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fmrs)->DenseRange(2, 8, 2)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
