#pragma once
// The scratch directory and helpers of the hostile-input tests (docs/hostile-inputs.md):
// tests/cli/test_hostile_input.cpp (the table, file inputs, bench merge) and
// tests/cli/test_hostile_processes.cpp (signals, shards, output folders).

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/bench/reporters.hpp"
#include "rearrange/bench/runner.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/geometry/mesh_loader.hpp"
#include "support/arm_test_scene.hpp"
#include "support/cli_run.hpp"
#include "support/error_of.hpp"

namespace rearrange::testing {

namespace fs = std::filesystem;

inline const std::string kData = REARRANGE_DATA_DIR;
inline const std::string kProblem = kData + "/problems/grid_tabletop_4.json";
inline const std::string kPlan =
    std::string(REARRANGE_TEST_DIR) + "/validate/data/grid_tabletop_4.fmrs.plan.json";

/// One row: a hostile input and what the CLI must answer.
struct HostileCase {
  std::string what;                    ///< the class of input (docs/hostile-inputs.md)
  std::vector<std::string> args;       ///< "{dir}" stands for the scratch directory
  std::vector<std::string> stderrHas;  ///< parts stderr must contain ("{dir}" as above)
};

/// Every path in `dir`, recursively.
inline std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) out.insert(entry.path().string());
  return out;
}

inline std::string expand(std::string text, const std::string& dir) {
  for (std::size_t at; (at = text.find("{dir}")) != std::string::npos;) text.replace(at, 5, dir);
  return text;
}

/// Control characters other than newline and tab (what the terminal would act on).
inline bool hasRawControl(const std::string& text) {
  for (unsigned char c : text)
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) return true;
  return false;
}

class HostileInput : public ::testing::Test {
 protected:
  HostileInput() {
    const std::string d = dir_.path().string();
    EXPECT_EQ(::mkfifo((d + "/fifo.json").c_str(), 0600), 0);
    EXPECT_EQ(::mkfifo((d + "/fifo.obj").c_str(), 0600), 0);
    std::ofstream(d + "/file") << "x";
    fs::copy_file(kProblem, d + "/p.json");
    fs::copy_file(kPlan, d + "/plan.json");
    std::ofstream(d + "/nul.json", std::ios::binary)
        << readTextFile(kProblem) << std::string(1, '\0') << "{\"ignored\": true}";
    fs::create_symlink(d + "/loop2.json", d + "/loop.json");
    fs::create_symlink(d + "/loop.json", d + "/loop2.json");
    std::ofstream(d + "/big.json").close();
    fs::resize_file(d + "/big.json", kMaxInputFileBytes + 1);
    editScene("no_urdf_scene.json",
              [&](nlohmann::json& s) { s["robot"]["urdf"] = d + "/missing.urdf"; });
    editScene("fifo_mesh_scene.json", [&](nlohmann::json& s) {
      s["static_obstacles"][1]["shape"]["file"] = d + "/fifo.obj";
    });
    std::string faces = "v 0 0 0\nv 0.01 0 0\nv 0 0.01 0\n";
    for (std::size_t i = 0; i <= geometry::kMaxMeshTriangles; ++i) faces += "f 1 2 3\n";
    std::ofstream(d + "/huge.obj") << faces;
    editScene("huge_mesh_scene.json", [&](nlohmann::json& s) {
      s["static_obstacles"][1]["shape"]["file"] = d + "/huge.obj";
    });
    std::ofstream(d + "/far.obj") << "v 0 0 0\nv 1e300 0 0\nv 0 0.01 0\nf 1 2 3\n";
    editScene("far_vertex_scene.json", [&](nlohmann::json& s) {
      s["static_obstacles"][1]["shape"]["file"] = d + "/far.obj";
    });
    editScene("tiny_cylinder_scene.json",
              [&](nlohmann::json& s) { s["object_types"][0]["shape"]["radius"] = 1e-320; });
    nlohmann::json forged = {{"scene", kData + "/scenes/tabletop.json"}};
    forged["objects"] = {{{"name", "c0"},
                          {"type", "teapot\n\x1b[2Jerror: forged line\x07"},
                          {"start", {{"x", 0.6}, {"y", 0.1}}},
                          {"goal", {{"x", 0.65}, {"y", 0.2}}}}};
    std::ofstream(d + "/forged.json") << forged.dump(1);
    // XML the parser would recurse into until the stack overflows, and XML of too many elements.
    std::string deep;
    for (int i = 0; i < 50000; ++i) deep += "<a>";
    for (int i = 0; i < 50000; ++i) deep += "</a>";
    std::ofstream(d + "/deep.urdf") << "<robot name=\"r\">" << deep << "</robot>\n";
    std::ofstream(d + "/deep.srdf") << "<robot name=\"r\">" << deep << "</robot>\n";
    std::string wide;
    for (int i = 0; i < 1000000; ++i) wide += "<a/>";
    std::ofstream(d + "/wide.urdf") << "<robot name=\"r\">" << wide << "</robot>\n";
    std::ofstream(d + "/nan_sphere.urdf")
        << "<robot name=\"r\"><link name=\"a\"><collision><geometry><sphere radius=\"nan\"/>"
           "</geometry></collision></link></robot>\n";
    std::ofstream(d + "/huge_sphere.urdf")
        << "<robot name=\"r\"><link name=\"a\"><collision><geometry><sphere radius=\"1e300\"/>"
           "</geometry></collision></link></robot>\n";
    editScene("own_scene.json", [](nlohmann::json&) {});
    fs::copy_file(kData + "/robots/sda10f.urdf", d + "/sda10f.urdf");
    fs::copy_file(kData + "/robots/sda10f.planning.json", d + "/sda10f.planning.json");
    editScene("deep_urdf_scene.json",
              [&](nlohmann::json& s) { s["robot"]["urdf"] = d + "/deep.urdf"; });
    fs::copy_file(kData + "/meshes/bowl.obj", d + "/bowl.obj");
    std::ofstream(d + "/joint_limits.yaml")
        << "joint_limits:\n  arm_left_joint_1_s:\n    has_acceleration_limits: true\n"
           "    max_acceleration: 3.0\n";
    editScene("own_files_scene.json", [&](nlohmann::json& s) {
      s["robot"]["urdf"] = d + "/sda10f.urdf";
      s["robot"]["joint_limits"] = d + "/joint_limits.yaml";
      s["static_obstacles"][1]["shape"]["file"] = d + "/bowl.obj";
    });
  }

