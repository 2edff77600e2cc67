// The hostile-input table (docs/hostile-inputs.md): each row runs the `rearrange` binary with an
// argument vector (no shell) on an input a hostile or careless user could give, and checks the
// exit code, that stderr names the option or file at fault and the problem, that no result line
// is printed, that no file appeared in the scratch directory (the roadmap cache included: every
// row fails before the expensive part) and that no raw control character reached the terminal.
// Beside the table: the shell-injection, time-limit, `bench merge` and shard cases, which need a
// run to succeed or files made by the test.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "rearrange/bench/reporters.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/geometry/mesh_loader.hpp"
#include "rearrange/world/problem.hpp"
#include "support/arm_test_scene.hpp"
#include "support/cli_run.hpp"

namespace rearrange::testing {
namespace {

namespace fs = std::filesystem;

const std::string kData = REARRANGE_DATA_DIR;
const std::string kProblem = kData + "/problems/grid_tabletop_4.json";
const std::string kPlan =
    std::string(REARRANGE_TEST_DIR) + "/validate/data/grid_tabletop_4.fmrs.plan.json";

/// One row: a hostile input and what the CLI must answer.
struct HostileCase {
  std::string what;                    ///< the class of input (docs/hostile-inputs.md)
  std::vector<std::string> args;       ///< "{dir}" stands for the scratch directory
  std::vector<std::string> stderrHas;  ///< parts stderr must contain ("{dir}" as above)
};

/// Every path in `dir`, recursively.
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) out.insert(entry.path().string());
  return out;
}

