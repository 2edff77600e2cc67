// Tests of the `rearrange solve` and `rearrange validate` subcommands
// (apps/rearrange/cmd_solve.cpp, cmd_validate.cpp), run as processes on the example problems of
// data/problems: exit codes, the JSON line, the plan file written only on success, validate
// accepting it and rejecting a corrupted copy (bad input: tests/cli/test_bad_input.cpp), and
// `--mcr exact` reported in the JSON line. Problems whose file name contains "nonmonotone" must
// not be solved by mRS (complete for monotone instances) and must be by the Bi-RRT with each
// primitive and by PRM(fmRS): in the shelf swap the back object must leave past the front one,
// which has to move away and come back. On the wide shelf the symmetric cups are regrasped, and
// the same plan is refused for cups declared without symmetry.
//
// The arm environments are built with a small roadmap and cached in a directory under the system
// temporary folder, shared by runs (the cache is keyed by the files' contents).

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "rearrange/core/file_io.hpp"
#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kData = REARRANGE_DATA_DIR;
const std::string kRoadmapVertices = "300";

/// A scratch directory for this test process, removed at exit.
const fs::path& scratch() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("rearrange_cli_solve_validate_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup;
  return dir;
}

using rearrange::testing::CliRun;
using rearrange::testing::lastJsonLine;
using rearrange::testing::runCli;

std::string cacheDir() { return rearrange::testing::sharedCliCacheDir(); }

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string problemPath(const std::string& name) { return kData + "/problems/" + name + ".json"; }

/// `rearrange solve` of a problem with a method, writing to a fresh plan path; memoized, so each
/// (problem, method) is solved once per test process.
struct Solved {
  CliRun run;
  std::string plan;  ///< the --out path
};
const Solved& solve(const std::string& problem, const std::string& method) {
  static std::map<std::string, Solved> done;
  const std::string key = problem + " " + method;
  auto it = done.find(key);
  if (it != done.end()) return it->second;
  Solved s;
  s.plan = (scratch() / (fs::path(problem).stem().string() + "." + method + ".plan.json")).string();
  s.run = runCli("solve " + problem + " --method " + method +
                 " --seed 1 --time-limit 120 --cache-dir " + cacheDir() + " --vertices " +
                 kRoadmapVertices + " --out " + s.plan);
  return done.emplace(key, s).first->second;
}

std::vector<std::string> exampleProblems() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kData + "/problems"))
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

void expectSolvedAndValid(const std::string& name, const std::string& method) {
  const Solved& s = solve(problemPath(name), method);
  EXPECT_EQ(s.run.exitCode, 0) << name << " " << method << ":\n" << s.run.out << s.run.err;
  const nlohmann::json j = lastJsonLine(s.run.out);
  EXPECT_EQ(j.value("solved", false), true) << s.run.out;
  EXPECT_EQ(j.value("valid", false), true) << s.run.out;
  EXPECT_EQ(j.value("method", ""), method);
  EXPECT_EQ(j.value("status", ""), "exact solution");
  EXPECT_GE(j.value("moves", 0), 1);
  EXPECT_GT(j.value("seconds", -1.0), 0.0);
  EXPECT_EQ(j.value("plan", ""), s.plan);
  ASSERT_TRUE(fs::exists(s.plan)) << s.plan;
  const CliRun v = runCli("validate " + problemPath(name) + " " + s.plan);
  EXPECT_EQ(v.exitCode, 0) << v.out << v.err;
  EXPECT_EQ(v.out.substr(0, 6), "valid\n") << v.out;
  EXPECT_EQ(lastJsonLine(v.out).value("valid", false), true);
  EXPECT_EQ(lastJsonLine(v.out).value("moves", 0), j.value("moves", -1));
}

