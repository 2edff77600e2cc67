// The benchmark runner and reporters in process, on the planar environment (fast, no roadmap
// build): every method runs every instance, returned plans are validated, shards cover each run
// once, work-capped runs repeat exactly, and the reports round-trip. This is also the bench
// layer's test under the sanitizers (the arm environments are too slow there).

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "rearrange/bench/environments.hpp"
#include "rearrange/bench/reporters.hpp"
#include "rearrange/bench/runner.hpp"

namespace rearrange::bench {
namespace {

std::unique_ptr<Environment> planar() {
  EnvironmentOptions options;
  options.dataDir = REARRANGE_DATA_DIR;
  options.quiet = true;
  return makeEnvironment("planar", options);
}

BenchmarkRequest request() {
  BenchmarkRequest r;
  r.objectCounts = {2, 6};
  r.methods = {"mrs", "fmrs", "prm-mrs", "prm-fmrs", "birrt-pp", "birrt-mrs", "birrt-fmrs"};
  r.runs = 2;
  r.timeLimit = 0;
  r.workLimit = 300;
  return r;
}

using RunKey = std::tuple<int, std::string, int>;  // k, method, run

std::map<RunKey, RunRecord> byRun(const std::vector<RunRecord>& records) {
  std::map<RunKey, RunRecord> out;
  for (const RunRecord& r : records) out.emplace(RunKey{r.objects, r.method, r.run}, r);
  return out;
}

TEST(PlanarBenchmark, EveryMethodRunsEveryInstanceAndEverySolutionIsValid) {
  const auto env = planar();
  const std::vector<RunRecord> records = runBenchmark(*env, request());
  ASSERT_EQ(records.size(), 2u * 7u * 2u);
  int solved = 0;
  for (const RunRecord& r : records) {
    EXPECT_FALSE(r.invalidPlan()) << r.method << " k=" << r.objects << ": " << r.invalidReason;
    EXPECT_EQ(r.solved, r.status == "exact solution") << r.method << " " << r.status;
    if (r.solved) {
      EXPECT_GE(r.moves, 1);
      EXPECT_FALSE(r.planDigest.empty());
    }
    solved += r.solved;
  }
  EXPECT_GT(solved, 14);  // the 2-object instances at least
  // The same instance for every method: the k = 2 instances are solved by all of them.
  for (const RunRecord& r : records) {
    if (r.objects == 2) {
      EXPECT_TRUE(r.solved) << r.method << " run " << r.run;
    }
  }
}

TEST(PlanarBenchmark, ShardsCoverEachRunOnceAndWorkCappedRunsRepeat) {
  const auto env = planar();
  const std::map<RunKey, RunRecord> whole = byRun(runBenchmark(*env, request()));
  std::vector<RunRecord> sharded;
  for (int i = 0; i < 3; ++i) {
    BenchmarkRequest r = request();
    r.shardIndex = i;
    r.shardCount = 3;
    EXPECT_EQ(runBenchmark(*env, r).size(), shardRunCount(r));
    const std::vector<RunRecord> part = runBenchmark(*env, r);
    sharded.insert(sharded.end(), part.begin(), part.end());
  }
  ASSERT_EQ(sharded.size(), whole.size());
  const std::map<RunKey, RunRecord> merged = byRun(sharded);
  ASSERT_EQ(merged.size(), whole.size()) << "a run appears in two shards";
  for (const auto& [key, r] : whole) {
    const RunRecord& s = merged.at(key);
    EXPECT_EQ(s.solved, r.solved);
    EXPECT_EQ(s.moves, r.moves);
    EXPECT_EQ(s.planDigest, r.planDigest);
    EXPECT_EQ(s.status, r.status);
  }
}

TEST(PlanarBenchmark, RunsRoundTripThroughJsonAndCsvHasOneRowEach) {
  const auto env = planar();
  const std::vector<RunRecord> records = runBenchmark(*env, request());
  const std::vector<RunRecord> back = runsFromJson(runsToJson(records, {}), "runs.json").records;
  ASSERT_EQ(back.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(back[i].method, records[i].method);
    EXPECT_EQ(back[i].solved, records[i].solved);
    EXPECT_EQ(back[i].planDigest, records[i].planDigest);
  }
  const std::string csv = runsToCsv(records);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            records.size() + 1);
}

}  // namespace
}  // namespace rearrange::bench