std::string expand(std::string text, const std::string& dir) {
  for (std::size_t at; (at = text.find("{dir}")) != std::string::npos;) text.replace(at, 5, dir);
  return text;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// Control characters other than newline and tab (what the terminal would act on).
bool hasRawControl(const std::string& text) {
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
    editScene("own_files_scene.json", [&](nlohmann::json& s) {
      s["robot"]["urdf"] = d + "/sda10f.urdf";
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

/// A solved planar run, as `bench --env planar --objects 2 --methods fmrs` records it.
bench::RunRecord planarRun() {
  bench::RunRecord run;
  run.env = "planar";
  run.objects = 2;
  run.method = "fmrs";
  run.mcr = "greedy";
  run.seed = 7;
  run.status = "exact solution";
  run.solved = run.valid = true;
  return run;
}

bench::BenchmarkProtocol someProtocol() {
  bench::BenchmarkProtocol protocol;
  protocol.seed = 1;
  protocol.timeLimit = 10;
  protocol.runsPerCell = 1;
  return protocol;
}

/// `command` with the `defaults` options (option, value) that `extra` does not give, then `extra`.
std::vector<std::string> withDefaults(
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
std::vector<std::string> solve(const std::vector<std::string>& extra,
                               const std::string& problem = kProblem) {
  return withDefaults({"solve", problem},
                      {{"--method", "fmrs"}, {"--vertices", "300"}, {"--cache-dir", "{dir}/cache"}},
                      extra);
}
std::vector<std::string> bench(const std::vector<std::string>& extra) {
  return withDefaults({"bench", "--no-plots"},
                      {{"--env", "tabletop"},
                       {"--objects", "2"},
                       {"--runs", "1"},
                       {"--vertices", "300"},
                       {"--cache-dir", "{dir}/cache"},
                       {"--out", "{dir}/out"}},
                      extra);
}
std::vector<std::string> validate(const std::vector<std::string>& extra) {
  return withDefaults({"validate", kProblem, kPlan}, {}, extra);
}

const std::vector<HostileCase>& table() {
  static const std::vector<HostileCase> rows = {
      // Numbers on the command line: mean what they say or exit 2 naming the option.
      {"negative time limit", solve({"--time-limit", "-1"}), {"--time-limit", "negative"}},
      {"NaN time limit", solve({"--time-limit", "nan"}), {"--time-limit", "not a number"}},
      {"time limit with a unit", solve({"--time-limit", "10s"}), {"--time-limit", "'10s'"}},
      {"negative seed", solve({"--seed", "-1"}), {"--seed", "'-1' is out of range"}},
      {"seed beyond 64 bits",
       solve({"--seed", "18446744073709551616"}),
       {"--seed", "out of range"}},
      {"negative work limit", solve({"--work-limit", "-5"}), {"--work-limit", "out of range"}},
      {"zero vertices", solve({"--vertices", "0"}), {"--vertices", "out of range"}},
      {"bench negative time limit", bench({"--time-limit", "-1"}), {"--time-limit", "negative"}},
      {"bench NaN time limit", bench({"--time-limit", "nan"}), {"--time-limit", "not a number"}},
      {"bench negative seed", bench({"--seed", "-1"}), {"--seed", "out of range"}},
      {"bench zero runs", bench({"--runs", "0"}), {"--runs", "out of range"}},
      {"bench zero jobs", bench({"--jobs", "0"}), {"--jobs", "out of range"}},
      {"bench fractional vertices", bench({"--vertices", "1.5"}), {"--vertices", "not an integer"}},
      {"bench shard out of range", bench({"--shard", "2/2"}), {"--shard", "out of range"}},
      {"roadmap negative seed",
       {"roadmap", kData + "/scenes/tabletop.json", "--seed", "-1", "--cache-dir", "{dir}/cache"},
       {"--seed", "out of range"}},
      {"roadmap zero threads",
       {"roadmap", kData + "/scenes/tabletop.json", "--threads", "0", "--cache-dir", "{dir}/cache"},
       {"--threads", "out of range"}},
      {"roadmap more neighbours than the bound",
       {"roadmap", kData + "/scenes/tabletop.json", "--vertices", "50", "--neighbors", "1000",
        "--cache-dir", "{dir}/cache"},
       {"--neighbors", "'1000' is out of range", "[1, 50]"}},
      {"validate step far too fine",
       validate({"--max-joint-step", "1e-12"}),
       {"--max-joint-step", "out of range"}},
      {"validate step coarser than the planner",
       validate({"--max-joint-step", "1"}),
       {"--max-joint-step", "out of range"}},
      {"validate NaN step",
       validate({"--max-joint-step", "nan"}),
       {"--max-joint-step", "not a number"}},
      // One rule for every numeric option: plain decimal (hex floats were taken by real options
      // and refused by integer ones).
      {"hex-float time limit",
       solve({"--time-limit", "0x1p3"}),
       {"--time-limit", "'0x1p3' is not a number", "decimal"}},
      {"hex-float joint step",
       validate({"--max-joint-step", "0x1p-10"}),
       {"--max-joint-step", "'0x1p-10' is not a number", "decimal"}},
      {"hex seed", solve({"--seed", "0x10"}), {"--seed", "'0x10' is not an integer"}},
      // robot --q: the numeric options' parser, within the joint's limits, each joint once.
      {"robot --q beyond a joint limit",
       {"robot", kData + "/robots/sda10f.urdf", "--q", "arm_left_joint_2_l=2"},
       {"--q joint 'arm_left_joint_2_l'", "'2' is out of range", "[-1.91986, 1.91986]"}},
      {"robot --q a hex float",
       {"robot", kData + "/robots/sda10f.urdf", "--q", "arm_left_joint_2_l=0x1p-1"},
       {"--q joint 'arm_left_joint_2_l'", "'0x1p-1' is not a number"}},
      {"robot --q a joint twice",
       {"robot", kData + "/robots/sda10f.urdf", "--q", "torso_joint_b1=0.1,torso_joint_b1=0.2"},
       {"--q joint 'torso_joint_b1'", "given twice"}},
      // robot: every check before any output (the model was printed, then the bad tip refused).
      {"robot with an unknown --tip",
       {"robot", kData + "/robots/sda10f.urdf", "--tip", "no_such_link"},
       {"no_such_link"}},
      // Cheap arguments are checked before any environment is built (no cache appears).
      {"bench zero objects", bench({"--objects", "0"}), {"--objects", "'0' is out of range"}},
      {"bench objects not a number",
       bench({"--objects", "2,x"}),
       {"--objects", "'x' is not an integer"}},
      {"bench unknown method", bench({"--methods", "astar"}), {"--methods", "astar"}},
      {"bench an object count the second environment does not take",
       bench({"--env", "planar,beer", "--objects", "2"}),
       {"--objects", "k = 2 is out of range for beer (6 objects only)"}},
      {"bench problems of the planar environment",
       bench({"--env", "planar", "--emit-problems", "{dir}/problems"}),
       {"--emit-problems", "planar environment has no problem-file format"}},
      // List options: an empty list or item, or an item twice (which ran everything twice).
      {"bench an empty --env", bench({"--env", ""}), {"--env", "has an empty item"}},
      {"bench an empty --objects", bench({"--objects", ""}), {"--objects", "has an empty item"}},
      {"bench an empty item", bench({"--objects", "2,,4"}), {"--objects", "has an empty item"}},
      {"bench an environment twice",
       bench({"--env", "tabletop,tabletop"}),
       {"--env", "'tabletop' is given twice"}},
      {"bench an object count twice",
       bench({"--objects", "2,2"}),
       {"--objects", "'2' is given twice"}},
      {"bench an object count twice in other digits",
       bench({"--objects", "2,02"}),
       {"--objects", "'02' is 2, given already"}},
      {"bench a method twice",
       bench({"--methods", "fmrs,mrs,fmrs"}),
       {"--methods", "'fmrs' is given twice"}},
      {"bench all with other methods",
       bench({"--methods", "all,mrs"}),
       {"--methods", "'all' (every method) stands alone"}},
      {"bench more objects than the goal grid has",
       bench({"--objects", "17"}),
       {"--objects", "k = 17 is out of range for tabletop (1..16)"}},
      // An empty value names no file, folder, link or joint (`--out ''` wrote nothing, silently).
      {"solve to an empty --out", solve({"--out", ""}), {"--out: the value is empty"}},
      {"solve with an empty --cache-dir",
       solve({"--cache-dir", ""}),
       {"--cache-dir: the value is empty"}},
      {"bench with an empty --emit-problems",
       bench({"--emit-problems", ""}),
       {"--emit-problems: the value is empty"}},
      {"robot with an empty --q",
       {"robot", kData + "/robots/sda10f.urdf", "--q", ""},
       {"--q: the value is empty"}},
      {"robot with an empty --fk",
       {"robot", kData + "/robots/sda10f.urdf", "--fk", ""},
       {"--fk: the value is empty"}},
      {"robot with an empty --tip",
       {"robot", kData + "/robots/sda10f.urdf", "--tip", ""},
       {"--tip: the value is empty"}},
      {"robot --q with a trailing comma",
       {"robot", kData + "/robots/sda10f.urdf", "--q", "torso_joint_b1=0.1,"},
       {"--q", "'torso_joint_b1=0.1,' has an empty item"}},
      // Output paths: refused before solving; special files are never replaced.
      {"plan to a character device",
       solve({"--out", "/dev/null"}),
       {"/dev/null", "character device"}},
      {"plan to a FIFO", solve({"--out", "{dir}/fifo.json"}), {"{dir}/fifo.json", "FIFO"}},
      {"plan below a file", solve({"--out", "{dir}/file/plan.json"}), {"'{dir}/file' is a file"}},
      // An output that is an input of the same command (which it replaced).
      {"solve onto its problem",
       solve({"--out", "{dir}/p.json"}, "{dir}/p.json"),
       {"--out", "'{dir}/p.json' is the input file '{dir}/p.json'"}},
      {"export onto its plan",
       {"export", kProblem, "{dir}/plan.json", "--out", "{dir}/plan.json"},
       {"--out", "is the input file '{dir}/plan.json'"}},
      {"solve onto the scene its problem names",
       solve({"--out", "{dir}/own_scene.json"}, "{dir}/own_scene_problem.json"),
       {"--out", "'{dir}/own_scene.json' is the input file '{dir}/own_scene.json'"}},
      // export and view read the problem's scene too (they replaced it, its URDF, its meshes).
      {"export onto the scene its problem names",
       {"export", "{dir}/own_files_problem.json", "{dir}/plan.json", "--out",
        "{dir}/own_files_scene.json"},
       {"--out", "'{dir}/own_files_scene.json' is the input file '{dir}/own_files_scene.json'"}},
      {"export onto the scene's URDF",
       {"export", "{dir}/own_files_problem.json", "{dir}/plan.json", "--format", "csv", "--out",
        "{dir}/sda10f.urdf"},
       {"--out", "is the input file '{dir}/sda10f.urdf'"}},
      {"view onto a mesh of the problem's scene",
       {"view", "{dir}/own_files_problem.json", "{dir}/plan.json", "--out", "{dir}/bowl.obj"},
       {"--out", "is the input file '{dir}/bowl.obj'"}},
      {"view onto the problem's scene",
       {"view", "{dir}/own_files_problem.json", "--out", "{dir}/own_files_scene.json"},
       {"--out", "is the input file '{dir}/own_files_scene.json'"}},
      {"view of a scene onto its URDF",
       {"view", "{dir}/own_files_scene.json", "--out", "{dir}/sda10f.urdf", "--cache-dir",
        "{dir}/cache"},
       {"--out", "is the input file '{dir}/sda10f.urdf'"}},
      {"robot --write-srdf onto the planning file's URDF",
       {"robot", "{dir}/sda10f.planning.json", "--write-srdf", "{dir}/sda10f.urdf"},
       {"--write-srdf", "is the input file '{dir}/sda10f.urdf'"}},
      {"plan to a directory", solve({"--out", "{dir}"}), {"it is a directory"}},
      {"plan whose temporary file's name is too long",
       solve({"--out", "{dir}/" + std::string(245, 'x') + ".json"}),
       {"its name is too long", "255 bytes a file name may have"}},
      {"bench output is a file", bench({"--out", "{dir}/file"}), {"{dir}/file", "not a directory"}},
      {"bench output below a file", bench({"--out", "{dir}/file/out"}), {"'{dir}/file' is a file"}},
      {"roadmap cache is a file",
       {"roadmap", kData + "/scenes/tabletop.json", "--cache-dir", "{dir}/file"},
       {"{dir}/file", "not a directory"}},
      // A NUL byte ended the JSON parser's input: what followed it was never read.
      {"problem with a NUL byte after the document",
       solve({}, "{dir}/nul.json"),
       {"{dir}/nul.json", "a NUL byte"}},
      // An option that would change nothing is refused rather than silently ignored.
      {"solve --mcr where nothing makes MCR queries",
       solve({"--method", "birrt-pp", "--mcr", "exact", "--improve", "0"}),
       {"--mcr", "it changes nothing here", "birrt-pp"}},
      {"bench --mcr where nothing makes MCR queries",
       bench({"--methods", "mrs,birrt-pp", "--mcr", "exact", "--improve", "0"}),
       {"--mcr", "it changes nothing here", "mrs, birrt-pp"}},
      // Special input files: refused at once, never read.
      {"scene is a FIFO", {"scene", "{dir}/fifo.json"}, {"{dir}/fifo.json", "FIFO"}},
      {"problem is a FIFO", solve({}, "{dir}/fifo.json"), {"{dir}/fifo.json", "FIFO"}},
      {"plan is a FIFO", {"validate", kProblem, "{dir}/fifo.json"}, {"{dir}/fifo.json", "FIFO"}},
      {"scene is a device", {"scene", "/dev/zero"}, {"/dev/zero", "character device"}},
      {"scene is a symlink loop", {"scene", "{dir}/loop.json"}, {"{dir}/loop.json", "loop"}},
      {"scene below a file", {"scene", "{dir}/file/scene.json"}, {"'{dir}/file' is a file"}},
      {"scene above the size bound", {"scene", "{dir}/big.json"}, {"{dir}/big.json", "64 MiB"}},
      {"mesh is a FIFO",
       {"scene", "{dir}/fifo_mesh_scene.json"},
       {"{dir}/fifo_mesh_scene.json", "static_obstacles[1].shape.file", "FIFO"}},
      {"mesh of too many triangles",
       {"scene", "{dir}/huge_mesh_scene.json"},
       {"{dir}/huge_mesh_scene.json", "static_obstacles[1].shape.file", "{dir}/huge.obj",
        "250001 triangles, more than the 250000 a mesh may hold"}},
      {"mesh vertex beyond single precision",
       {"scene", "{dir}/far_vertex_scene.json"},
       {"{dir}/far_vertex_scene.json", "static_obstacles[1].shape.file", "{dir}/far.obj",
        "is out of range", "reads as infinite"}},
      {"cylinder radius of 1e-320",
       {"scene", "{dir}/tiny_cylinder_scene.json"},
       {"{dir}/tiny_cylinder_scene.json", "object_types[0].shape.radius",
        "is out of range [0.0001, 1000]"}},
      // The scene's robot.urdf is the URDF: a missing one names the scene and the file.
      {"scene names a missing URDF",
       {"scene", "{dir}/no_urdf_scene.json"},
       {"{dir}/no_urdf_scene.json", "{dir}/missing.urdf", "does not exist"}},
      {"solve on a scene naming a missing URDF",
       solve({}, "{dir}/no_urdf_problem.json"),
       {"{dir}/no_urdf_scene.json", "{dir}/missing.urdf"}},
      // Robot files: the XML's depth and size are bounded before it is parsed.
      {"URDF nested 50 000 deep",
       {"robot", "{dir}/deep.urdf"},
       {"{dir}/deep.urdf", "nested more than 100 deep", "line 1"}},
      {"SRDF nested 50 000 deep",
       {"robot", "{dir}/deep.srdf"},
       {"{dir}/deep.srdf", "nested more than 100 deep"}},
      {"URDF of 1 000 001 elements",
       {"robot", "{dir}/wide.urdf"},
       {"{dir}/wide.urdf", "more than 1000000 XML elements", "line 1"}},
      // A collision shape's size parses as a number within the scene's shape bounds (a shape
      // that did not parse was dropped, the link left without one).
      {"URDF sphere of radius nan",
       {"robot", "{dir}/nan_sphere.urdf"},
       {"{dir}/nan_sphere.urdf", "radius [nan]", "Link [a]"}},
      {"URDF sphere of radius 1e300",
       {"robot", "{dir}/huge_sphere.urdf"},
       {"{dir}/huge_sphere.urdf", "link 'a' collision: sphere radius 1e+300 is out of range"}},
      {"scene naming a URDF nested 50 000 deep",
       {"scene", "{dir}/deep_urdf_scene.json"},
       {"{dir}/deep_urdf_scene.json", "{dir}/deep.urdf", "nested more than 100 deep"}},
      // Control characters from input files are escaped in messages.
      {"object type with a newline and escapes",
       solve({}, "{dir}/forged.json"),
       {"teapot\\n\\x1b[2Jerror: forged line\\x07"}},
  };
  return rows;
}

TEST_F(HostileInput, EveryRowOfTheTableIsRefusedCleanly) {
  nlohmann::json problem = nlohmann::json::parse(readTextFile(kProblem));
  problem["scene"] = dir_.file("no_urdf_scene.json");
  std::ofstream(dir_.file("no_urdf_problem.json")) << problem.dump(1);
  problem["scene"] = dir_.file("own_scene.json");
  std::ofstream(dir_.file("own_scene_problem.json")) << problem.dump(1);
  problem["scene"] = dir_.file("own_files_scene.json");
  std::ofstream(dir_.file("own_files_problem.json")) << problem.dump(1);
  for (const HostileCase& row : table()) expectRefused(row);
}

TEST_F(HostileInput, NoForgedLineReachesTheTerminal) {
  const CliRun r = runCli(solve({}, dir_.file("forged.json")));
  EXPECT_EQ(r.exitCode, 2);
  std::istringstream lines(r.err);
  int errorLines = 0;
  for (std::string line; std::getline(lines, line);) errorLines += line.rfind("error:", 0) == 0;
  EXPECT_EQ(errorLines, 1) << r.err;
}

TEST_F(HostileInput, NoArgumentReachesAShell) {
  // Before: the plotting step ran `python3 'script' '<out>'` through std::system.
  const std::string out = dir_.file("o'; touch " + dir_.file("PWNED") + "; echo '");
  const CliRun r = runCli({"bench", "--env", "planar", "--objects", "2", "--runs", "1", "--methods",
                           "fmrs", "--work-limit", "1000", "--out", out});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir_.file("PWNED"))) << "the output folder's name ran as a command";
  EXPECT_TRUE(fs::exists(out + "/runs.json"));
}

TEST_F(HostileInput, ANameOfInvalidUtf8IsPrintedAndRecordedEscaped) {
  // Before: the plan was validated, then its name (byte 0xff) made the JSON line throw (exit 4).
  const std::string plan = dir_.file("plan-\xff.json");
  fs::copy_file(validate({}).back(), plan);
  const CliRun r = runCli({"validate", kProblem, plan});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string line = r.out.substr(r.out.rfind('{'));
  EXPECT_EQ(nlohmann::json::parse(line).at("plan"), dir_.file("plan-\\xff.json")) << line;
}

TEST_F(HostileInput, AnEndlessTimeLimitIsNoLimit) {
  // Before: 1e10 s overflowed the deadline, and every run timed out at once.
  for (const std::string limit : {"1e10", "inf"}) {
    const std::string out = dir_.file("limit_" + limit);
    const CliRun r =
        runCli({"bench", "--env", "planar", "--objects", "2", "--runs", "1", "--methods", "fmrs",
                "--time-limit", limit, "--no-plots", "--out", out});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json runs = nlohmann::json::parse(readTextFile(out + "/runs.json"));
    EXPECT_TRUE(runs.at("runs").at(0).at("solved").get<bool>()) << limit << ": " << runs.dump();
  }
}

TEST_F(HostileInput, BenchMergeRefusesDuplicatesAndMixedProtocols) {
  const bench::RunRecord run = planarRun();
  const bench::BenchmarkProtocol protocol = someProtocol();
  const std::string a = runsFolder("a", {run}, protocol);
  const std::string twin = runsFolder("twin", {run}, protocol);
  bench::RunRecord other = run;
  other.run = 1;
  bench::BenchmarkProtocol longer = protocol;
  longer.timeLimit = 60;
  const std::string mixed = runsFolder("mixed", {other}, longer);
  const std::string same = runsFolder("same", {other}, protocol);

  CliRun r = runCli({"bench", "merge", a, twin, "--out", dir_.file("m1")});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "holds run 0 of planar k=2 fmrs")) << r.err;
  r = runCli({"bench", "merge", a, mixed, "--out", dir_.file("m2")});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--allow-mixed")) << r.err;
  EXPECT_FALSE(fs::exists(dir_.file("m2")));
  r = runCli({"bench", "merge", a, mixed, "--allow-mixed", "--out", dir_.file("m3")});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string summary = readTextFile(dir_.file("m3") + "/summary.md");
  EXPECT_TRUE(contains(summary, "MIXED")) << summary;
  EXPECT_TRUE(contains(summary, "time limit 60.0 s per run")) << summary;
  r = runCli({"bench", "merge", a, same, "--out", dir_.file("m4")});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(
      contains(readTextFile(dir_.file("m4") + "/summary.md"), "Protocol: " + protocol.describe()));
  const nlohmann::json merged = nlohmann::json::parse(readTextFile(dir_.file("m4") + "/runs.json"));
  EXPECT_EQ(merged.at("runs").size(), 2u);
}

TEST_F(HostileInput, BenchMergeNeverWritesIntoAnInputFolder) {
  // Before: `bench merge A --out A` rewrote A's runs.json and summary.md. The same folder by
  // another name (a link) is the same input.
  const std::string a = runsFolder("a", {planarRun()}, someProtocol());
  fs::create_directory_symlink(a, dir_.file("link"));
  const std::string runs = readTextFile(a + "/runs.json");
  expectRefused({"bench merge into its input folder",
                 {"bench", "merge", a, "--out", "{dir}/link"},
                 {"--out", "'{dir}/link' is the input file '" + a + "'"}});
  EXPECT_EQ(readTextFile(a + "/runs.json"), runs);
}

TEST_F(HostileInput, BenchMergeChecksEveryValueAndKeysRunsByTheirMcr) {
  // Before: greedy and exact runs of one method were refused as "the same run twice", and
  // objects 4294967298 was read as 2, 2.7 as 2, a seed of -1 as 2^64 - 1.
  bench::RunRecord greedy = planarRun();
  bench::RunRecord exact = greedy;
  exact.mcr = "exact";
  const std::string a = runsFolder("greedy", {greedy}, someProtocol());
  const std::string b = runsFolder("exact", {exact}, someProtocol());
  const CliRun r = runCli({"bench", "merge", a, b, "--out", dir_.file("merged")});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  const std::vector<std::tuple<std::string, nlohmann::json, std::string>> forged = {
      {"objects", 4294967298ull, "is out of range"},
      {"objects", 2.7, "is not an integer"},
      {"objects", 0, "is out of range"},
      {"run", -1, "is out of range"},
      {"seed", -1, "is out of range"},
      {"seconds", -1.0, "is not a number of seconds"},
      {"moves", "2", "is not an integer"}};
  for (std::size_t i = 0; i < forged.size(); ++i) {
    const auto& [field, value, why] = forged[i];
    const std::string folder = runsFolder("bad" + std::to_string(i), {greedy}, someProtocol());
    nlohmann::json runs = nlohmann::json::parse(readTextFile(folder + "/runs.json"));
    runs["runs"][0][field] = value;
    std::ofstream(folder + "/runs.json") << runs.dump(1);
    expectRefused({"a value of runs.json out of its type",
                   {"bench", "merge", folder, "--out", "{dir}/m"},
                   {folder + "/runs.json", "runs[0]: " + field + ": " + value.dump() + " " + why}});
  }
  // A k the environment has no instances of (the planar goal grid holds 16 objects).
  bench::RunRecord beyond = greedy;
  beyond.objects = 99;
  expectRefused({"a run of a k beyond its environment",
                 {"bench", "merge", runsFolder("beyond", {beyond}, someProtocol()), "--out",
                  "{dir}/m"},
                 {"runs[0].objects: k = 99 is out of range for planar"}});
}

TEST_F(HostileInput, ARunsFileIsReadLikeEveryOtherJsonFile) {
  // Before: runs.json had its own parser: a duplicate key went unnoticed ("last one wins"), a
  // missing field said "[json.exception.out_of_range.403] key 'status' not found", and a status
  // or reason with an escape sequence reached the terminal and summary.md as it was.
  const std::string good = bench::runsToJson({planarRun()}, {someProtocol()});
  const auto refused = [&](const std::string& name, std::string text,
                           std::vector<std::string> expected) {
    const std::string folder = dir_.file(name);
    fs::create_directories(folder);
    std::ofstream(folder + "/runs.json") << text;
    expected.insert(expected.begin(), folder + "/runs.json");
    expectRefused({"runs.json: " + name, {"bench", "merge", folder, "--out", "{dir}/m"}, expected});
  };
  std::string duplicate = good;
  duplicate.insert(duplicate.find("\"seed\""), "\"seed\": 7, ");
  refused("duplicate", duplicate, {"duplicate key 'seed'"});
  nlohmann::json runs = nlohmann::json::parse(good);
  runs["runs"][0].erase("status");
  refused("missing", runs.dump(1), {"runs[0]: status: missing"});
  runs = nlohmann::json::parse(good);
  runs["runs"][0]["status"] = "solved\u001b[2J";
  refused("escape", runs.dump(1), {"runs[0]: status:", "holds a control character"});
  runs["runs"][0]["status"] = "done";
  refused("status", runs.dump(1), {"runs[0]: status: 'done' is not one of", "'timeout'"});
  runs = nlohmann::json::parse(good);
  runs["runs"][0]["invalid_reason"] = "a\nINVALID PLAN: forged";
  refused("reason", runs.dump(1), {"runs[0]: invalid_reason: 'a\\nINVALID PLAN: forged'"});
  runs = nlohmann::json::parse(good);
  runs["runs"][0]["invalid_reason"] = std::string(10'000'000, 'x');
  refused("long", runs.dump(1), {"runs[0]: invalid_reason: a text of 10000000 bytes"});
  runs = nlohmann::json::parse(good);
  runs["runs"][0]["plan_digest"] = "../x";
  refused("digest", runs.dump(1), {"runs[0]: plan_digest: '../x' is not hexadecimal"});
  refused("deep", "{\"runs\": " + std::string(300, '[') + std::string(300, ']') + "}",
          {"nested more than 256 deep"});
}

TEST_F(HostileInput, NamesFromARunsFileNeverBecomePaths) {
  // Before: `bench merge` named the OMPL logs (and plots) after each run's env, so an env of
  // "<dir>/victim" replaced <dir>/victim-k2.log by rename, and "../victim" wrote beside --out.
  std::ofstream(dir_.file("victim-k2.log")) << "precious";
  const std::vector<std::pair<std::string, std::string>> forged = {
      {"env", dir_.file("victim")}, {"env", "../victim"}, {"method", "../fmrs"}, {"mcr", "../x"}};
  for (std::size_t i = 0; i < forged.size(); ++i) {
    bench::RunRecord run = planarRun();
    const auto& [field, value] = forged[i];
    (field == "env" ? run.env : field == "method" ? run.method : run.mcr) = value;
    const std::string folder = runsFolder("forged" + std::to_string(i), {run}, someProtocol());
    expectRefused({"a name from runs.json as a path",
                   {"bench", "merge", folder, "--out", "{dir}/merged"},
                   {folder + "/runs.json", "runs[0]." + field + ": '" + value + "'"}});
  }
  EXPECT_EQ(readTextFile(dir_.file("victim-k2.log")), "precious");
}

TEST_F(HostileInput, BenchMergeIntoAMissingFolderChecksEveryReportFirst) {
  // Before: with --out missing, the reports' paths went unchecked; runs.csv, runs.json and
  // summary.md were written, then the temporary file of the longer OMPL log had too long a path:
  // half a report. The length is where summary.md's temporary fits and the log's does not (the
  // temporary name holds the writer's pid, which has about as many digits as this one's).
  bench::RunRecord run = planarRun();
  run.env = "tabletop-large";
  run.objects = 16;
  const std::string folder = runsFolder("large", {run}, someProtocol());
  const std::size_t length = 4066 - std::to_string(::getpid()).size();
  std::string out = dir_.path().string();
  while (out.size() + 201 < length) out += "/" + std::string(200, 'd');
  out += "/" + std::string(length - out.size() - 1, 'm');
  expectRefused({"bench merge into a missing folder of too long a path",
                 {"bench", "merge", folder, "--out", out},
                 {"tabletop-large-k16.log", "the path is too long"}});
}

TEST_F(HostileInput, BenchViewFilesAreCheckedBeforeTheWork) {
  // Before: only OUT/views was checked; a FIFO where a cell's page goes was found when the first
  // plan was solved, and the error lost every result.
  fs::create_directories(dir_.file("out/views"));
  ASSERT_EQ(::mkfifo(dir_.file("out/views/tabletop_k2.html").c_str(), 0600), 0);
  expectRefused({"a view file that is a FIFO",
                 bench({"--view"}),
                 {"{dir}/out/views/tabletop_k2.html", "FIFO"}});
}

TEST_F(HostileInput, BenchPlotFilesAreCheckedBeforeTheWork) {
  // Before: the benchmark ran, then the plotting script met the FIFO: "plotting failed (is
  // python3-matplotlib installed?)", exit 0.
  fs::create_directories(dir_.file("out"));
  ASSERT_EQ(::mkfifo(dir_.file("out/tabletop_success.png").c_str(), 0600), 0);
  std::vector<std::string> args = bench({});
  args.erase(std::find(args.begin(), args.end(), "--no-plots"));
  expectRefused({"a plot file that is a FIFO", args, {"{dir}/out/tabletop_success.png", "FIFO"}});
}

TEST_F(HostileInput, AnObjectInsideAClosedMeshObstacleIsRefusedAndItsEmptyPlanInvalid) {
  // Before: the crate's triangles were all the check saw; an object entirely inside it passed
  // the problem check, and the plan of no move validated.
  std::string crate;
  for (int i = 0; i < 8; ++i)
    crate += "v " + std::to_string(i & 1 ? 0.1 : -0.1) + " " + std::to_string(i & 2 ? 0.1 : -0.1) +
             " " + std::to_string(i & 4 ? 0.2 : -0.21) + "\n";
  std::ofstream(dir_.file("crate.obj"))
      << crate
      << "f 1 2 4\nf 1 4 3\nf 1 5 6\nf 1 6 2\nf 2 6 8\nf 2 8 4\nf 4 8 7\nf 4 7 3\nf 3 7 5\n"
         "f 3 5 1\nf 5 7 8\nf 5 8 6\n";
  editScene("crate_scene.json", [&](nlohmann::json& s) {
    s["static_obstacles"].push_back(
        {{"name", "crate"},
         {"shape", {{"type", "mesh"}, {"file", dir_.file("crate.obj")}}},
         {"pose", {{"xyz", {0.6, 0.1, 1.0}}}}});
  });
  nlohmann::json problem = {{"scene", kData + "/scenes/tabletop.json"}};
  problem["objects"] = {{{"name", "c0"},
                         {"type", "cylinder"},
                         {"start", {{"x", 0.6}, {"y", 0.1}}},
                         {"goal", {{"x", 0.6}, {"y", 0.1}}}}};
  // The plan header's fingerprint covers the objects only: taken on the scene without the crate.
  std::ofstream(dir_.file("free.json")) << problem.dump(1);
  const std::string fingerprint = world::Problem::load(dir_.file("free.json")).fingerprint();
  problem["scene"] = dir_.file("crate_scene.json");
  std::ofstream(dir_.file("inside.json")) << problem.dump(1);
  nlohmann::json plan = {{"format", "rearrange-plan"},
                         {"version", 1},
                         {"problem", {{"file", "inside.json"}, {"fingerprint", fingerprint}}},
                         {"moves", nlohmann::json::array()}};
  std::ofstream(dir_.file("empty.plan.json")) << plan.dump(1);
  expectRefused({"an object inside a closed mesh obstacle",
                 {"validate", "{dir}/inside.json", "{dir}/empty.plan.json"},
                 {"{dir}/inside.json", "objects[0].start", "static obstacle 'crate'"}});
}

/// Starts the CLI with `argv` (stdout and stderr to /dev/null) in a process group of its own, as
/// a shell starts a job (its pid is the group's id), and returns its pid.
pid_t startCli(const std::vector<std::string>& argv) {
  std::vector<std::string> full = {REARRANGE_CLI};
  full.insert(full.end(), argv.begin(), argv.end());
  std::vector<char*> args;
  for (const std::string& a : full) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, args[0], &actions, &attributes, args.data(), environ), 0);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