/// The methods that must solve each example other than the non-monotone ones. (On the shelf the
/// arm roadmap's paths sweep much of the bin, so the monotone solvers fail there already at k = 4.)
const std::map<std::string, std::vector<std::string>> kSolvedBy = {
    {"grid_tabletop_4", {"mrs", "fmrs"}},
    {"grid_shelf_deep_4", {"birrt-fmrs"}},
    {"grid_shelf_8", {"birrt-fmrs"}},
    {"arm6_tabletop_swap", {"birrt-fmrs"}},  // the 6-joint arm of data/robots/rearrange_arm6
};

TEST(SolveValidateCli, ThereAreTabletopShelfAndNonmonotoneExamples) {
  const std::vector<std::string> names = exampleProblems();
  const auto any = [&](const std::string& part) {
    return std::any_of(names.begin(), names.end(),
                       [&](const std::string& n) { return contains(n, part); });
  };
  EXPECT_TRUE(any("tabletop_4"));
  EXPECT_TRUE(any("shelf_deep_4"));
  EXPECT_TRUE(any("shelf_8"));
  EXPECT_TRUE(any("nonmonotone"));
  for (const std::string& name : names)
    EXPECT_TRUE(contains(name, "nonmonotone") || kSolvedBy.count(name))
        << name << " has no expected solver here";
}

TEST(SolveValidateCli, ExamplesAreSolvedAndTheirPlansValidate) {
  for (const auto& [name, methods] : kSolvedBy)
    for (const std::string& method : methods) expectSolvedAndValid(name, method);
}

TEST(SolveValidateCli, TheWideShelfIsSolvedByRegraspingItsSymmetricCups) {
  expectSolvedAndValid("grid_shelf_8", "birrt-fmrs");
  const Solved& s = solve(problemPath("grid_shelf_8"), "birrt-fmrs");
  const nlohmann::json plan = nlohmann::json::parse(std::ifstream(s.plan));
  int regrasps = 0;
  for (const nlohmann::json& move : plan.at("moves"))
    regrasps += move.at("grasp") != move.at("place_grasp");
  EXPECT_GE(regrasps, 1) << "no move changed grasp: the test shows nothing";
  // The same plan, with the cups declared without symmetry: the regrasps are refused.
  std::string scene = rearrange::readTextFile(kData + "/scenes/shelf.json");
  scene = std::regex_replace(scene, std::regex("\"\\.\\./"), "\"" + kData + "/");
  scene = std::regex_replace(scene, std::regex("\"name\": \"cylinder\","),
                             "\"name\": \"cylinder\", \"symmetry\": \"none\",");
  fs::create_directories(scratch() / "scenes");
  fs::create_directories(scratch() / "problems");
  std::ofstream(scratch() / "scenes" / "shelf.json") << scene;
  fs::copy_file(problemPath("grid_shelf_8"), scratch() / "problems" / "grid_shelf_8.json",
                fs::copy_options::overwrite_existing);
  const CliRun v =
      runCli("validate " + (scratch() / "problems" / "grid_shelf_8.json").string() + " " + s.plan);
  EXPECT_EQ(v.exitCode, 1) << v.out << v.err;
  EXPECT_TRUE(contains(v.out, "type 'cylinder' is not axisymmetric")) << v.out;
}

TEST(SolveValidateCli, NonmonotoneExamplesDefeatMrsAndAreSolvedByTheTaskPlanners) {
  for (const std::string& name : exampleProblems()) {
    if (!contains(name, "nonmonotone")) continue;
    const Solved& s = solve(problemPath(name), "mrs");
    EXPECT_EQ(s.run.exitCode, 1) << name << ":\n" << s.run.out << s.run.err;
    const nlohmann::json j = lastJsonLine(s.run.out);
    EXPECT_EQ(j.value("solved", true), false) << s.run.out;
    EXPECT_EQ(j.value("moves", -1), 0);
    EXPECT_TRUE(j.contains("valid") && j["valid"].is_null()) << s.run.out;
    EXPECT_NE(j.value("status", ""), "exact solution");
    EXPECT_FALSE(fs::exists(s.plan)) << "a plan was written for an unsolved problem";
    std::ifstream problem(problemPath(name));
    const std::size_t objects = nlohmann::json::parse(problem).at("objects").size();
    for (const char* method : {"birrt-pp", "birrt-mrs", "birrt-fmrs", "prm-fmrs"}) {
      expectSolvedAndValid(name, method);
      // Some object moves twice: no plan with one move per object exists.
      const nlohmann::json j = lastJsonLine(solve(problemPath(name), method).run.out);
      EXPECT_GT(j.value("moves", 0), static_cast<int>(objects)) << name << " " << method;
    }
  }
}

