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
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), records.size() + 1);
}

TEST(PlanarBenchmark, TheMcrStrategyIsRecordedInEveryReportAndExactGivesValidPlans) {
  const auto env = planar();
  BenchmarkRequest r = request();
  r.methods = {"mrs", "fmrs", "birrt-fmrs"};
  r.methodOptions.mcr = mcr::Strategy::Exact;
  const std::vector<RunRecord> records = runBenchmark(*env, r);
  ASSERT_EQ(records.size(), 2u * 3u * 2u);
  int solved = 0;
  for (const RunRecord& rec : records) {
    EXPECT_EQ(rec.mcr, rec.method == "mrs" ? "" : "exact") << rec.method;
    EXPECT_FALSE(rec.invalidPlan())
        << rec.method << " k=" << rec.objects << ": " << rec.invalidReason;
    solved += rec.solved && rec.method != "mrs";
  }
  EXPECT_GE(solved, 4);  // the k = 2 instances at least

  const std::vector<RunRecord> back = runsFromJson(runsToJson(records, {}), "runs.json").records;
  ASSERT_EQ(back.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) EXPECT_EQ(back[i].mcr, records[i].mcr);
  const std::string csv = runsToCsv(records);
  EXPECT_EQ(csv.substr(0, csv.find('\n')).find("env,objects,method,mcr,run,"), 0u) << csv;
  EXPECT_NE(csv.find(",birrt-fmrs,exact,"), std::string::npos);
  EXPECT_NE(csv.find(",mrs,,"), std::string::npos);
  // In the OMPL log the mode is a setting of the planners that use it, not a run property.
  const std::string log = omplLog("planar", 2, records, BenchmarkInfo{});
  EXPECT_NE(log.find("\nobjects INTEGER = 2\n"), std::string::npos) << log;
  EXPECT_EQ(log.find("\nobjects INTEGER\n"), std::string::npos) << "k is not a run property";
  EXPECT_NE(log.find("\nfmrs\n1 common properties\nmcr STRING = exact\n"), std::string::npos)
      << log;
  EXPECT_NE(log.find("\nmrs\n0 common properties\n"), std::string::npos) << log;
  EXPECT_EQ(log.find("mcr STRING\n"), std::string::npos) << log;
  // Greedy and exact runs of one method are separate cells and planners.
  std::vector<RunRecord> both = records;
  for (RunRecord& rec : runBenchmark(*env, request()))
    if (rec.method == "fmrs") both.push_back(rec);
  int fmrsCells = 0;
  for (const CellSummary& c : summarize(both)) fmrsCells += c.method == "fmrs";
  EXPECT_EQ(fmrsCells, 4);  // k = 2 and 6, greedy and exact
  EXPECT_NE(summaryMarkdown(both, BenchmarkInfo{}).find("| fmrs [exact] | 2 |"), std::string::npos);
}

TEST(PlanarBenchmark, RunsFromBeforeTheMcrColumnWereGreedy) {
  const std::string old = R"({"runs": [{"env": "planar", "objects": 2, "method": "fmrs",
      "run": 0, "seed": 1, "solved": true, "valid": true, "status": "exact solution",
      "invalid_reason": "", "seconds": 0.1, "time_limit": 1, "overrun": 0, "moves": 2,
      "primitive_calls": 1, "primitive_seconds": 0.1, "iterations": 0, "start_tree_size": 0,
      "goal_tree_size": 0, "queries": 2, "nodes_expanded": 9, "plan_digest": "00000000000000ab"}]})";
  std::vector<RunRecord> runs = runsFromJson(old, "old.json").records;
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].mcr, "greedy");
}

}  // namespace
}  // namespace rearrange::bench