/// Waits for `pid` to end: its exit code, or 128 + the signal that killed it.
int exitCodeOf(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Starts the CLI with `argv`, sends it `signal` after `seconds`, and returns its exit code.
int interruptedExitCode(const std::vector<std::string>& argv, double seconds, int signal) {
  const pid_t pid = startCli(argv);
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  ::kill(pid, signal);
  return exitCodeOf(pid);
}

TEST_F(HostileInput, ViewReadsItsInputWithinTheJsonBounds) {
  // Before: `view` told a problem from a scene with a parse of no depth bound, which built the
  // whole document (20 M nested arrays: over a gigabyte) before the bounded reader refused it.
  const int depth = 20'000'000;
  std::ofstream(dir_.file("deep.json")) << std::string(depth, '[') << std::string(depth, ']');
  const std::string deep = dir_.file("deep.json"), page = dir_.file("page.html");
  const pid_t pid = ::fork();
  if (pid == 0) {
    const rlimit memory = {rlim_t{1} << 30, rlim_t{1} << 30};  // 1 GiB
    ::setrlimit(RLIMIT_AS, &memory);
    ::execl(REARRANGE_CLI, REARRANGE_CLI, "view", deep.c_str(), "--out", page.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  EXPECT_EQ(exitCodeOf(pid), 2) << "not refused within 1 GiB";
  EXPECT_FALSE(fs::exists(page));
}

TEST_F(HostileInput, EmittedProblemFilesAreCheckedBeforeTheWork) {
  // Before: the environment was built and run 0's problem written, then run 1's path, a
  // directory, was refused: a late failure, and half the problems written.
  fs::create_directories(dir_.file("problems/tabletop_k2_run1.json"));
  expectRefused({"an emitted problem file that is a directory",
                 bench({"--runs", "2", "--emit-problems", "{dir}/problems"}),
                 {"{dir}/problems/tabletop_k2_run1.json", "it is a directory"}});
}

TEST_F(HostileInput, ShardFoldersAreCheckedBeforeTheWork) {
  // Before: the environment was built, then each shard found that OUT/shards is a file.
  fs::create_directories(dir_.file("out"));
  std::ofstream(dir_.file("out/shards")) << "x";
  expectRefused({"a file where the shard folders go",
                 bench({"--jobs", "2"}),
                 {"{dir}/out/shards/0", "'{dir}/out/shards' is a file"}});
}

TEST_F(HostileInput, RoadmapRefusesACacheDirectoryItWouldNotUse) {
  // Before: the roadmap was built, a warning said it was not saved, and the command exited 0
  // naming a cache file it never wrote.
  fs::create_directories(dir_.file("shared"));
  fs::permissions(dir_.file("shared"), fs::perms::all);
  expectRefused({"roadmap into a cache directory others can write",
                 {"roadmap", kData + "/scenes/tabletop.json", "--vertices", "50", "--cache-dir",
                  "{dir}/shared"},
                 {"{dir}/shared: cannot use the cache directory", "others can write into it"}});
}

TEST_F(HostileInput, AParentPidThatIsNotTheParentIsRefusedAndSaysSo) {
  // Before: REARRANGE_PARENT_PID (the tie of a shard to its bench) naming another process than
  // the parent killed any command at once and silently (SIGKILL).
  ::setenv("REARRANGE_PARENT_PID", "1", 1);
  expectRefused({"a parent pid that is not the parent's",
                 {"version"},
                 {"REARRANGE_PARENT_PID=1", "not this one's parent", "unset it"}});
  ::unsetenv("REARRANGE_PARENT_PID");
}

TEST_F(HostileInput, AC1ControlCharacterIsEscapedInTheJsonLine) {
  // Before: U+009B (the 8-bit CSI, bytes C2 9B) in a file name reached the terminal raw in the
  // JSON line, which escaped only C0 controls.
  const std::string csi = "\xc2\x9b";
  const std::string plan = dir_.file("plan-" + csi + "31mRED.json");
  fs::copy_file(kPlan, plan);
  const CliRun r = runCli({"validate", kProblem, plan});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(contains(r.out, csi)) << r.out;
  const std::string line = r.out.substr(r.out.rfind('{'));
  EXPECT_TRUE(contains(line, "plan-\\u009b31mRED.json")) << line;
  EXPECT_EQ(nlohmann::json::parse(line).at("plan"), plan) << line;
}

TEST_F(HostileInput, ALinkInAnOutputFolderIsReplacedNotWrittenThrough) {
  // Before: a report (summary.md of `bench merge`, runs.csv of `bench`, a view gathered from a
  // shard) was renamed over the target of a link put in the --out folder, and the shards wrote
  // into the folder a link at OUT/shards/0 named.
  std::ofstream(dir_.file("victim.txt")) << "precious";
  fs::create_directories(dir_.file("elsewhere"));
  const auto plant = [&](const std::string& link, const std::string& target) {
    fs::create_directories(fs::path(dir_.file(link)).parent_path());
    fs::create_symlink(dir_.file(target), dir_.file(link));
  };
  plant("merged/summary.md", "victim.txt");
  plant("out/runs.csv", "victim.txt");
  plant("views/views/tabletop_k2.plan.json", "victim.txt");
  plant("views/shards/0", "elsewhere");
  const CliRun merge = runCli({"bench", "merge", runsFolder("a", {planarRun()}, someProtocol()),
                               "--out", dir_.file("merged")});
  EXPECT_EQ(merge.exitCode, 0) << merge.err;
  const CliRun planar =
      runCli({"bench", "--env", "planar", "--objects", "2", "--runs", "1", "--methods", "fmrs",
              "--work-limit", "1000", "--no-plots", "--out", dir_.file("out")});
  EXPECT_EQ(planar.exitCode, 0) << planar.err;
  const CliRun views =
      runCli({"bench", "--env", "tabletop", "--objects", "2", "--runs", "1", "--methods", "fmrs",
              "--vertices", "300", "--jobs", "2", "--view", "--no-plots", "--cache-dir",
              sharedCliCacheDir(), "--out", dir_.file("views")});
  EXPECT_EQ(views.exitCode, 0) << views.err;
  EXPECT_EQ(readTextFile(dir_.file("victim.txt")), "precious");
  EXPECT_TRUE(fs::is_empty(dir_.file("elsewhere")));
  for (const char* written : {"merged/summary.md", "out/runs.csv",
                              "views/views/tabletop_k2.plan.json", "views/shards/0/runs.json"})
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir_.file(written)))) << written;
}