TEST(SolveValidateCli, ANewSceneIsLabelledAsTheSearchesReachItAndTheCacheKeepsIt) {
  // Fresh cache directories: one solved lazily twice, one with --precompute.
  const std::string lazyCache = (scratch() / "lazy-cache").string();
  const std::string eagerCache = (scratch() / "eager-cache").string();
  auto solveIn = [&](const std::string& cache, const std::string& plan, const std::string& extra) {
    return runCli("solve " + problemPath("grid_tabletop_4") + " --method mrs --seed 1 " +
                  "--time-limit 120 --cache-dir " + cache + " --vertices " + kRoadmapVertices +
                  " --out " + (scratch() / plan).string() + extra);
  };
  auto labelsFileSize = [](const std::string& cache) {
    std::uintmax_t size = 0;
    for (const auto& f : fs::directory_iterator(cache))
      if (f.path().extension() == ".labels") size = fs::file_size(f.path());
    return size;
  };
  const CliRun first = solveIn(lazyCache, "lazy1.plan.json", "");
  ASSERT_EQ(first.exitCode, 0) << first.out << first.err;
  const nlohmann::json j1 = lastJsonLine(first.out);
  EXPECT_TRUE(j1.value("valid", false));
  EXPECT_GT(j1.value("labels_computed", 0), 0) << "the searches labelled what they reached";
  EXPECT_TRUE(contains(first.err, "the searches label the edges they reach")) << first.err;
  const std::uintmax_t lazySize = labelsFileSize(lazyCache);
  EXPECT_GT(lazySize, 0u) << "the cache keeps what the searches labelled";

  const CliRun second = solveIn(lazyCache, "lazy2.plan.json", "");
  ASSERT_EQ(second.exitCode, 0) << second.out << second.err;
  const nlohmann::json j2 = lastJsonLine(second.out);
  EXPECT_TRUE(j2.value("from_cache", false));
  EXPECT_EQ(j2.value("labels_computed", -1), 0) << "every label it needed was kept";

  // The same roadmap, not built again: only the labels differ.
  fs::create_directories(eagerCache);
  for (const auto& f : fs::directory_iterator(lazyCache))
    if (f.path().extension() == ".roadmap")
      fs::copy_file(f.path(), fs::path(eagerCache) / f.path().filename());
  const CliRun eager = solveIn(eagerCache, "eager.plan.json", " --precompute");
  EXPECT_TRUE(lastJsonLine(eager.out).value("from_cache", false)) << eager.err;
  ASSERT_EQ(eager.exitCode, 0) << eager.out << eager.err;
  EXPECT_EQ(lastJsonLine(eager.out).value("labels_computed", -1), 0);
  EXPECT_GT(labelsFileSize(eagerCache), lazySize) << "--precompute labels every edge";

  // Labels computed early or late are the same labels: the same plan three times.
  const std::string plan = rearrange::readTextFile((scratch() / "lazy1.plan.json").string());
  EXPECT_EQ(rearrange::readTextFile((scratch() / "lazy2.plan.json").string()), plan);
  EXPECT_EQ(rearrange::readTextFile((scratch() / "eager.plan.json").string()), plan);
}

