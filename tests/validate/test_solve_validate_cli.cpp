// Tests of the `rearrange solve` and `rearrange validate` subcommands
// (apps/rearrange/cmd_solve.cpp, cmd_validate.cpp), run as processes on the example problems of
// data/problems: exit codes, the JSON line, the plan file written only on success, validate
// accepting it and rejecting a corrupted copy, bad input exiting 2 with the file named. Problems
// whose file name contains "nonmonotone" must not be solved by mRS (complete for monotone
// instances) and must be by BiRRT(fmRS).
//
// The arm environments are built with a small roadmap and cached in a directory under the system
// temporary folder, shared by runs (the cache is keyed by the files' contents).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::string kData = REARRANGE_DATA_DIR;
const std::string kRoadmapVertices = "300";

struct CliRun {
  int exitCode = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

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

std::string cacheDir() { return (fs::temp_directory_path() / "rearrange_cli_test_cache").string(); }

CliRun run(const std::string& arguments) {
  EXPECT_TRUE(fs::exists(REARRANGE_CLI))
      << "build the rearrange_cli target first: " << REARRANGE_CLI;
  static int counter = 0;
  const fs::path errFile = scratch() / ("stderr_" + std::to_string(counter++) + ".txt");
  const std::string command =
      std::string(REARRANGE_CLI) + " " + arguments + " 2>" + errFile.string();
  CliRun result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(errFile);
  result.err.assign(std::istreambuf_iterator<char>(err), std::istreambuf_iterator<char>());
  return result;
}

/// The last line of stdout as JSON (an empty object if it is not JSON).
nlohmann::json lastJson(const CliRun& r) {
  std::istringstream in(r.out);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return nlohmann::json::parse(last, nullptr, false).is_discarded() ? nlohmann::json::object()
                                                                    : nlohmann::json::parse(last);
}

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
  s.run =
      run("solve " + problem + " --method " + method + " --seed 1 --time-limit 120 --cache-dir " +
          cacheDir() + " --vertices " + kRoadmapVertices + " --out " + s.plan);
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
  const nlohmann::json j = lastJson(s.run);
  EXPECT_EQ(j.value("solved", false), true) << s.run.out;
  EXPECT_EQ(j.value("valid", false), true) << s.run.out;
  EXPECT_EQ(j.value("method", ""), method);
  EXPECT_EQ(j.value("status", ""), "exact solution");
  EXPECT_GE(j.value("moves", 0), 1);
  EXPECT_GT(j.value("seconds", -1.0), 0.0);
  EXPECT_EQ(j.value("plan", ""), s.plan);
  ASSERT_TRUE(fs::exists(s.plan)) << s.plan;
  const CliRun v = run("validate " + problemPath(name) + " " + s.plan);
  EXPECT_EQ(v.exitCode, 0) << v.out << v.err;
  EXPECT_EQ(v.out.substr(0, 6), "valid\n") << v.out;
  EXPECT_EQ(lastJson(v).value("valid", false), true);
  EXPECT_EQ(lastJson(v).value("moves", 0), j.value("moves", -1));
}

/// The methods that must solve each example other than the non-monotone ones. (On the shelf the
/// arm roadmap's paths sweep much of the bin, so the monotone solvers fail there already at k = 4.)
const std::map<std::string, std::vector<std::string>> kSolvedBy = {
    {"grid_tabletop_4", {"mrs", "fmrs"}},
    {"grid_shelf_4", {"birrt-fmrs"}},
};

TEST(SolveValidateCli, ThereAreTabletopShelfAndNonmonotoneExamples) {
  const std::vector<std::string> names = exampleProblems();
  const auto any = [&](const std::string& part) {
    return std::any_of(names.begin(), names.end(),
                       [&](const std::string& n) { return contains(n, part); });
  };
  EXPECT_TRUE(any("tabletop_4"));
  EXPECT_TRUE(any("shelf_4"));
  EXPECT_TRUE(any("nonmonotone"));
  for (const std::string& name : names)
    EXPECT_TRUE(contains(name, "nonmonotone") || kSolvedBy.count(name))
        << name << " has no expected solver here";
}