TEST_F(HostileInput, AnInterruptedBenchWritesTheRunsItFinished) {
  // Before: SIGINT or SIGTERM ended bench at once, and every run it had finished was lost.
  for (const auto& [jobs, signal] : {std::pair{"1", SIGINT}, std::pair{"2", SIGTERM}}) {
    const std::string out = dir_.file(std::string("out") + jobs);
    const int code = interruptedExitCode(
        {"bench", "--env", "planar", "--objects", "2", "--runs", "1000000", "--methods", "fmrs",
         "--work-limit", "1000", "--jobs", jobs, "--no-plots", "--out", out},
        1.5, signal);
    EXPECT_EQ(code, 128 + signal) << "--jobs " << jobs;
    ASSERT_TRUE(fs::exists(out + "/runs.json")) << "--jobs " << jobs;
    const nlohmann::json runs = nlohmann::json::parse(readTextFile(out + "/runs.json")).at("runs");
    std::set<int> shards;
    for (const nlohmann::json& run : runs) shards.insert(run.at("run").get<int>() % 2);
    EXPECT_FALSE(runs.empty()) << "--jobs " << jobs;
    // With two shards, each shard's runs (even and odd run indices) are in the report.
    if (std::string(jobs) == "2") {
      EXPECT_EQ(shards.size(), 2u);
    }
    EXPECT_TRUE(fs::exists(out + "/summary.md")) << "--jobs " << jobs;
  }
}