  void editScene(const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json scene = nlohmann::json::parse(readTextFile(dir_.scene("tabletop")));
    edit(scene);
    std::ofstream(dir_.file(name)) << scene.dump(1);
  }

  /// Runs `row` and checks it was refused with exit 2, said why, printed no result, wrote
  /// nothing and escaped every control character.
  void expectRefused(const HostileCase& row) {
    const std::string d = dir_.path().string();
    std::vector<std::string> args;
    for (const std::string& a : row.args) args.push_back(expand(a, d));
    const std::set<std::string> before = listing(dir_.path());
    const CliRun r = runCli(args);
    SCOPED_TRACE(row.what + ": rearrange " + ::testing::PrintToString(args));
    EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
    for (const std::string& part : row.stderrHas)
      EXPECT_TRUE(contains(r.err, expand(part, d))) << "stderr lacks '" << expand(part, d) << "':\n"
                                                    << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(hasRawControl(r.err)) << r.err;
    EXPECT_EQ(listing(dir_.path()), before) << "a file appeared";
  }

  /// A folder `name` holding a runs.json of `runs` made under `protocol`, as a bench run writes.
  std::string runsFolder(const std::string& name, const std::vector<bench::RunRecord>& runs,
                         const bench::BenchmarkProtocol& protocol) {
    fs::create_directories(dir_.file(name));
    std::ofstream(dir_.file(name) + "/runs.json") << bench::runsToJson(runs, {protocol});
    return dir_.file(name);
  }

  ArmTestDir dir_;
};

/// `run` with the instance seed of its environment, k and index under someProtocol() (seed 1), as
/// `bench` records it (`bench merge` refuses a run of another seed).
inline bench::RunRecord seeded(bench::RunRecord run) {
  run.seed = bench::instanceSeed(1, run.env, run.objects, run.run);
  return run;
}

/// A solved planar run, as `bench --env planar --objects 2 --methods fmrs` records it.
inline bench::RunRecord planarRun() {
  bench::RunRecord run;
  run.env = "planar";
  run.objects = 2;
  run.method = "fmrs";
  run.mcr = "greedy";
  run.seed = bench::instanceSeed(1, "planar", 2, 0);
  run.status = "exact solution";
  run.solved = run.valid = true;
  run.moves = 2;
  run.planner.firstSolutionMoves = 2;
  run.planDigest = "9e3779b97f4a7c15";
  run.timeLimit = 10;  // someProtocol()'s
  return run;
}

inline bench::BenchmarkProtocol someProtocol() {
  bench::BenchmarkProtocol protocol;
  protocol.seed = 1;
  protocol.timeLimit = 10;
  protocol.runsPerCell = 2;
  return protocol;
}

/// `command` with the `defaults` options (option, value) that `extra` does not give, then `extra`.
inline std::vector<std::string> withDefaults(
    std::vector<std::string> command,
    const std::vector<std::pair<std::string, std::string>>& defaults,
    const std::vector<std::string>& extra) {
  for (const auto& [option, value] : defaults)
    if (std::find(extra.begin(), extra.end(), option) == extra.end())
      command.insert(command.end(), {option, value});
  command.insert(command.end(), extra.begin(), extra.end());
  return command;
}

/// solve on the 4-object tabletop example, with the cache in the scratch directory (so a row
/// that built the environment would leave it behind).
inline std::vector<std::string> solve(const std::vector<std::string>& extra,
                               const std::string& problem = kProblem) {
  return withDefaults({"solve", problem},
                      {{"--method", "fmrs"}, {"--vertices", "300"}, {"--cache-dir", "{dir}/cache"}},
                      extra);
}
inline std::vector<std::string> bench(const std::vector<std::string>& extra) {
  return withDefaults({"bench", "--no-plots"},
                      {{"--env", "tabletop"},
                       {"--objects", "2"},
                       {"--runs", "1"},
                       {"--vertices", "300"},
                       {"--cache-dir", "{dir}/cache"},
                       {"--out", "{dir}/out"}},
                      extra);
}
inline std::vector<std::string> validate(const std::vector<std::string>& extra) {
  return withDefaults({"validate", kProblem, kPlan}, {}, extra);
}


}  // namespace rearrange::testing