TEST(SolveValidateCli, ExamplesAreSolvedAndTheirPlansValidate) {
  for (const auto& [name, methods] : kSolvedBy)
    for (const std::string& method : methods) expectSolvedAndValid(name, method);
}

TEST(SolveValidateCli, NonmonotoneExamplesDefeatMrsAndAreSolvedByBirrtFmrs) {
  for (const std::string& name : exampleProblems()) {
    if (!contains(name, "nonmonotone")) continue;
    const Solved& s = solve(problemPath(name), "mrs");
    EXPECT_EQ(s.run.exitCode, 1) << name << ":\n" << s.run.out << s.run.err;
    const nlohmann::json j = lastJson(s.run);
    EXPECT_EQ(j.value("solved", true), false) << s.run.out;
    EXPECT_EQ(j.value("moves", -1), 0);
    EXPECT_TRUE(j.contains("valid") && j["valid"].is_null()) << s.run.out;
    EXPECT_NE(j.value("status", ""), "exact solution");
    EXPECT_FALSE(fs::exists(s.plan)) << "a plan was written for an unsolved problem";
    expectSolvedAndValid(name, "birrt-fmrs");
  }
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
  const CliRun v = run("validate " + problem + " " + corrupted);
  EXPECT_EQ(v.exitCode, 1) << v.out << v.err;
  const std::string index = std::to_string(plan["moves"].size() - 1);
  EXPECT_TRUE(contains(v.out, "invalid: move " + index + " ")) << v.out;
  const nlohmann::json j = lastJson(v);
  EXPECT_EQ(j.value("valid", true), false);
  EXPECT_EQ(j.value("move", -1), std::stoi(index));
  EXPECT_FALSE(j.value("violation", "").empty());
}

TEST(SolveValidateCli, BadInputExitsTwoNamingTheFile) {
  // A missing problem file.
  const std::string missing = (scratch() / "no_such_problem.json").string();
  CliRun r = run("solve " + missing + " --method fmrs --cache-dir " + cacheDir());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, missing)) << r.err;
  // An unknown method, refused before any environment is built.
  r = run("solve " + problemPath("grid_tabletop_4") + " --method astar --cache-dir " + cacheDir());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, "--method") && contains(r.err, "birrt-fmrs")) << r.err;
  // A malformed problem.
  const std::string broken = (scratch() / "broken_problem.json").string();
  std::ofstream(broken) << "{\"scene\": \"" << kData << "/scenes/tabletop.json\", \"objects\": [";
  r = run("solve " + broken + " --method fmrs --cache-dir " + cacheDir());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, broken)) << r.err;
  // A pose no grasp reaches: the back right corner of the shelf bin, against the wall.
  const std::string unreachable = (scratch() / "unreachable_problem.json").string();
  std::ofstream(unreachable)
      << "{\"scene\": \"" << kData << "/scenes/shelf.json\", \"objects\": [{\"name\": "
      << "\"lost\", \"type\": \"cylinder\", \"start\": {\"x\": 0.835, \"y\": 0.025}, "
      << "\"goal\": {\"x\": 0.71, \"y\": 0.30}}]}";
  r = run("solve " + unreachable + " --method fmrs --cache-dir " + cacheDir() + " --vertices " +
          kRoadmapVertices);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, unreachable) && contains(r.err, "('lost') start")) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // A malformed plan file.
  const std::string badPlan = (scratch() / "bad.plan.json").string();
  std::ofstream(badPlan)
      << R"({"format": "rearrange-plan", "version": 1, "problem": {"fingerprint": "x"}, "moves": [{}]})";
  r = run("validate " + problemPath("grid_tabletop_4") + " " + badPlan);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, badPlan) && contains(r.err, "moves[0]")) << r.err;
  // A well-formed plan for another problem.
  const std::string otherPlan = (scratch() / "other.plan.json").string();
  std::ofstream(otherPlan)
      << R"({"format": "rearrange-plan", "version": 1, "problem": {"file": "other.json", "fingerprint": "0123456789abcdef"}, "moves": []})";
  r = run("validate " + problemPath("grid_tabletop_4") + " " + otherPlan);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, otherPlan) && contains(r.err, "another problem")) << r.err;
  // A missing plan file.
  r = run("validate " + problemPath("grid_tabletop_4") + " " + missing);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, missing)) << r.err;
}

}  // namespace
