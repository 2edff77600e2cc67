#pragma once
/// @file
/// Runs the benchmark protocol of docs/benchmarks.md in one environment: for every k and run index
/// an instance drawn from the seed, solved by every requested method (each sees the same instance),
/// every returned plan checked by the environment's validator. A shard (I of N) takes every N-th
/// run of the enumeration, so shards together cover each run exactly once.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rearrange/bench/environment.hpp"
#include "rearrange/bench/run_record.hpp"
#include "rearrange/planners/method_factory.hpp"

namespace rearrange::bench {

/// What runBenchmark() runs: object counts, methods, runs, limits, seed and shard.
struct BenchmarkRequest {
  std::vector<int> objectCounts;     ///< k values
  std::vector<std::string> methods;  ///< method names (planners/method_factory.hpp)
  MethodOptions methodOptions;       ///< given to every method (the MCR strategy)
  int runs = 15;                     ///< instances per (k)
  double timeLimit = 10.0;           ///< seconds per run (0: none; >= 0)
  std::uint64_t workLimit = 0;       ///< work units per run (0: none); makes runs deterministic
  std::uint64_t seed = 1;
  int shardIndex = 0;
  int shardCount = 1;
  /// Asked before each run: true ends the benchmark there, with the runs finished (an
  /// interrupted run still writes its reports).
  std::function<bool()> stop;
};

/// One finished run, reported to the progress callback of runBenchmark().
struct BenchmarkProgress {
  std::size_t done = 0;
  std::size_t total = 0;
  std::size_t solved = 0;
  double elapsedSeconds = 0.0;
};

/// Checks what a request can be checked for without its environment (every k >= 1, runs >= 1,
/// a time limit >= 0, methods given, a valid shard): the CLI calls it before building anything.
/// @throws Error(InvalidArgument) naming the option at fault.
void checkRequest(const BenchmarkRequest& request);

/// The seed of instance `run` with k objects in `env`, derived from the user's seed.
std::uint64_t instanceSeed(std::uint64_t seed, const std::string& env, int k, int run);

/// Number of runs this shard of the request performs.
std::size_t shardRunCount(const BenchmarkRequest& request);

/// Called for every plan the validator accepted, with its record and instance (to keep plans).
using PlanCallback = std::function<void(const RunRecord&, const Instance&, const Plan&)>;

/// Runs this shard of the request; `onRun` is called after every run (for progress output),
/// `onPlan` after every run that solved its instance, before `onRun`.
/// @throws Error (InvalidArgument) for a bad request (k out of range, no methods, bad shard).
std::vector<RunRecord> runBenchmark(
    Environment& env, const BenchmarkRequest& request,
    const std::function<void(const RunRecord&, const BenchmarkProgress&)>& onRun = {},
    const PlanCallback& onPlan = {});

/// The files emitProblems() writes for the environment `env`: `<env>_k<k>_run<r>.json` for every
/// k and run of the request, in the order written (the CLI checks them before the work).
std::vector<std::string> problemFiles(const std::string& env, const BenchmarkRequest& request);

/// Writes the instances of the request (every k and run, ignoring shards) as the problemFiles()
/// in `dir`.
void emitProblems(Environment& env, const BenchmarkRequest& request, const std::string& dir);

}  // namespace rearrange::bench