/// The children of process `pid` (Linux: /proc/<pid>/task/<pid>/children).
std::vector<pid_t> childrenOf(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::vector<pid_t> out;
  for (pid_t child; in >> child;) out.push_back(child);
  return out;
}

/// True while `pid` runs (a zombie, ended but not yet reaped, does not).
bool running(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z';
}

/// The two shards of `bench`, once both have started (fewer if they did not within 10 s).
std::vector<pid_t> shardsOf(pid_t bench) {
  std::vector<pid_t> shards;
  for (int i = 0; i < 200 && shards.size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    shards = childrenOf(bench);
  }
  return shards;
}

/// Expects every one of `shards` to end within 5 s (their bench has ended); kills any left.
void expectNoneOutlivesItsBench(const std::vector<pid_t>& shards) {
  for (pid_t shard : shards) {
    for (int i = 0; i < 100 && running(shard); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_FALSE(running(shard)) << "shard " << shard << " outlived its parent";
    if (running(shard)) ::kill(shard, SIGKILL);
  }
}

/// `bench --jobs 2` of runs that never end on their own, into `out`.
std::vector<std::string> endlessBench(const std::string& out) {
  return {"bench", "--env",        "planar", "--objects", "2", "--runs",     "1000000", "--methods",
          "fmrs",  "--work-limit", "1000",   "--jobs",    "2", "--no-plots", "--out",   out};
}

TEST_F(HostileInput, BenchShardsDieWithTheirParent) {
  // Before: `bench --jobs 2` killed (here by SIGKILL, which it cannot handle) left its shard
  // processes running to the end of their runs.
  const pid_t parent =
      startCli({"bench", "--env", "planar", "--objects", "16", "--runs", "100000", "--methods",
                "birrt-fmrs", "--jobs", "2", "--no-plots", "--out", dir_.file("out")});
  const std::vector<pid_t> shards = shardsOf(parent);
  ::kill(parent, SIGKILL);
  exitCodeOf(parent);
  ASSERT_EQ(shards.size(), 2u) << "the shards did not start";
  expectNoneOutlivesItsBench(shards);
}

TEST_F(HostileInput, AStopSignalToTheWholeProcessGroupStopsEachShardOnce) {
  // Before: the shards were in the bench's process group, so SIGTERM to the group (a service
  // manager's stop) reached each twice, from the sender and passed on by the bench; the second
  // ended a shard before it wrote its runs, which the report then lacked.
  for (const int signal : {SIGTERM, SIGINT}) {
    const std::string out = dir_.file("out" + std::to_string(signal));
    const pid_t bench = startCli(endlessBench(out));
    const std::vector<pid_t> shards = shardsOf(bench);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    ASSERT_EQ(shards.size(), 2u) << "the shards did not start";
    for (pid_t shard : shards) EXPECT_NE(::getpgid(shard), bench) << "in the bench's group";
    ::kill(-bench, signal);
    EXPECT_EQ(exitCodeOf(bench), 128 + signal);
    expectNoneOutlivesItsBench(shards);
    ASSERT_TRUE(fs::exists(out + "/runs.json")) << signal;
    const nlohmann::json runs = nlohmann::json::parse(readTextFile(out + "/runs.json")).at("runs");
    std::set<int> fromShard;
    for (const nlohmann::json& run : runs) fromShard.insert(run.at("run").get<int>() % 2);
    EXPECT_EQ(fromShard.size(), 2u) << "signal " << signal << ": a shard's runs are missing";
  }
}

TEST_F(HostileInput, AShardReportOfAnEarlierBenchIsNeverMerged) {
  // Before: a shard that ended without writing its runs left in its folder the runs.json of an
  // earlier bench into the same --out, and that was merged as if this bench had made it.
  bench::RunRecord stale = planarRun();
  stale.run = 999999;
  for (const char* shard : {"0", "1"})
    runsFolder(std::string("out/shards/") + shard, {stale}, someProtocol());
  const pid_t bench = startCli(endlessBench(dir_.file("out")));
  const std::vector<pid_t> shards = shardsOf(bench);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(shards.size(), 2u) << "the shards did not start";
  ::kill(shards[0], SIGKILL);  // it ends without its report
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::kill(bench, SIGTERM);
  EXPECT_EQ(exitCodeOf(bench), 128 + SIGTERM);
  const nlohmann::json runs =
      nlohmann::json::parse(readTextFile(dir_.file("out/runs.json"))).at("runs");
  EXPECT_FALSE(runs.empty());
  for (const nlohmann::json& run : runs)
    EXPECT_NE(run.at("run").get<int>(), stale.run) << "an earlier bench's run was merged";
}

}  // namespace
}  // namespace rearrange::testing