TEST(SolveValidateCli, ExactMcrIsAcceptedAndReported) {
  const std::string problem = problemPath("grid_tabletop_4");
  const std::string plan = (scratch() / "grid_tabletop_4.fmrs-exact.plan.json").string();
  const CliRun r = runCli("solve " + problem + " --method fmrs --mcr exact --seed 1 " +
                          "--time-limit 120 --cache-dir " + cacheDir() + " --vertices " +
                          kRoadmapVertices + " --out " + plan);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("with fmrs (MCR exact)"), std::string::npos) << r.err;
  const nlohmann::json j = lastJsonLine(r.out);
  EXPECT_EQ(j.value("mcr", ""), "exact") << r.out;
  EXPECT_EQ(j.value("valid", false), true) << r.out;
  EXPECT_EQ(runCli("validate " + problem + " " + plan).exitCode, 0);
  // The default is greedy; a method without MCR queries reports none.
  EXPECT_EQ(lastJsonLine(solve(problem, "fmrs").run.out).value("mcr", ""), "greedy");
  const nlohmann::json mrs = lastJsonLine(solve(problem, "mrs").run.out);
  EXPECT_TRUE(mrs.contains("mcr") && mrs["mcr"].is_null()) << mrs;
}

TEST(SolveValidateCli, ValidateRejectsACorruptedPlan) {
  const std::string problem = problemPath("grid_tabletop_4");
  const Solved& s = solve(problem, "fmrs");
  ASSERT_EQ(s.run.exitCode, 0) << s.run.out << s.run.err;
  std::ifstream in(s.plan);
  nlohmann::json plan = nlohmann::json::parse(in);
  // The last move's transfer ends 0.2 rad off on the first joint: a gap to transit-out.
  nlohmann::json& move = plan["moves"].back();
  move["transfer"].back()[0] = move["transfer"].back()[0].get<double>() + 0.2;
  const std::string corrupted = (scratch() / "corrupted.plan.json").string();
  std::ofstream(corrupted) << plan.dump(1);
  const CliRun v = runCli("validate " + problem + " " + corrupted);
  EXPECT_EQ(v.exitCode, 1) << v.out << v.err;
  const std::string index = std::to_string(plan["moves"].size() - 1);
  EXPECT_TRUE(contains(v.out, "invalid: move " + index + " ")) << v.out;
  const nlohmann::json j = lastJsonLine(v.out);
  EXPECT_EQ(j.value("valid", true), false);
  EXPECT_EQ(j.value("move", -1), std::stoi(index));
  EXPECT_FALSE(j.value("violation", "").empty());
}

TEST(SolveValidateCli, AFinerStepStillFindsACollisionBetweenWaypoints) {
  // The last move's transfer cut to its two ends: the straight line between them carries the
  // object through the table, between the waypoints (both free).
  nlohmann::json plan = nlohmann::json::parse(std::ifstream(
      std::string(REARRANGE_TEST_DIR) + "/validate/data/grid_tabletop_4.fmrs.plan.json"));
  nlohmann::json& transfer = plan["moves"].back()["transfer"];
  transfer = nlohmann::json::array({transfer.front(), transfer.back()});
  const std::string cut = (scratch() / "cut.plan.json").string();
  std::ofstream(cut) << plan.dump(1);
  const std::string problem = problemPath("grid_tabletop_4");
  for (const std::string step : {"", " --max-joint-step 0.0001", " --max-joint-step 1e-5"}) {
    const CliRun v = runCli("validate " + problem + " " + cut + step);
    EXPECT_EQ(v.exitCode, 1) << step << v.out << v.err;
    EXPECT_TRUE(contains(v.out, "transfer step")) << step << v.out;
    EXPECT_TRUE(contains(v.out, "static obstacle 'table'")) << step << v.out;
  }
  // Before: 1e-12 overflowed the step count, only the waypoints were checked: "valid".
  const CliRun tooFine = runCli("validate " + problem + " " + cut + " --max-joint-step 1e-12");
  EXPECT_EQ(tooFine.exitCode, 2) << tooFine.out << tooFine.err;
  EXPECT_TRUE(contains(tooFine.err, "--max-joint-step")) << tooFine.err;
  EXPECT_TRUE(tooFine.out.empty()) << tooFine.out;
}

}  // namespace
