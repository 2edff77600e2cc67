// `rearrange bench` run as a process: every method stops within max(5 %, 100 ms) of its time limit
// and runs.json records each run's overrun; shard processes (`--jobs 2`) give the same per-run
// results as one process when runs are capped by work, not time; `--mcr exact` is recorded in
// every report and kept by `bench merge`, and a bad mode is refused.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <tuple>

#include "rearrange/core/file_io.hpp"
#include "rearrange/core/version.hpp"
#include "rearrange/planners/method_factory.hpp"
#include "support/arm_test_scene.hpp"
#include "support/cli_run.hpp"

namespace rearrange::testing {
namespace {

/// The records of a finished bench run's runs.json.
nlohmann::json runsOf(const std::string& outDir) {
  return nlohmann::json::parse(readTextFile(outDir + "/runs.json")).at("runs");
}

/// `rearrange bench ARGUMENTS --out OUT` on the shared cache, expected to succeed.
nlohmann::json bench(const std::string& arguments, const std::string& out) {
  const CliRun r = runCli("bench " + arguments + " --cache-dir " + sharedCliCacheDir() +
                          " --no-plots --out " + out);
  EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
  return r.exitCode == 0 ? runsOf(out) : nlohmann::json::array();
}

TEST(BenchCli, EveryMethodStopsNearItsTimeLimitAndTheOverrunIsRecorded) {
  ArmTestDir dir;
  const double limit = 1.0;
  const double tolerance = std::max(0.05 * limit, 0.1);
  const nlohmann::json runs =
      bench("--env shelf-deep --objects 4 --runs 1 --time-limit 1 --vertices 300 --methods all",
            dir.file("out"));
  std::set<std::string> methods;
  int stoppedByTheLimit = 0;
  double maxOverrun = 0.0;
  for (const nlohmann::json& run : runs) {
    const std::string method = run.at("method");
    methods.insert(method);
    const double seconds = run.at("seconds"), overrun = run.at("overrun");
    EXPECT_EQ(run.at("time_limit").get<double>(), limit) << method;
    EXPECT_NEAR(overrun, std::max(0.0, seconds - limit), 1e-6) << method;
    EXPECT_LE(seconds, limit + tolerance) << method << " ran " << seconds << " s";
    stoppedByTheLimit += run.at("status") == "timeout";
    maxOverrun = std::max(maxOverrun, overrun);
  }
  const auto& all = rearrange::methodNames();
  EXPECT_EQ(methods, std::set<std::string>(all.begin(), all.end()));
  EXPECT_GE(stoppedByTheLimit, 1) << "no run met the limit, so none tested it";
  RecordProperty("max_overrun_seconds", std::to_string(maxOverrun));
}

/// Per run (env, k, run, method): solved, moves, plan digest.
std::map<std::tuple<std::string, int, int, std::string>, std::tuple<bool, int, std::string>>
resultsOf(const nlohmann::json& runs) {
  std::map<std::tuple<std::string, int, int, std::string>, std::tuple<bool, int, std::string>> out;
  for (const nlohmann::json& r : runs)
    out[{r.at("env"), r.at("objects"), r.at("run"), r.at("method")}] = {
        r.at("solved"), r.at("moves"), r.at("plan_digest")};
  return out;
}

/// Runs `bench ARGUMENTS` with one and with two jobs; returns the number of solved runs.
int expectSameResultsWithTwoJobs(const std::string& arguments, const ArmTestDir& dir,
                                 const std::string& name, std::size_t runs) {
  const auto one = resultsOf(bench(arguments + " --jobs 1", dir.file(name + "_jobs1")));
  const auto two = resultsOf(bench(arguments + " --jobs 2", dir.file(name + "_jobs2")));
  EXPECT_EQ(one.size(), runs) << name;
  EXPECT_EQ(one, two) << name;
  int solved = 0;
  for (const auto& [run, result] : one) solved += std::get<0>(result);
  return solved;
}

TEST(BenchCli, TwoJobsGiveTheSameRunsAsOneUnderAWorkLimit) {
  ArmTestDir dir;
  const std::size_t methods = rearrange::methodNames().size();
  const int planarSolved = expectSameResultsWithTwoJobs(
      "--env planar --objects 4,8,12 --runs 2 --methods all --work-limit 200 --time-limit 0", dir,
      "planar", 3 * 2 * methods);
  // An arm environment too: shard processes load it from the cache and compute their own labels.
  const int armSolved = expectSameResultsWithTwoJobs(
      "--env tabletop --objects 2 --runs 2 --methods mrs,fmrs,birrt-fmrs --work-limit 100 "
      "--time-limit 0 --vertices 300",
      dir, "tabletop", 2 * 3);
  // Unsolved runs have no plan digest: the comparison needs some solved ones.
  EXPECT_GE(planarSolved, 1);
  EXPECT_GE(armSolved, 1);
}

TEST(BenchCli, ExactMcrIsAcceptedRecordedAndKeptByMerge) {
  ArmTestDir dir;
  const std::string out = dir.file("exact");
  const CliRun r = runCli(
      "bench --env planar --objects 2,4 --runs 2 --methods mrs,fmrs,birrt-fmrs --mcr exact "
      "--work-limit 300 --time-limit 0 --no-plots --out " +
      out);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;  // 3 if a plan failed validation
  EXPECT_NE(r.err.find("MCR queries (" + rearrange::joinedNames(rearrange::mcrMethodNames()) +
                       "): exact"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("birrt-fmrs [exact]"), std::string::npos) << r.out;
  int solved = 0;
  for (const nlohmann::json& run : runsOf(out)) {
    EXPECT_EQ(run.at("mcr"), run.at("method") == "mrs" ? "" : "exact") << run;
    solved += run.at("solved").get<bool>() && run.at("method") != "mrs";
  }
  EXPECT_GE(solved, 2);
  const std::string csv = readTextFile(out + "/runs.csv");
  EXPECT_EQ(csv.rfind("env,objects,method,mcr,", 0), 0u) << csv;
  EXPECT_NE(csv.find(",birrt-fmrs,exact,"), std::string::npos) << csv;
  // One OMPL log, one experiment, per (environment, k).
  const std::string log = readTextFile(out + "/planar-k2.log");
  EXPECT_NE(log.find("\nbirrt-fmrs\n1 common properties\nmcr STRING = exact\n"), std::string::npos)
      << log;
  EXPECT_NE(log.find("\nExperiment rearrange_planar_k2\n2 experiment properties\n"
                     "environment STRING = planar\nobjects INTEGER = 2\n"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("\n2 runs\n"), std::string::npos) << log;
  EXPECT_NE(readTextFile(out + "/planar-k4.log").find("Experiment rearrange_planar_k4\n"),
            std::string::npos);
  // The version and the commit of the build that made the runs are recorded.
  const std::string commit = kGitCommit;
  EXPECT_EQ(log.rfind(std::string("rearrange version ") + kVersion +
                          (commit == "unknown" ? "" : "+" + commit) + "\n",
                      0),
            0u)
      << log;
  const nlohmann::json protocol =
      nlohmann::json::parse(readTextFile(out + "/runs.json")).at("protocols").at(0);
  EXPECT_EQ(protocol.at("version"), kVersion);
  EXPECT_EQ(protocol.at("git_commit"), commit);
  EXPECT_NE(readTextFile(out + "/summary.md").find("| birrt-fmrs [exact] |"), std::string::npos);

  const std::string merged = dir.file("merged");
  const CliRun m = runCli("bench merge " + out + " --out " + merged);
  ASSERT_EQ(m.exitCode, 0) << m.out << m.err;
  EXPECT_EQ(readTextFile(merged + "/runs.csv"), csv);
  for (const nlohmann::json& run : runsOf(merged))
    EXPECT_EQ(run.at("mcr"), run.at("method") == "mrs" ? "" : "exact") << run;
}

TEST(BenchCli, ImproveInfImprovesUntilNothingShortensThePlanAndMergeKeepsIt) {
  ArmTestDir dir;
  const std::string out = dir.file("unbounded");
  // On these planar fields the Bi-RRT over pick-and-place first moves an object more than once.
  const CliRun r = runCli(
      "bench --env planar --objects 6 --runs 2 --methods birrt-pp --improve inf --time-limit 0 "
      "--work-limit 5000 --no-plots --out " +
      out);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  int shortened = 0;
  for (const nlohmann::json& run : runsOf(out)) {
    ASSERT_TRUE(run.at("solved").get<bool>()) << run;
    EXPECT_LE(run.at("moves"), run.at("first_moves")) << run;
    shortened += run.at("moves") < run.at("first_moves");
  }
  EXPECT_GE(shortened, 1) << "inf is no bound, not no improvement";
  const nlohmann::json protocol =
      nlohmann::json::parse(readTextFile(out + "/runs.json")).at("protocols").at(0);
  EXPECT_EQ(protocol.at("improve_seconds"), "inf");
  const std::string merged = dir.file("merged");
  const CliRun m = runCli("bench merge " + out + " --out " + merged);
  ASSERT_EQ(m.exitCode, 0) << m.out << m.err;
  EXPECT_NE(readTextFile(merged + "/summary.md").find("improvement until nothing shortens"),
            std::string::npos);
}

TEST(BenchCli, ASceneFileRunsTheProtocolUnderItsName) {
  ArmTestDir dir;
  const std::string scene = dir.scene("arm6-tabletop", 0.05, 0);
  const std::string out = dir.file("out");
  const nlohmann::json runs =
      bench("--env " + scene +
                ",planar --objects 2,3 --runs 2 --time-limit 20 --vertices 300 "
                "--methods mrs,birrt-fmrs --view",
            out);
  ASSERT_EQ(runs.size(), 16u);
  int sceneRuns = 0;
  for (const nlohmann::json& run : runs) {
    if (run.at("env") != "arm6-tabletop") continue;
    ++sceneRuns;
    // Every plan the bench reports solved passed its validator.
    EXPECT_EQ(run.at("status"), "exact solution") << run.dump();
    EXPECT_TRUE(run.at("valid").get<bool>()) << run.dump();
  }
  EXPECT_EQ(sceneRuns, 8);
  EXPECT_TRUE(std::filesystem::exists(out + "/views/arm6-tabletop_k3.html"));

  // The scene's goals bound k, which is checked before anything is built; a scene whose name is
  // a named environment's would mix their reports.
  for (const auto& [arguments, message] : std::vector<std::pair<std::string, std::string>>{
           {"--env " + scene + " --objects 13", "k = 13 is out of range for arm6-tabletop (1..12)"},
           {"--env " + dir.scene("tabletop"), "would run under the name 'tabletop'"},
           {"--env " + dir.file("none.json"), "none.json"}}) {
    const CliRun r = runCli("bench " + arguments + " --no-plots --out " + dir.file("bad"));
    EXPECT_EQ(r.exitCode, 2) << arguments << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << arguments << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad"))) << arguments;
  }
}

TEST(BenchCli, AnUnknownMcrStrategyExits2NamingTheOption) {
  ArmTestDir dir;
  const CliRun r =
      runCli("bench --env planar --objects 2 --runs 1 --mcr optimal --out " + dir.file("out"));
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--mcr"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'optimal'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
}

}  // namespace
}  // namespace rearrange::testing
