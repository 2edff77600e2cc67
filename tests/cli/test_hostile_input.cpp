// The hostile-input table (docs/hostile-inputs.md): each row runs the `rearrange` binary with an
// argument vector (no shell) on an input a hostile or careless user could give, and checks the
// exit code, that stderr names the option or file at fault and the problem, that no result line
// is printed, that no file appeared in the scratch directory (the roadmap cache included: every
// row fails before the expensive part) and that no raw control character reached the terminal.
// Beside the table: the shell-injection, time-limit, `bench merge` and closed-mesh cases, which
// need a run to succeed or files made by the test. Signals, shards and output folders:
// test_hostile_processes.cpp.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rearrange/arm/arm_roadmap.hpp"
#include "rearrange/bench/reporters.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/robot/robot_model.hpp"
#include "rearrange/world/problem.hpp"
#include "support/cli_run.hpp"
#include "support/hostile_input.hpp"

namespace rearrange::testing {
namespace {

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
      // A value that cannot be negative takes no sign ("-0/2" ran shard 0 of 2).
      {"bench shard -0", bench({"--shard", "-0/2"}), {"--shard", "'-0' has a sign"}},
      {"bench runs +2", bench({"--runs", "+2"}), {"--runs", "'+2' has a sign"}},
      {"a plan's object -0",
       {"validate", kProblem, "{dir}/minus_zero.plan.json"},
       {"{dir}/minus_zero.plan.json", "moves[0].object: -0 has a sign"}},
      // An integer beyond 64 bits was echoed as the double it became (1.8446744073709552e+19).
      {"a plan's object beyond 64 bits",
       {"validate", kProblem, "{dir}/huge_object.plan.json"},
       {"{dir}/huge_object.plan.json", "moves[0].object: 18446744073709551616 is out of range"}},
      {"a plan's version beyond 64 bits",
       {"validate", kProblem, "{dir}/huge_version.plan.json"},
       {"{dir}/huge_version.plan.json", "version: -99999999999999999999 is out of range"}},
      {"bench a shard with --jobs (which it ignored)",
       bench({"--shard", "0/2", "--jobs", "2"}),
       {"--jobs", "a shard (--shard 0/2) runs in one process"}},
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
      {"robot allowed-collision samples beyond the bound",
       {"robot", kData + "/robots/sda10f.planning.json", "--compute-acm", "100000000"},
       {"--compute-acm", "'100000000' is out of range", "[0, 1000000]"}},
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
      // One rule for reals as for integers: no sign where none can be negative, digits on both
      // sides of a point, read as written (each was a time limit; "-0" none at all).
      {"time limit -0", solve({"--time-limit", "-0"}), {"--time-limit", "'-0' has a sign"}},
      {"time limit +5", solve({"--time-limit", "+5"}), {"--time-limit", "'+5' has a sign"}},
      {"time limit 5.", solve({"--time-limit", "5."}), {"--time-limit", "'5.' is not a number"}},
      {"time limit .5e1",
       solve({"--time-limit", ".5e1"}),
       {"--time-limit", "'.5e1' is not a number"}},
      {"time limit 1e-320",
       solve({"--time-limit", "1e-320"}),
       {"--time-limit",
        "'1e-320' is out of range: not 0 and below the smallest normal double "
        "(2.2250738585072014e-308)"}},
      {"joint step +0.001",
       validate({"--max-joint-step", "+0.001"}),
       {"--max-joint-step", "'+0.001' has a sign"}},
      // CLI11 said "--runs: At Most 1 required but received 2".
      {"bench --runs twice",
       bench({"--runs", "1", "--runs", "2"}),
       {"--runs is given twice; it takes one value: give it once"}},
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
      {"robot --package-path of no folder",
       {"robot", kData + "/robots/sda10f.urdf", "--package-path", "{dir}/nowhere"},
       {"--package-path", "{dir}/nowhere"}},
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
      // `--opt=` is an empty value too: CLI11 took the next argument as the value, so
      // `--out= --precompute` wrote the plan to `./--precompute` and lost the flag.
      {"solve --out= before a flag",
       solve({"--out=", "--precompute"}),
       {"--out: the value is empty"}},
      {"robot --write-srdf= before a flag",
       {"robot", kData + "/scenes/arm6-tabletop.json", "--write-srdf=", "--check"},
       {"--write-srdf: the value is empty"}},
      {"bench --out= before a flag",
       bench({"--out=", "--no-plots"}),
       {"--out: the value is empty"}},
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
      {"export onto the scene's joint_limits.yaml",
       {"export", "{dir}/own_files_problem.json", "{dir}/plan.json", "--out",
        "{dir}/joint_limits.yaml"},
       {"--out", "is the input file '{dir}/joint_limits.yaml'"}},
      {"view onto a mesh of the problem's scene",
       {"view", "{dir}/own_files_problem.json", "{dir}/plan.json", "--out", "{dir}/bowl.obj"},
       {"--out", "is the input file '{dir}/bowl.obj'"}},
      {"view --fps without a plan",
       {"view", kProblem, "--out", "{dir}/v.html", "--fps", "30"},
       {"--fps", "times a plan's animation; give the plan file, or leave the option out"}},
      // Before: options that change nothing were taken without a word.
      {"view --vertices of a problem",
       {"view", kProblem, "--out", "{dir}/v.html", "--vertices", "5"},
       {"--vertices", "a problem or plan view draws none: leave the option out"}},
      {"view --cache-dir of a plan",
       {"view", "{dir}/own_files_problem.json", "{dir}/plan.json", "--out", "{dir}/v.html",
        "--cache-dir", "{dir}/nowhere"},
       {"--cache-dir", "sets the roadmap a scene view or --explain draws"}},
      {"roadmap --no-cache with --cache-dir",
       {"roadmap", kData + "/scenes/shelf.json", "--no-cache", "--cache-dir", "{dir}/cache"},
       {"--cache-dir", "is neither read nor written with --no-cache"}},
      {"bench views of the planar environment",
       bench({"--env", "planar", "--view"}),
       {"--view", "the planar environment has no view"}},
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
      // Refused as every JSON number below the smallest normal double is (it read as 9.99989e-321).
      {"cylinder radius of 1e-320",
       {"scene", "{dir}/tiny_cylinder_scene.json"},
       {"{dir}/tiny_cylinder_scene.json",
        "object_types[0].shape.radius: 1e-320 is not 0 and below "
        "the smallest normal double"}},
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
      // A scene's joint_limits.yaml is read with its robot: it was read when the first plan was
      // timed, after the roadmap was built (and cached), and its error named neither the scene
      // nor the key; bench read it after the environments before it.
      {"solve on a scene whose joint_limits.yaml names no joint of the robot",
       solve({}, "{dir}/bad_limits_problem.json"),
       {"{dir}/bad_limits_scene.json: robot.joint_limits: {dir}/bad_limits.yaml: line 2",
        "'no_such_joint' is not a joint of the robot"}},
      {"bench on a second scene whose joint_limits.yaml is bad",
       bench({"--env", "tabletop,{dir}/bad_limits_scene.json"}),
       {"{dir}/bad_limits_scene.json: robot.joint_limits"}},
      // A state chosen for the planning group itself was accepted and changed nothing.
      {"scene whose robot.states names the planning group",
       {"scene", "{dir}/arm_state_scene.json"},
       {"{dir}/arm_state_scene.json", "robot.states names the planning group 'arm'"}},
      // robot makes one output and refuses the options it would ignore (--check ignored --q,
      // --fk and --write-srdf without a word).
      {"robot --check with --q and --write-srdf",
       {"robot", kData + "/scenes/arm6-tabletop.json", "--check", "--q", "joint_1=0.1",
        "--write-srdf", "{dir}/x.srdf"},
       {"--q, --write-srdf: --check checks the robot as its file gives it", "takes no"}},
      {"robot --check with --fk",
       {"robot", kData + "/robots/sda10f.planning.json", "--check", "--fk", "arm_left_tcp"},
       {"--fk: --check checks the robot"}},
      {"robot --write-srdf with --fk",
       {"robot", kData + "/robots/sda10f.urdf", "--write-srdf", "{dir}/x.srdf", "--fk",
        "base_link"},
       {"--fk: --write-srdf writes the chain to --tip at --q and takes no --fk"}},
      {"robot --tip with a planning file",
       {"robot", kData + "/robots/sda10f.planning.json", "--tip", "arm_left_link_1_s"},
       {"--tip: robot FILE prints the model and its planning group's chain"}},
      // A chain without a joint named the link alone, not the robot's file.
      {"robot --tip at the root",
       {"robot", kData + "/robots/sda10f.urdf", "--tip", "base_link"},
       {kData + "/robots/sda10f.urdf: the planning chain from link 'base_link' to link "
                "'base_link' has no movable joint"}},
      // A merge input is a bench's output folder (CLI11 said "dirs: Directory is actually a
      // file").
      {"bench merge of a file",
       {"bench", "merge", "{dir}/file", "--out", "{dir}/m"},
       {"{dir}/file: it is a file, not a directory; a merge input is the output folder of a "
        "bench"}},
      {"bench merge of a FIFO",
       {"bench", "merge", "{dir}/fifo.json", "--out", "{dir}/m"},
       {"{dir}/fifo.json: it is a FIFO (named pipe), not a directory; a merge input is the "
        "output folder"}},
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
  std::ofstream(dir_.file("bad_limits.yaml"))
      << "joint_limits:\n  no_such_joint:\n    has_velocity_limits: true\n    max_velocity: 1\n";
  editScene("bad_limits_scene.json",
            [&](nlohmann::json& s) { s["robot"]["joint_limits"] = dir_.file("bad_limits.yaml"); });
  problem["scene"] = dir_.file("bad_limits_scene.json");
  std::ofstream(dir_.file("bad_limits_problem.json")) << problem.dump(1);
  nlohmann::json arm6 = nlohmann::json::parse(readTextFile(dir_.scene("arm6-tabletop")));
  arm6["robot"]["states"] = {{"arm", "all-zeros"}};
  std::ofstream(dir_.file("arm_state_scene.json")) << arm6.dump(1);
  std::string plan = readTextFile(dir_.file("plan.json"));
  const std::string objectZero = "\"object\":0";
  std::string huge = plan;
  plan.replace(plan.find(objectZero), objectZero.size(), "\"object\":-0");
  std::ofstream(dir_.file("minus_zero.plan.json")) << plan;
  std::string version = huge;
  huge.replace(huge.find(objectZero), objectZero.size(), "\"object\":18446744073709551616");
  std::ofstream(dir_.file("huge_object.plan.json")) << huge;
  const std::size_t at = version.find("\"version\"");
  version.replace(at, version.find(',', at) - at, "\"version\": -99999999999999999999");
  std::ofstream(dir_.file("huge_version.plan.json")) << version;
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

TEST_F(HostileInput, APlanWhoseReplayWouldTakeHoursIsRefusedFirst) {
  // Before: a valid plan whose wrist turns back and forth 10 000 times (418 KB) took 46 s to
  // validate, and `export` and `view` validate first; one at the input bound took hours.
  nlohmann::json plan = nlohmann::json::parse(readTextFile(dir_.file("plan.json")));
  nlohmann::json& transit = plan["moves"][0]["transit_in"];
  const nlohmann::json home = transit[0];
  nlohmann::json swinging = nlohmann::json::array({home});
  for (int i = 0; i < 3000; ++i) {
    nlohmann::json q = home;
    q[6] = i % 2 == 0 ? -1.9 : 1.9;
    swinging.push_back(q);
  }
  for (std::size_t i = 0; i < transit.size(); ++i) swinging.push_back(transit[i]);
  transit = swinging;
  std::ofstream(dir_.file("swinging.plan.json")) << plan.dump();
  for (const std::vector<std::string>& command :
       {std::vector<std::string>{"validate"}, {"export", "--out", "{dir}/t.json"}}) {
    std::vector<std::string> args = {command[0], kProblem, "{dir}/swinging.plan.json"};
    args.insert(args.end(), command.begin() + 1, command.end());
    expectRefused({command[0] + " of a plan of 1.1e7 states", args,
                   {"{dir}/swinging.plan.json", "states checked at the step of 0.001 rad, more "
                                                "than the 10000000 a plan file may need"}});
  }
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

TEST_F(HostileInput, AnExportBeyondTheFileBoundIsRefusedBeforeItIsWritten) {
  // Before: a plan near the replay bound, or one timed at slow scales, was written whatever its
  // size (73 MB), beyond what any file the project reads may hold.
  expectRefused(
      {"export of a trajectory beyond 64 MiB",
       {"export", kProblem, "{dir}/plan.json", "--velocity-scale", "0.0025", "--acceleration-scale",
        "0.0025", "--out", "{dir}/t.json"},
       {"{dir}/t.json", "points) takes more than the 64 MiB a file may have; nothing written"}});
}

TEST_F(HostileInput, AnExportOfTooManyPointsIsRefusedBeforeItsPointsAreMade) {
  // Before: joint limits of 1e-6 rad/s (allowed) timed the plan at 2e7 points, made in 16 s and
  // 4.1 GB before the file bound was checked, and ran out of memory (exit 4).
  std::string limits = "joint_limits:\n";
  for (const char* joint : {"1_s", "2_l", "3_e", "4_u", "5_r", "6_b", "7_t"})
    limits += std::string("  arm_left_joint_") + joint +
              ": {has_velocity_limits: true, max_velocity: 1e-6, has_acceleration_limits: true, "
              "max_acceleration: 1e-6}\n";
  std::ofstream(dir_.file("slow.yaml")) << limits;
  editScene("slow_scene.json",
            [&](nlohmann::json& s) { s["robot"]["joint_limits"] = dir_.file("slow.yaml"); });
  nlohmann::json problem = nlohmann::json::parse(readTextFile(kProblem));
  problem["scene"] = dir_.file("slow_scene.json");
  std::ofstream(dir_.file("slow_problem.json")) << problem.dump(1);
  expectRefused({"export at joint limits of 1e-6 rad/s",
                 {"export", "{dir}/slow_problem.json", "{dir}/plan.json", "--out", "{dir}/t.json"},
                 {"{dir}/plan.json", "points of", "joints, more than the 11184810 values it may "
                                                  "hold"}});
}

TEST_F(HostileInput, ARobotHomeOfTheWrongLengthIsTheScenesError) {
  // Before: a scene's robot.home of 5 or 7 values for the 6 planned joints was reported as a
  // missing <group_state name="home"> of the SRDF, a state the scene never named.
  nlohmann::json scene = nlohmann::json::parse(readTextFile(dir_.scene("arm6-tabletop")));
  for (const std::size_t values : {5, 7}) {
    scene["robot"]["home"] = std::vector<double>(values, 0.1);
    std::ofstream(dir_.file("home_scene.json")) << scene.dump(1);
    expectRefused({"a robot.home of " + std::to_string(values) + " values",
                   {"robot", "{dir}/home_scene.json"},
                   {"{dir}/home_scene.json", "robot.home: " + std::to_string(values) +
                                                 " values, the planning group 'arm' has 6 joints "
                                                 "(joint_1, joint_2, joint_3, joint_4, joint_5, "
                                                 "joint_6)"}});
    const CliRun r = runCli({"robot", dir_.file("home_scene.json")});
    EXPECT_FALSE(contains(r.err, ".srdf")) << "the SRDF is not at fault: " << r.err;
  }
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
  other = seeded(other);
  bench::BenchmarkProtocol longer = protocol;
  longer.timeLimit = 60;
  bench::RunRecord otherLonger = other;
  otherLonger.timeLimit = 60;
  const std::string mixed = runsFolder("mixed", {otherLonger}, longer);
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

TEST_F(HostileInput, BenchOptionsBeforeMergeAreRefusedAndMergeTakesNoPlots) {
  // Before: `bench --no-plots --env tabletop --out elsewhere merge D --out M` parsed the bench
  // options and dropped them (plots drawn, nothing said), and merge refused --no-plots.
  const std::string runs = runsFolder("runs", {planarRun()}, someProtocol());
  expectRefused({"bench options before merge",
                 {"bench", "--no-plots", "--env", "tabletop", "merge", runs, "--out", "{dir}/m"},
                 {"--env, --no-plots", "change nothing a merge does"}});
  const CliRun r = runCli({"bench", "merge", runs, "--out", dir_.file("m"), "--no-plots"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_.file("m") + "/runs.json"));
  for (const auto& entry : fs::directory_iterator(dir_.file("m")))
    EXPECT_NE(entry.path().extension(), ".png") << entry.path();
}

TEST_F(HostileInput, BenchMergeNeverWritesIntoAnInputFolder) {
  // Before: `bench merge A --out A` rewrote A's runs.json and summary.md. The same folder by
  // another name (a link) is the same input.
  const std::string a = runsFolder("a", {planarRun()}, someProtocol());
  fs::create_directory_symlink(a, dir_.file("link"));
  const std::string runs = readTextFile(a + "/runs.json");
  // It said "input file" of a folder.
  expectRefused({"bench merge into its input folder",
                 {"bench", "merge", a, "--out", "{dir}/link"},
                 {"--out", "'{dir}/link' is the input folder '" + a + "'"}});
  expectRefused({"bench merge into its second input folder",
                 {"bench", "merge", dir_.file("link"), a, "--out", a},
                 {"--out", "'" + a + "' is the input folder '{dir}/link'"}});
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
      {"seconds", 1e308, "is not a number of seconds in [0, 1e15]"},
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
  // Before: a run solved but not valid, or valid with a timeout, was merged and counted.
  const std::vector<std::pair<nlohmann::json, std::string>> inconsistent = {
      {{{"valid", false}}, "runs[0]: solved is true but valid is false"},
      {{{"solved", false}}, "runs[0]: solved is false but valid is true"},
      {{{"status", "timeout"}}, "runs[0]: valid is true but status is 'timeout'"}};
  for (std::size_t i = 0; i < inconsistent.size(); ++i) {
    const std::string folder =
        runsFolder("inconsistent" + std::to_string(i), {greedy}, someProtocol());
    nlohmann::json runs = nlohmann::json::parse(readTextFile(folder + "/runs.json"));
    runs["runs"][0].update(inconsistent[i].first);
    std::ofstream(folder + "/runs.json") << runs.dump(1);
    expectRefused({"a run whose solved, valid and status disagree",
                   {"bench", "merge", folder, "--out", "{dir}/m"},
                   {folder + "/runs.json", inconsistent[i].second}});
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

TEST_F(HostileInput, BenchMergeTakesTheRunsOfASceneFileByItsLabel) {
  // Before: the runs `bench --env scene.json` wrote (and its shards) were refused by merge:
  // "runs[0].env: 'arm6-tabletop' is not an environment". A label is letters, digits, '-' and
  // '_', so it names report files inside --out and nothing else.
  bench::RunRecord run = planarRun();
  run.env = "arm6-tabletop";
  run = seeded(run);
  const std::string folder = runsFolder("scene", {run}, someProtocol());
  const CliRun r = runCli({"bench", "merge", folder, "--out", dir_.file("merged"), "--no-plots"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_.file("merged/arm6-tabletop-k2.log")));
  run.env = "arm6.tabletop";
  expectRefused(
      {"an env that is neither an environment nor a label",
       {"bench", "merge", runsFolder("dotted", {seeded(run)}, someProtocol()), "--out", "{dir}/m"},
       {"runs[0].env: 'arm6.tabletop' is not an environment",
        "nor a scene file's label (letters, digits, '-' and '_')"}});
}

TEST_F(HostileInput, BenchMergeIntoAMissingFolderChecksEveryReportFirst) {
  // Before: with --out missing, the reports' paths went unchecked; runs.csv, runs.json and
  // summary.md were written, then the temporary file of the longer OMPL log had too long a path:
  // half a report. The length is where summary.md's temporary fits and the log's does not (the
  // temporary name holds the writer's pid, which has about as many digits as this one's).
  bench::RunRecord run = planarRun();
  run.env = "tabletop-large";
  run.objects = 16;
  run = seeded(run);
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

TEST_F(HostileInput, AMeshIsReadOnlyInAFormatWhoseReaderIsBounded) {
  // Before: assimp read any format it knew, and its readers recurse on what a file nests: a .gltf
  // of 200 000 nested arrays, a COLLADA file of 50 000 nested nodes and a DirectX file of 50 000
  // nested frames crashed the process (SIGSEGV), as did a PLY face naming a vertex it lacks
  // (read beyond the vertices); a PLY header of 4e9 vertices ran out of memory (std::bad_alloc).
  const std::string d = dir_.path().string();
  std::ofstream(d + "/deep.gltf") << "{\"asset\": {\"version\": \"2.0\"}, \"x\": "
                                  << std::string(200000, '[') << std::string(200000, ']') << "}";
  std::string nodes;
  for (int i = 0; i < 50000; ++i) nodes += "<node>";
  for (int i = 0; i < 50000; ++i) nodes += "</node>";
  std::ofstream(d + "/deep.dae")
      << "<?xml version=\"1.0\"?><COLLADA version=\"1.4.1\"><library_visual_scenes>"
         "<visual_scene id=\"s\">"
      << nodes << "</visual_scene></library_visual_scenes></COLLADA>\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n0.01 0 0\n0 0.01 0\n";
  std::ofstream(d + "/far.ply") << ply << "3 0 1 1000000\n";
  std::ofstream(d + "/negative.ply") << ply << "3 0 1 -1\n";
  // A face of no vertex aborted assimp's triangulation (exit 134); another element of 30 million
  // rows took its reader 10 s.
  std::ofstream(d + "/face0.ply") << ply << "0\n";
  std::ofstream(d + "/rows.ply") << "ply\nformat ascii 1.0\ncomment " << std::string(1000000, 'x')
                                 << "\nelement edge 800000\nproperty int a\nend_header\n";
  // Face lists of 0x20000000 vertices, binary and ASCII (4 GB and 17 s in assimp's reader).
  const std::string listHeader =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face "
      "1\nproperty list uint int vertex_indices\nend_header\n";
  {
    std::ofstream binary(d + "/longlist.ply", std::ios::binary);
    binary << "ply\nformat binary_little_endian 1.0\n" << listHeader;
    const float vertices[9] = {0, 0, 0, 0.01f, 0, 0, 0, 0.01f, 0};
    binary.write(reinterpret_cast<const char*>(vertices), sizeof vertices);
    const unsigned char count[4] = {0, 0, 0, 0x20};  // little endian 0x20000000
    binary.write(reinterpret_cast<const char*>(count), 4);
    const int indices[3] = {0, 1, 2};
    binary.write(reinterpret_cast<const char*>(indices), sizeof indices);
  }
  std::ofstream(d + "/longlist_ascii.ply") << "ply\nformat ascii 1.0\n" << listHeader
                                           << "0 0 0\n0.01 0 0\n0 0.01 0\n536870912 0 1 2\n";
  // No end_header: assimp's reader looked for it without end (the process hung).
  std::ofstream(d + "/noend.ply") << "ply\nformat ascii 1.0\n";
  // A signed char count of 0xff is -1, which assimp took as 2^32 - 1.
  {
    std::ofstream binary(d + "/signedlist.ply", std::ios::binary);
    binary << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty "
              "float y\nproperty float z\nelement face 1\nproperty list char int "
              "vertex_indices\nend_header\n";
    const float vertices[9] = {0, 0, 0, 0.01f, 0, 0, 0, 0.01f, 0};
    binary.write(reinterpret_cast<const char*>(vertices), sizeof vertices);
    binary.put(static_cast<char>(0xff));
  }
  // A valid tetrahedron whose first vertex has x = -0.02: its float begins with 0x0a, which
  // assimp stepped over, and reading every value one byte late it aborted (exit 134).
  {
    std::ofstream binary(d + "/firstlf.ply", std::ios::binary);
    binary << "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty "
              "float y\nproperty float z\nelement face 4\nproperty list uchar int "
              "vertex_indices\nend_header\n";
    const float vertices[12] = {-0.02f, 0, 0, 0.02f, 0, 0, 0, 0.02f, 0, 0, 0, 0.02f};
    binary.write(reinterpret_cast<const char*>(vertices), sizeof vertices);
    const std::int32_t faces[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
    for (const auto& face : faces) {
      binary.put(3);
      binary.write(reinterpret_cast<const char*>(face), sizeof face);
    }
  }
  // COLLADA's counts, strides and offsets, which assimp indexes by: each of these crashed it
  // (exit 139 or 134), and count="11" over 12 values loaded a coordinate from past the array.
  const auto dae = [&](const std::string& name, const std::string& from, const std::string& to,
                       const std::string& extra = "") {
    std::string text =
        "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<COLLADA "
        "xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
        "<asset><unit meter=\"1\"/><up_axis>Z_UP</up_axis></asset>\n<library_geometries>\n"
        "<geometry id=\"g\"><mesh>\n<source id=\"pos\"><float_array id=\"pos-a\" count=\"12\">"
        "-0.02 -0.02 0  0.02 -0.02 0  0 0.02 0  0 0 0.03</float_array>\n<technique_common>"
        "<accessor source=\"#pos-a\" count=\"4\" stride=\"3\"><param name=\"X\" type=\"float\"/>"
        "<param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor>"
        "</technique_common></source>\n<vertices id=\"v\"><input semantic=\"POSITION\" "
        "source=\"#pos\"/></vertices>\n<triangles count=\"4\"><input semantic=\"VERTEX\" "
        "source=\"#v\" offset=\"0\"/><p>0 1 2 0 1 3 1 2 3 0 2 3</p></triangles>\n</mesh></geometry>\n"
        "</library_geometries>\n" + extra +
        "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\"><instance_geometry "
        "url=\"#g\"/></node></visual_scene></library_visual_scenes>\n<scene><instance_visual_scene "
        "url=\"#s\"/></scene>\n</COLLADA>\n";
    if (!from.empty()) text.replace(text.find(from), from.size(), to);
    std::ofstream(d + "/" + name) << text;
  };
  dae("tetrahedron.dae", "", "");
  dae("count0.dae", "count=\"12\"", "count=\"0\"");
  dae("count11.dae", "count=\"12\"", "count=\"11\"");
  dae("countneg.dae", "count=\"12\"", "count=\"-1\"");
  dae("stride.dae", "stride=\"3\"", "stride=\"1000000000\"");
  dae("offset.dae", "stride=\"3\"", "stride=\"3\" offset=\"1000000000\"");
  dae("pneg.dae", "0 2 3</p>", "0 2 -5</p>");
  dae("nogeometry.dae", "url=\"#g\"", "url=\"#nope\"");  // assimp gave no reason
  // Coordinates of a Name_array (a crash), an id used twice (the check read one array, assimp
  // another), an empty <p> (an abort), 1 001 instances of one geometry (16 s and 2.35 GB at 5 000).
  const std::string floats =
      "<float_array id=\"pos-a\" count=\"12\">-0.02 -0.02 0  0.02 -0.02 0  0 "
      "0.02 0  0 0 0.03</float_array>";
  dae("namearray.dae", floats,
      "<Name_array id=\"pos-a\" count=\"12\">a b c d e f g h i j k l</Name_array>");
  dae("twoids.dae", "", "", "<library_images><image id=\"pos-a\"/></library_images>\n");
  dae("emptyp.dae", "<p>0 1 2 0 1 3 1 2 3 0 2 3</p>", "<p></p>");
  dae("hexfloat.dae", "0 0 0.03</float_array>", "0 0 0x1p-5</float_array>");  // read as 0
  std::string instances;
  for (int i = 0; i < 1001; ++i) instances += "<instance_geometry url=\"#g\"/>";
  dae("instances.dae", "<instance_geometry url=\"#g\"/>", instances);
  // Read as other data than written, without a word: a fourth vertex of a facet dropped, a file
  // cut short loaded as far as it went, `0x1p-5` read as 0, `v 0 0` completed from the next line.
  const std::string facet =
      "facet normal 0 0 0\nouter loop\nvertex -0.02 -0.02 0\n"
      "vertex 0.02 -0.02 0\nvertex 0 0.02 0\n";
  std::ofstream(d + "/four.stl") << "solid s\n"
                                 << facet << "vertex 0 0 0.03\nendloop\nendfacet\n"
                                 << "endsolid s\n";
  std::ofstream(d + "/cut.stl") << "solid s\n" << facet << "endloop\nendfacet\n" << facet;
  const std::string tetrahedron = "f 1 2 3\nf 1 2 4\nf 2 3 4\nf 1 3 4\n";
  std::ofstream(d + "/hex.obj") << "v 0x1p-5 0 0\nv 0.02 -0.02 0\nv 0 0.02 0\nv 0 0 0.03\n"
                                << tetrahedron;
  std::ofstream(d + "/short.obj") << "v 0 0\nv 0.02 -0.02 0\nv 0 0.02 0\nv 0 0 0.03\n"
                                  << tetrahedron;
  dae("skin.dae", "", "",
      "<library_controllers><controller id=\"c\"><skin source=\"#g\"/></controller>"
      "</library_controllers>\n");
  // Lines as assimp reads them end at CR too: 200 000 elements on one LF line took it 26 s
  // (quadratic), and a face row after a CR hid its list of 0x20000000 vertices.
  std::string crElements;
  for (int i = 0; i < 200000; ++i) crElements += "element a 0\r";
  std::ofstream(d + "/crheader.ply") << "ply\nformat ascii 1.0\n"
                                     << crElements << "\n"
                                     << ply.substr(ply.find("element")) << "3 0 1 2\n";
  std::string twoFaces = listHeader;
  twoFaces.replace(twoFaces.find("face 1"), 6, "face 2");
  std::ofstream(d + "/crrows.ply")
      << "ply\nformat ascii 1.0\n"
      << twoFaces << "0 0 0\r0.01 0 0\r0 0.01 0\r3 0 1 2\r536870912 0 1 2\n";
  std::ofstream(d + "/huge.ply") << "ply\nformat binary_little_endian 1.0\nelement vertex "
                                  "4000000000\nproperty float x\nproperty float y\nproperty "
                                  "float z\nend_header\n";
  // assimp ends the header at the whole token `end_header`, after blanks: the check ended it at
  // `end_headerX` and never saw the 300 000 000 vertices assimp then read (hung, 3.4 GB), and
  // refused ` end_header` as no end at all.
  std::ofstream(d + "/endheaderx.ply")
      << "ply\nformat ascii 1.0\nend_headerX\nelement vertex 300000000\n"
      << ply.substr(ply.find("property"));
  std::ofstream(d + "/blankend.ply")
      << "ply\nformat ascii 1.0\n"
      << listHeader.substr(0, listHeader.find("end_header")) << " end_header\n"
      << "0 0 0\n0.01 0 0\n0 0.01 0\n536870912 0 1 2\n";
  // assimp takes the first format line: the check took the last and walked the rows in another
  // encoding, missing a list of 0x20000000 values (4.1 GB).
  std::ofstream(d + "/twoformats.ply")
      << "ply\nformat ascii 1.0\n"
      << listHeader.substr(0, listHeader.find("end_header"))
      << "format binary_little_endian 1.0\nend_header\n0 0 0\n0.01 0 0\n0 0.01 0\n536870912 0 1 2\n";
  {
    std::ofstream binary(d + "/twoformats_binary.ply", std::ios::binary);
    binary << "ply\nformat binary_big_endian 1.0\nformat binary_little_endian 1.0\n" << listHeader;
    const unsigned char vertices[36] = {};
    binary.write(reinterpret_cast<const char*>(vertices), sizeof vertices);
    const unsigned char count[4] = {0x20, 0, 0, 0};  // big endian 0x20000000
    binary.write(reinterpret_cast<const char*>(count), 4);
    binary.write(std::string(200, '\0').data(), 200);
  }
  // COLLADA node instances: assimp follows them without a cycle check (a node instancing itself
  // crashed the process, SIGSEGV) or a count of the copies (2^24 from 24 nodes: 2.9 GB).
  std::ofstream(d + "/instanced.dae")
      << "<?xml version=\"1.0\"?>\n<COLLADA version=\"1.4.1\"><library_visual_scenes>"
         "<visual_scene id=\"s\">\n<node id=\"n\"><instance_node url=\"#n\"/></node>"
         "</visual_scene></library_visual_scenes></COLLADA>\n";
  // 200 000 one-triangle OBJ objects (3.6 MB) ran past 60 s in assimp's reader; CR ends a line
  // for it as LF does.
  std::string objects = "v 0 0 0\nv 0.01 0 0\nv 0 0.01 0\n";
  for (int i = 0; i < 10001; ++i) objects += "o p\rf 1 2 3\r";
  std::ofstream(d + "/objects.obj") << objects;
  // 200 000 groups took 2.5 s and 680 MB.
  std::string groups = "v 0 0 0\nv 0.01 0 0\nv 0 0.01 0\n";
  for (int i = 0; i < 10001; ++i) groups += "g p\nf 1 2 3\n";
  std::ofstream(d + "/groups.obj") << groups;
  // One face of 200 000 vertices (within the triangle bound) ran past 60 s: assimp triangulates a
  // polygon in quadratic time. Its second half is on a line the `\` continues.
  std::string disc, face = "f";
  for (int i = 0; i < 1001; ++i) {
    disc += "v " + std::to_string(0.05 * std::cos(i * 6.283 / 1001)) + " " +
            std::to_string(0.05 * std::sin(i * 6.283 / 1001)) + " 0\n";
    face += " " + std::to_string(i + 1) + (i == 500 ? " \\\r\n" : "");
  }
  std::ofstream(d + "/bigface.obj") << disc << "\n" << face << "\n";
  // A UTF-16 OBJ held "no triangle" for assimp.
  std::string utf16 = "\xFF\xFE";
  for (const char c : std::string("v 0 0 0\nv 0.01 0 0\nv 0 0.01 0\nf 1 2 3\n"))
    utf16 += std::string{c, '\0'};
  std::ofstream(d + "/utf16.obj", std::ios::binary) << utf16;
  // Only degenerate triangles, collinear and of one vertex: the obstacle was loaded and used.
  std::ofstream(d + "/degenerate.obj") << "v 0 0 0\nv 0.01 0 0\nv 0.02 0 0\nf 1 2 3\nf 1 1 1\n";
  const std::vector<std::pair<std::string, std::string>> meshes = {
      {"endheaderx.ply",
       "its header declares vertex 300000000, more than the 750000 a mesh of at most 250000 "
       "triangles holds"},
      {"blankend.ply", "face 0 lists 536870912 values, more than the 1000 a polygon may have"},
      {"twoformats.ply", "face 0 lists 536870912 values, more than the 1000 a polygon may have"},
      {"twoformats_binary.ply",
       "face 0 lists 536870912 values, more than the 1000 a polygon may have"},
      {"deep.gltf",
       "'.gltf' files are not read; a mesh is an OBJ (.obj), STL (.stl), PLY (.ply) "
       "or COLLADA (.dae) file"},
      {"deep.dae", "XML elements nested more than 100 deep (line 1); a mesh file may nest at most"},
      {"far.ply", "face 0 of mesh 0 names vertex 1000000, of 3"},
      {"negative.ply", "face 0 of mesh 0 names vertex 4294967295, of 3"},
      {"huge.ply",
       "its header declares vertex 4000000000, more than the 750000 a mesh of at "
       "most 250000 triangles holds"},
      {"longlist.ply", "face 0 lists 536870912 values, more than the 1000 a polygon may have"},
      {"longlist_ascii.ply",
       "face 0 lists 536870912 values, more than the 1000 a polygon may have"},
      {"signedlist.ply", "face 0 lists 4294967295 values, more than the 1000 a polygon may have"},
      {"count0.dae", "line 6: <float_array> declares count 0 and holds 12 values"},
      {"count11.dae", "line 6: <float_array> declares count 11 and holds 12 values"},
      {"countneg.dae", "line 6: <float_array> has count '-1', which is not a count"},
      {"stride.dae",
       "line 7: <accessor> reads 4000000000 values (offset + count x stride) of an array of 12"},
      {"offset.dae",
       "line 7: <accessor> reads 1000000012 values (offset + count x stride) of an array of 12"},
      {"skin.dae", "line 12: <controller> (a skin or morph) is not read"},
      {"pneg.dae", "line 9: <p> holds '-5', which is not an index (digits, below 10^9)"},
      {"nogeometry.dae", "cannot load the mesh: the reader made no complete scene of it"},
      {"namearray.dae", "line 7: <accessor> names the source '#pos-a', which is no <float_array>"},
      {"twoids.dae", "line 12: <image> has the id 'pos-a' of the <float_array> of line 6"},
      {"emptyp.dae", "line 9: <p> is empty: a primitive of no vertex"},
      {"hexfloat.dae", "line 6: <float_array> holds '0x1p-5', which is not a decimal number"},
      {"instances.dae",
       "line 12: <instance_geometry> makes 1001 geometry instances, more than the 1000"},
      {"face0.ply", "face 0 of mesh 0 has no vertex"},
      {"rows.ply", "its header declares edge 800000, more than the 750000 rows another element"},
      {"four.stl", "line 3: a facet of 4 vertices; an STL facet is a triangle of 3"},
      {"cut.stl", "the file ends inside a facet, before its 'endsolid' line (cut short?)"},
      {"hex.obj", "line 1: a vertex coordinate '0x1p-5', which is not a decimal number"},
      {"short.obj", "line 1: a vertex of 2 numbers; a 'v' line holds x y z, with w or r g b"},
      {"firstlf.ply",
       "its binary rows begin with the byte 0x0a, which the PLY reader takes for the header's line "
       "end"},
      {"noend.ply", "its header has no end_header line within its first 1000 lines"},
      {"crheader.ply",
       "its header has no end_header line within its first 1000 lines, more "
       "than a PLY header may have"},
      {"crrows.ply", "face 1 lists 536870912 values, more than the 1000 a polygon may have"},
      {"instanced.dae", "it instances a node by reference (<instance_node>, line 3)"},
      {"objects.obj", "line 4: more than 10000 objects ('o' lines)"},
      {"groups.obj", "line 20004: more than 10000 groups ('g' lines)"},
      {"bigface.obj", "line 1003: a face of more than 1000 vertices"},
      {"degenerate.obj", "the file holds no triangle of area > 0"},
      {"utf16.obj",
       "the text is UTF-16 (little-endian, with a byte-order mark); an OBJ file is read as UTF-8: "
       "convert it (iconv -f UTF-16 -t UTF-8)"}};
  for (const auto& [mesh, why] : meshes) {
    const std::string file = d + "/" + mesh;  // clang: a lambda may not capture a binding
    editScene(mesh + "_scene.json",
              [&](nlohmann::json& s) { s["static_obstacles"][1]["shape"]["file"] = file; });
    expectRefused({"a mesh " + mesh,
                   {"scene", "{dir}/" + mesh + "_scene.json"},
                   {"{dir}/" + mesh + "_scene.json", "static_obstacles[1].shape.file",
                    "{dir}/" + mesh, why}});
  }
}

TEST_F(HostileInput, APosePoolOfTooManyGraspSolvesIsRefusedFirst) {
  // Before: the pool's bound counted candidates, and each costs one IK per grasp: 360 + 360
  // grasps on the arm6 tabletop's 105 candidates ran `scene` past 60 s.
  editScene("grasps_scene.json", [](nlohmann::json& s) {
    s["object_types"][0]["grasps"]["side"]["count"] = 360;
    s["object_types"][0]["grasps"]["top"]["count"] = 360;
  });
  const auto start = std::chrono::steady_clock::now();
  expectRefused({"a pose pool of too many grasp IK solves",
                 {"scene", "{dir}/grasps_scene.json"},
                 {"{dir}/grasps_scene.json: pose_pool: its ", "grasp IK solves, more than the " +
                                                                  std::to_string(arm::kMaxGraspSolves) +
                                                                  " a scene may ask for"}});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST_F(HostileInput, AFileAMeshReadsIsAnInputNoOutputReplaces) {
  // Before: an OBJ's material library (read by assimp beside the mesh) was replaced by
  // `export --out` with exit 0.
  const std::string d = dir_.path().string();
  std::ofstream(d + "/mat.obj") << "mtllib mat.mtl\n" << readTextFile(kData + "/meshes/bowl.obj");
  std::ofstream(d + "/mat.mtl") << "newmtl m\nKd 1 0 0\n";
  editScene("mat_scene.json", [&](nlohmann::json& s) {
    s["static_obstacles"][1]["shape"]["file"] = d + "/mat.obj";
  });
  nlohmann::json problem = nlohmann::json::parse(readTextFile(kProblem));
  problem["scene"] = d + "/mat_scene.json";
  std::ofstream(d + "/mat_problem.json") << problem.dump(1);
  expectRefused({"export onto a mesh's material library",
                 {"export", "{dir}/mat_problem.json", "{dir}/plan.json", "--out", "{dir}/mat.mtl"},
                 {"--out", "is the input file '{dir}/mat.mtl'"}});
  EXPECT_EQ(readTextFile(d + "/mat.mtl"), "newmtl m\nKd 1 0 0\n");
}

TEST_F(HostileInput, EveryFileARobotIsReadFromIsAnInputNoOutputReplaces) {
  // Before: the scene's SRDF and joint_limits.yaml (robot --write-srdf) and the package.xml the
  // package search read (robot, solve --out, export --out) were replaced, exit 0, and the scene
  // no longer loaded.
  fs::copy(kData + "/robots/rearrange_arm6", dir_.file("arm6"), fs::copy_options::recursive);
  nlohmann::json scene = nlohmann::json::parse(readTextFile(dir_.scene("arm6-tabletop")));
  scene["robot"]["urdf"] = dir_.file("arm6/urdf/rearrange_arm6.urdf");
  scene["robot"]["srdf"] = dir_.file("arm6/config/rearrange_arm6.srdf");
  scene["robot"]["package_paths"] = {dir_.file("arm6")};
  std::ofstream(dir_.file("arm6_scene.json")) << scene.dump(1);
  nlohmann::json problem =
      nlohmann::json::parse(readTextFile(kData + "/problems/arm6_tabletop_swap.json"));
  problem["scene"] = dir_.file("arm6_scene.json");
  std::ofstream(dir_.file("arm6_problem.json")) << problem.dump(1);
  const std::string why = "', which the output would replace; write elsewhere";
  for (const char* file : {"config/rearrange_arm6.srdf", "config/joint_limits.yaml", "package.xml"})
    expectRefused({std::string("robot --write-srdf onto ") + file,
                   {"robot", "{dir}/arm6_scene.json", "--write-srdf", "{dir}/arm6/" + std::string(file)},
                   {"--write-srdf", "{dir}/arm6/" + std::string(file) + why}});
  expectRefused({"export --out onto the package.xml",
                 {"export", "{dir}/arm6_problem.json", "{dir}/plan.json", "--out",
                  "{dir}/arm6/package.xml"},
                 {"--out", "{dir}/arm6/package.xml" + why}});
  expectRefused({"solve --out onto the package.xml",
                 solve({"--out", "{dir}/arm6/package.xml", "--cache-dir", sharedCliCacheDir()},
                       "{dir}/arm6_problem.json"),
                 {"--out", "{dir}/arm6/package.xml" + why}});
}

TEST_F(HostileInput, BenchMergeRefusesARunOfAnotherSeedThanItsProtocolGives) {
  // Before: a run's seed was part of its key and never checked, so run 0 of a forged seed
  // beside the real run 0 was counted as a second instance (2 runs of a cell of 1).
  const std::string real = runsFolder("real", {planarRun()}, someProtocol());
  bench::RunRecord forged = planarRun();
  forged.seed = 7;
  const std::string expected = std::to_string(bench::instanceSeed(1, "planar", 2, 0));
  expectRefused({"a run of a forged seed",
                 {"bench", "merge", real, runsFolder("forged", {forged}, someProtocol()), "--out",
                  "{dir}/m"},
                 {"{dir}/forged/runs.json",
                  "runs[0].seed: run 0 of planar k=2 has seed 7, not " + expected +
                      ", the instance seed its protocol (seed 1) gives it"}});
  bench::RunRecord limited = planarRun();
  limited.timeLimit = 3;
  expectRefused({"a run of another time limit than its protocol's",
                 {"bench", "merge", runsFolder("limited", {limited}, someProtocol()), "--out",
                  "{dir}/m"},
                 {"{dir}/limited/runs.json",
                  "runs[0].time_limit: 3 s is not the time limit of its protocol (10 s)"}});
  bench::RunRecord beyond = planarRun();
  beyond.run = 2;
  expectRefused({"a run beyond the runs per cell",
                 {"bench", "merge", runsFolder("beyond", {seeded(beyond)}, someProtocol()),
                  "--out", "{dir}/m"},
                 {"{dir}/beyond/runs.json", "beyond the 2 runs per cell of its protocol"}});
}

/// A copy of rearrange_arm6 in `folder` (its SRDF edited by `editSrdf`) and the arm6 tabletop
/// scene `folder`.json that reads it.
std::string arm6Scene(ArmTestDir& dir, const std::string& folder,
                      const std::function<void(std::string&)>& editSrdf) {
  fs::copy(kData + "/robots/rearrange_arm6", dir.file(folder), fs::copy_options::recursive);
  const std::string srdf = dir.file(folder + "/config/rearrange_arm6.srdf");
  std::string text = readTextFile(srdf);
  editSrdf(text);
  std::ofstream(srdf) << text;
  nlohmann::json scene = nlohmann::json::parse(readTextFile(dir.scene("arm6-tabletop")));
  scene["robot"]["urdf"] = dir.file(folder + "/urdf/rearrange_arm6.urdf");
  scene["robot"]["srdf"] = srdf;
  scene["robot"]["package_paths"] = {dir.file(folder)};
  std::ofstream(dir.file(folder + ".json")) << scene.dump(1);
  return dir.file(folder + ".json");
}

void replaceOnce(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

/// A URDF of one link `a` holding `collisions`, in the scratch directory as `name`.
std::string oneLinkUrdf(ArmTestDir& dir, const std::string& name, const std::string& collisions) {
  std::ofstream(dir.file(name)) << "<robot name=\"r\"><link name=\"a\">" << collisions
                                << "</link></robot>\n";
  return dir.file(name);
}

std::string repeated(const std::string& text, std::size_t times) {
  std::string out;
  for (std::size_t i = 0; i < times; ++i) out += text;
  return out;
}

TEST_F(HostileInput, ARobotOfTooManyCollisionShapesIsRefusedFirst) {
  // Before: a link of 200 000 boxes (6.6 MB) ran `robot --check` and `scene` past 60 s.
  const std::string box = "<collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision>";
  oneLinkUrdf(dir_, "boxes.urdf", repeated(box, robot::kMaxLinkCollisionShapes + 1));
  expectRefused({"a link of more collision shapes than the bound",
                 {"robot", "{dir}/boxes.urdf", "--check"},
                 {"{dir}/boxes.urdf: line 1: link 'a' has 257 collision shapes, more than the "
                  "256 a link may have"}});
  std::string links;
  for (int i = 0; i < 5; ++i)
    links += "<link name=\"l" + std::to_string(i) + "\">" + repeated(box, 205) +
             "</link><joint name=\"j" + std::to_string(i) +
             "\" type=\"fixed\"><parent link=\"a\"/><child link=\"l" + std::to_string(i) +
             "\"/></joint>";
  std::ofstream(dir_.file("many.urdf")) << "<robot name=\"r\"><link name=\"a\"/>" << links
                                        << "</robot>\n";
  // Refused by their pairs across links (the bound of 1 024 shapes let 256 on each of four).
  expectRefused({"a robot of more collision shapes than the bound",
                 {"robot", "{dir}/many.urdf"},
                 {"{dir}/many.urdf: with line 1: link 'l1' the robot has 42025 pairs of collision "
                  "shapes on different links, more than the 10000 a robot may have"}});
}

TEST_F(HostileInput, ARobotOfTooManyShapePairsIsRefusedFirst) {
  // Before: 256 copies of a link's own mesh on each of four links (1 024 shapes, within the
  // count bounds) ran `robot --check` 41 s and `scene` past 60 s.
  const std::string box = "<collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision>";
  std::string links;
  for (int i = 0; i < 3; ++i)
    links += "<link name=\"l" + std::to_string(i) + "\">" + repeated(box, 100) +
             "</link><joint name=\"j" + std::to_string(i) +
             "\" type=\"fixed\"><parent link=\"a\"/><child link=\"l" + std::to_string(i) +
             "\"/></joint>";
  std::ofstream(dir_.file("pairs.urdf"))
      << "<robot name=\"r\"><link name=\"a\"/>" << links << "</robot>\n";
  const auto start = std::chrono::steady_clock::now();
  expectRefused({"a robot of more shape pairs than the bound",
                 {"robot", "{dir}/pairs.urdf", "--check"},
                 {"{dir}/pairs.urdf: with line 1: link 'l2' the robot has 30000 pairs of collision "
                  "shapes on different links, more than the " +
                  std::to_string(robot::kMaxCollisionShapePairs) + " a robot may have"}});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(3));
  // The robots shipped lie well within it.
  for (const std::string& urdf :
       {kData + "/robots/sda10f.urdf", kData + "/robots/rearrange_arm6/urdf/rearrange_arm6.urdf"})
    EXPECT_NO_THROW(robot::RobotModel::loadUrdf(urdf, {kData + "/robots"})) << urdf;
}

TEST_F(HostileInput, ARobotWhosePairsOfShapesHoldTooManyTrianglesIsRefusedFirst) {
  // Before: 92 meshes of about 5 200 triangles on each of two links (9 964 shape pairs, within
  // the pair bound) ran `robot --check` 18 s and `scene` past 60 s: a pair costs with its
  // triangles, which the pair count does not see.
  std::string strip;
  for (int i = 0; i <= 250; ++i)
    strip += "v " + std::to_string(i * 1e-4) + " 0 0\nv " + std::to_string(i * 1e-4) + " 0.01 0\n";
  for (int i = 0; i < 250; ++i) {
    const int a = 2 * i + 1;  // the strip's quad i: vertices a, a + 1, a + 2, a + 3
    strip += "f " + std::to_string(a) + " " + std::to_string(a + 2) + " " + std::to_string(a + 1) +
             "\nf " + std::to_string(a + 1) + " " + std::to_string(a + 2) + " " +
             std::to_string(a + 3) + "\n";
  }
  std::ofstream(dir_.file("strip.obj")) << strip;  // 500 triangles
  const std::string mesh =
      "<collision><geometry><mesh filename=\"strip.obj\"/></geometry></collision>";
  std::string links;
  for (int i = 0; i < 2; ++i)
    links += "<link name=\"l" + std::to_string(i) + "\">" + repeated(mesh, 100) +
             "</link><joint name=\"j" + std::to_string(i) +
             "\" type=\"fixed\"><parent link=\"a\"/><child link=\"l" + std::to_string(i) +
             "\"/></joint>";
  std::ofstream(dir_.file("heavy.urdf"))
      << "<robot name=\"r\"><link name=\"a\"/>" << links << "</robot>\n";
  // 10 000 pairs, at their bound; each mesh of l1 adds 100 x 500 + 50 000 triangles of pairs,
  // so the 31st takes them to 3 100 000.
  const auto start = std::chrono::steady_clock::now();
  expectRefused({"a robot whose shape pairs hold more triangles than the bound",
                 {"robot", "{dir}/heavy.urdf", "--check"},
                 {"{dir}/heavy.urdf: with a collision shape of link 'l1' (500 triangles) the "
                  "pairs of shapes on different links hold 3100000 triangles together",
                  "more than the " + std::to_string(robot::kMaxCollisionPairTriangles) +
                      " a robot may have"}});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(3));
}

TEST_F(HostileInput, ARobotsMeshesAreHeldToTheTriangleBoundOfAModel) {
  // Before: 30 links of 120 000-triangle meshes passed `robot --check` in 12.6 s (the scene's
  // triangle bound left robots out), and under that bound (1 000 000) a hand of 238 000
  // triangles took `scene` 25 s.
  std::string faces = "v 0 0 0\nv 0.01 0 0\nv 0 0.01 0\n";
  for (std::size_t i = 0; i < robot::kMaxRobotTriangles / 5 + 1; ++i) faces += "f 1 2 3\n";
  std::ofstream(dir_.file("part.obj")) << faces;
  std::string meshes;
  for (int i = 0; i < 5; ++i)
    meshes += "<link name=\"m" + std::to_string(i) +
              "\"><collision><geometry><mesh filename=\"part.obj\"/></geometry></collision></link>"
              "<joint name=\"j" + std::to_string(i) + "\" type=\"fixed\"><parent link=\"a\"/>"
              "<child link=\"m" + std::to_string(i) + "\"/></joint>";
  std::ofstream(dir_.file("meshes.urdf")) << "<robot name=\"r\"><link name=\"a\"/>" << meshes
                                          << "</robot>\n";
  expectRefused({"a robot of more mesh triangles than the bound",
                 {"robot", "{dir}/meshes.urdf", "--check"},
                 {"{dir}/meshes.urdf",
                  "collision mesh '{dir}/part.obj': with this mesh the robot's meshes hold "
                  "300005 triangles, more than the 300000 a robot may hold"}});
}

TEST_F(HostileInput, ARobotFileTheReadersWouldMisreadIsRefused) {
  // Before: a UTF-16 URDF was "nested more than 100 deep", and a mesh file name holding `&#0;`
  // loaded the file named by the text before it.
  const std::string urdf = readTextFile(kData + "/robots/sda10f.urdf");
  std::string utf16 = "\xFF\xFE";
  for (const char c : urdf) utf16 += std::string{c, '\0'};
  std::ofstream(dir_.file("utf16.urdf"), std::ios::binary) << utf16;
  expectRefused({"a URDF in UTF-16",
                 {"robot", "{dir}/utf16.urdf"},
                 {"{dir}/utf16.urdf: the text is UTF-16 (little-endian, with a byte-order mark); "
                  "a robot file is read as UTF-8: convert it (iconv -f UTF-16 -t UTF-8)"}});
  std::ofstream(dir_.file("utf16.dae"), std::ios::binary) << utf16;
  editScene("utf16_mesh_scene.json", [&](nlohmann::json& s) {
    s["static_obstacles"][1]["shape"]["file"] = dir_.file("utf16.dae");
  });
  expectRefused({"a COLLADA mesh in UTF-16",
                 {"scene", "{dir}/utf16_mesh_scene.json"},
                 {"{dir}/utf16_mesh_scene.json", "static_obstacles[1].shape.file",
                  "the text is UTF-16", "a mesh file is read as UTF-8"}});
  const std::string mesh = "<collision><geometry><mesh filename=\"bowl.obj&#0;x\"/></geometry>"
                           "</collision>";
  oneLinkUrdf(dir_, "nul_name.urdf", mesh);
  expectRefused({"a mesh file name holding a NUL",
                 {"robot", "{dir}/nul_name.urdf"},
                 {"{dir}/nul_name.urdf: a reference to the character NUL ('&#0;', line 1), which "
                  "XML forbids"}});
  // Before: TinyXML read `&#x100000000;` as NUL (its multiplier is 32 bits) and, in a text not
  // declared UTF-8, `&#256;` as (char)0: bowl.obj was loaded, exit 0.
  const auto named = [](const std::string& reference) {
    return "<collision><geometry><mesh filename=\"bowl.obj" + reference +
           "x\"/></geometry></collision>";
  };
  oneLinkUrdf(dir_, "wrapped.urdf", named("&#x100000000;"));
  expectRefused({"a reference beyond U+10FFFF",
                 {"robot", "{dir}/wrapped.urdf", "--check"},
                 {"{dir}/wrapped.urdf: a character reference beyond U+10FFFF ('&#x100000000;', "
                  "line 1), which names no character"}});
  oneLinkUrdf(dir_, "latin.urdf", named("&#256;"));
  expectRefused({"a reference above U+00FF without a declaration",
                 {"robot", "{dir}/latin.urdf"},
                 {"{dir}/latin.urdf: a reference to a character above U+00FF ('&#256;', line 1) "
                  "in a text not declared UTF-8"}});
  std::ofstream(dir_.file("iso.urdf"))
      << "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n<robot name=\"r\"><link name=\"a\">"
      << named("&#256;") << "</link></robot>\n";
  expectRefused({"a reference above U+00FF in ISO-8859-1",
                 {"robot", "{dir}/iso.urdf"},
                 {"{dir}/iso.urdf: a reference to a character above U+00FF ('&#256;', line 2)"}});
  const std::string srdf = arm6Scene(dir_, "srdf_wrapped", [](std::string& t) {
    replaceOnce(t, "<group name=\"arm\">", "<group name=\"arm&#x100000000;junk\">");
  });
  expectRefused({"an SRDF group name with a reference beyond U+10FFFF",
                 {"robot", srdf, "--check"},
                 {"rearrange_arm6.srdf: a character reference beyond U+10FFFF ('&#x100000000;'"}});
  // Before: read as UTF-8 (here by its declaration), a text ending in the first byte of a
  // four-byte sequence made TinyXML step past its end, a heap overflow the URDF fuzzer found.
  std::ofstream(dir_.file("truncated.urdf"), std::ios::binary)
      << "<?xml version=\"1.0\"?>\n<robot name=\"r\"><link name=\"a\" b='\xF0";
  expectRefused({"a URDF ending in a truncated UTF-8 sequence",
                 {"robot", "{dir}/truncated.urdf"},
                 {"{dir}/truncated.urdf: bytes that are not UTF-8 (line 2: '\\xf0'); a robot file "
                  "is read as UTF-8 unless its declaration names another encoding"}});
}

TEST_F(HostileInput, AMeshScaleIsHeldToOneRuleInScenesAndUrdfs) {
  // Before: a URDF took scale 1e-300 (a degenerate mesh) and -1, which the scene refused, and
  // its message for 0 named the attribute where the mesh goes.
  for (const auto& [scale, why] : std::vector<std::pair<std::string, std::string>>{
           {"1e-300 1 1", "scale factor x: 1e-300 is out of range [1e-06, 1e+06]"},
           {"1 0 1", "scale factor y: 0 is out of range"},
           {"1 1 -1", "scale factor z: -1 is out of range"},
           // Before: taken, the base's mesh shrunk to micrometres.
           {"1e-6 1e-6 1e-6",
            "the mesh, scale applied, spans 1.5000000596046446e-07 m at most, "
            "less than the 0.0001 m a shape must span"}}) {
    oneLinkUrdf(dir_, "scaled.urdf",
                "<collision><geometry><mesh filename=\"bowl.obj\" scale=\"" + scale +
                    "\"/></geometry></collision>");
    expectRefused({"a URDF mesh scale of " + scale,
                   {"robot", "{dir}/scaled.urdf"},
                   {"{dir}/scaled.urdf: link 'a' collision mesh '{dir}/bowl.obj': " + why}});
  }
  editScene("tiny_scale_scene.json", [&](nlohmann::json& s) {
    s["static_obstacles"][1]["shape"]["scale"] = {1e-300, 1, 1};
  });
  expectRefused({"a scene mesh scale of 1e-300",
                 {"scene", "{dir}/tiny_scale_scene.json"},
                 {"{dir}/tiny_scale_scene.json", "static_obstacles[1].shape.scale: scale factor x: "
                                                 "1e-300 is out of range [1e-06, 1e+06]"}});
}

TEST_F(HostileInput, APackageXmlThatNamesNoPackageIsNamedWithWhy) {
  // Before: a package.xml over 1 MB or of broken XML was skipped without a word, and the error
  // said no package.xml names the package.
  const std::string scene = arm6Scene(dir_, "pkg", [](std::string&) {});
  const std::string manifest = dir_.file("pkg/package.xml");
  const std::string text = readTextFile(manifest);
  std::ofstream(manifest) << text.substr(0, text.find("</package>"));
  expectRefused({"a package.xml of broken XML",
                 {"robot", scene},
                 {"package 'rearrange_arm6_description' not found",
                  "skipped as naming no package: " + manifest + " (line "}});
  std::string huge = text;
  huge.insert(huge.find("</description>"), std::string(1000000, 'x'));
  std::ofstream(manifest) << huge;
  expectRefused({"a package.xml over the bound",
                 {"robot", scene},
                 {"skipped as naming no package: " + manifest + " (" +
                  std::to_string(huge.size()) +
                  " bytes, more than the 1000000 a package.xml may have)"}});
}

TEST_F(HostileInput, APackageSearchThatWasCutOffSaysSo) {
  // Before: past 200 000 entries the search stopped without a word, and the package, in a
  // directory never reached, was "not found: no package.xml names it".
  const std::string scene = arm6Scene(dir_, "pkg", [](std::string&) {});
  fs::create_directory(dir_.file("junk"));
  for (int i = 0; i <= 200000; ++i) std::ofstream(dir_.file("junk/" + std::to_string(i)));
  nlohmann::json s = nlohmann::json::parse(readTextFile(scene));
  s["robot"]["package_paths"] = {dir_.file("junk"), dir_.file("pkg")};
  std::ofstream(dir_.file("cut.json")) << s.dump(1);
  expectRefused({"a package search cut off",
                 {"robot", "{dir}/cut.json"},
                 {"package 'rearrange_arm6_description' not found",
                  "the search was cut off after 200000 entries (the most it reads), in "
                  "{dir}/junk, so what lies beyond was not searched"}});
}

TEST_F(HostileInput, ACacheDirectoryThatTakesNoFileIsRefusedByRoadmapFirst) {
  // Before: a link to /proc/self/fd (access() grants root writing; it takes no file) was found
  // once the roadmap was built, "No such file or directory".
  fs::create_directory_symlink("/proc/self/fd", dir_.file("procfd"));
  expectRefused({"roadmap into a folder that takes no file",
                 {"roadmap", kData + "/scenes/tabletop.json", "--cache-dir", "{dir}/procfd"},
                 {"{dir}/procfd: cannot use the directory: no file can be created in "
                  "'{dir}/procfd' (its file system takes none: No such file or directory)"}});
}

TEST_F(HostileInput, APlanFingerprintIsReadInEitherCase) {
  // Before: "FB3F..." was "the plan is for another problem", the problem's being "fb3f...".
  std::string plan = readTextFile(dir_.file("plan.json"));
  const std::string fingerprint = "160da37fd7c16171";
  plan.replace(plan.find(fingerprint), fingerprint.size(), "160DA37FD7C16171");
  std::ofstream(dir_.file("upper.plan.json")) << plan;
  const CliRun r = runCli({"validate", kProblem, dir_.file("upper.plan.json")});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(contains(r.err, "another problem")) << r.err;
  // A fingerprint of another problem is quoted: " 160d..." printed as "is  160d...", which looked
  // like the problem's.
  plan = readTextFile(dir_.file("plan.json"));
  plan.replace(plan.find(fingerprint), fingerprint.size(), " " + fingerprint);
  std::ofstream(dir_.file("space.plan.json")) << plan;
  expectRefused({"a plan whose fingerprint has a blank first",
                 {"validate", kProblem, "{dir}/space.plan.json"},
                 {"the plan is for another problem: its fingerprint is ' " + fingerprint +
                  "' (problem '", "the problem's is '" + fingerprint + "'"}});
}

TEST_F(HostileInput, EverySrdfErrorNamesItsElementAndLine) {
  // Before: a joint listed beside the chain that is off it, a mimic or fixed, and a home state
  // without a value of a group joint, named the SRDF alone; an enable_collisions of an unknown
  // link was taken without a word.
  const std::string offChain = arm6Scene(dir_, "off_chain", [](std::string& t) {
    replaceOnce(t, "<chain base_link=\"base_link\" tip_link=\"flange\"/>",
                "<chain base_link=\"base_link\" tip_link=\"flange\"/><joint name=\"joint_1\"/>"
                "<joint name=\"finger_right_joint\"/>");
  });
  expectRefused({"a listed joint off the chain",
                 {"robot", offChain},
                 {"rearrange_arm6.srdf: line 7: <group name=\"arm\"> finger_right_joint"}});
  const std::string noValue = arm6Scene(dir_, "no_value", [](std::string& t) {
    replaceOnce(t, "    <joint name=\"joint_6\" value=\"0\"/>\n", "");
  });
  expectRefused({"a home state without a group joint's value",
                 {"robot", noValue},
                 {"rearrange_arm6.srdf: line 19: <group_state name=\"ready\"> home has no value "
                  "for group joint 'joint_6'"}});
  const std::string enabled = arm6Scene(dir_, "enabled", [](std::string& t) {
    replaceOnce(t, "</robot>", "<enable_collisions link1=\"hand\" link2=\"hnad\"/>\n</robot>");
  });
  expectRefused({"an enable_collisions of an unknown link",
                 {"robot", enabled},
                 {"<enable_collisions> names link 'hnad', which robot"}});
  // A mimic joint's value its master's does not give named the planning group (line 7), not the
  // state that sets it.
  const std::string mimicOpen = arm6Scene(dir_, "mimic_open", [](std::string& t) {
    replaceOnce(t, "<joint name=\"finger_left_joint\" value=\"0.045\"/>",
                "<joint name=\"finger_left_joint\" value=\"0.045\"/>"
                "<joint name=\"finger_right_joint\" value=\"0.0\"/>");
  });
  expectRefused({"a mimic joint's value in a state that its master's contradicts",
                 {"robot", mimicOpen},
                 {"rearrange_arm6.srdf: line 35: <group_state name=\"open\"> finger_right_joint: "
                  "mimic joint's value 0 is not the one joint 'finger_left_joint' gives it"}});
  // A virtual joint of a link other than the root was taken (MoveIt skips it).
  const std::string notRoot = arm6Scene(dir_, "vj_child", [](std::string& t) {
    replaceOnce(t, "child_link=\"base_link\"", "child_link=\"hand\"");
  });
  expectRefused({"a virtual joint whose child is not the root",
                 {"robot", notRoot, "--check"},
                 {"rearrange_arm6.srdf: line 6: <virtual_joint> names child link 'hand', which is "
                  "not the root link 'base_link'"}});
  // SRDF numbers are read as written, as the command line's are: `1e-320` was taken.
  const std::string underflow = arm6Scene(dir_, "underflow", [](std::string& t) {
    replaceOnce(t, "<joint name=\"joint_4\" value=\"0\"/>",
                "<joint name=\"joint_4\" value=\"1e-320\"/>");
  });
  expectRefused({"an SRDF value that underflows",
                 {"robot", underflow, "--check"},
                 {"rearrange_arm6.srdf: line 23: <joint> attribute 'value' is out of range: "
                  "'1e-320' is not 0 and below the smallest normal double"}});
}

TEST_F(HostileInput, RobotReadsTheScenesJointLimits) {
  // Before: `robot SCENE --check` exited 0 on a joint_limits.yaml that every other command
  // refused the scene for.
  const std::string scene = arm6Scene(dir_, "bad_limits", [](std::string&) {});
  std::ofstream(dir_.file("bad_limits/config/joint_limits.yaml"))
      << "joint_limits:\n  joint_1: {has_velocity_limits: true, max_velocity: -1}\n";
  for (const bool check : {false, true}) {
    std::vector<std::string> args = {"robot", scene};
    if (check) args.push_back("--check");
    expectRefused(
        {"a scene's bad joint limits in robot",
         args,
         {scene + ": its robot's joint limits: ", "joint_1.max_velocity: must be positive"}});
  }
}

TEST_F(HostileInput, AVeryLongNameIsQuotedInPart) {
  // Before: a 2 MB SRDF group name and a 2 MB subgroup name were echoed whole: 6 MB of stderr.
  const std::string scene = arm6Scene(dir_, "long_names", [](std::string& t) {
    replaceOnce(t, "</robot>",
                "<group name=\"" + std::string(2'000'000, 'x') + "\"><group name=\"" +
                    std::string(2'000'000, 'y') + "\"/></group>\n</robot>");
  });
  const CliRun r = runCli({"robot", scene});
  EXPECT_EQ(r.exitCode, 2) << r.err.substr(0, 2000);
  EXPECT_LT(r.err.size(), 4000u) << r.err.substr(0, 2000);
  EXPECT_TRUE(contains(r.err, "\u2026(2000008 bytes)\u2026")) << r.err.substr(0, 2000);
  EXPECT_TRUE(contains(r.err, "which the file does not define")) << r.err.substr(0, 2000);
}

TEST_F(HostileInput, AnSrdfWrittenFromASceneEndsItsChainAtAUrdfLink) {
  // Before: `robot SCENE --write-srdf` wrote tip_link="tcp", the scene's TCP frame, which the
  // URDF does not have: MoveIt, and a scene without that TCP, refused the file.
  fs::create_directory(dir_.file("w"));  // no joint_limits.yaml beside it
  const CliRun r =
      runCli({"robot", dir_.scene("arm6-tabletop"), "--write-srdf", dir_.file("w/w.srdf")});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string srdf = readTextFile(dir_.file("w/w.srdf"));
  EXPECT_TRUE(contains(srdf, "tip_link=\"flange\"")) << srdf;
  EXPECT_FALSE(contains(srdf, "\"tcp\"")) << srdf;
  nlohmann::json scene = nlohmann::json::parse(readTextFile(dir_.scene("arm6-tabletop")));
  scene["robot"]["srdf"] = dir_.file("w/w.srdf");
  scene["robot"].erase("tcp");
  scene["robot"].erase("states");  // the file holds the planning group and its fixed joints
  scene["robot"]["home"] = "home";
  std::ofstream(dir_.file("w_scene.json")) << scene.dump(1);
  const CliRun again = runCli({"robot", dir_.file("w_scene.json")});
  EXPECT_EQ(again.exitCode, 0) << again.err;
}

TEST_F(HostileInput, APackageNameIsResolvedOnlyWhenItIsUnambiguous) {
  // Before: two package.xml naming one package below one search directory were resolved by
  // directory order without a word, and package://NAME took a folder NAME whose package.xml
  // names another package.
  fs::create_directories(dir_.file("two"));
  const std::string scene = arm6Scene(dir_, "two/arm6", [](std::string&) {});
  fs::copy(dir_.file("two/arm6"), dir_.file("two/arm6w"), fs::copy_options::recursive);
  nlohmann::json both = nlohmann::json::parse(readTextFile(scene));
  both["robot"]["package_paths"] = {dir_.file("two")};
  std::ofstream(dir_.file("both.json")) << both.dump(1);
  expectRefused({"two packages of one name",
                 {"robot", "{dir}/both.json"},
                 {"package 'rearrange_arm6_description' is named by two package.xml files below "
                  "one search directory"}});
  const std::string urdf = dir_.file("two/arm6/urdf/rearrange_arm6.urdf");
  std::string text = readTextFile(urdf);
  for (std::size_t at;
       (at = text.find("package://rearrange_arm6_description/")) != std::string::npos;)
    text.replace(at, 37, "package://arm6/");
  std::ofstream(urdf) << text;
  nlohmann::json byFolder = nlohmann::json::parse(readTextFile(scene));
  byFolder["robot"]["package_paths"] = {dir_.file("two")};
  std::ofstream(dir_.file("by_folder.json")) << byFolder.dump(1);
  expectRefused({"a folder named like the package that holds another package",
                 {"robot", "{dir}/by_folder.json"},
                 {"package 'arm6' not found"}});
}

TEST_F(HostileInput, BenchMergeRefusesARunThatContradictsItself) {
  // Before: each was merged, exit 0, and the summary's means were wrong (26.0 first moves of a
  // 2-move plan, a mean time of 2000 s in a 10 s protocol at 100 % success).
  const std::vector<std::pair<nlohmann::json, std::string>> contradictions = {
      {{{"first_moves", 1}, {"moves", 2}},
       "first_moves 1 is fewer than the improved plan's moves 2"},
      {{{"first_seconds", 99}, {"seconds", 0.05}}, "first_seconds 99 is after the run's end"},
      {{{"seconds", 4000}, {"overrun", 0}}, "overrun 0 is not seconds - time_limit (3990)"},
      {{{"primitive_seconds", 5}, {"seconds", 1}}, "primitive_seconds 5 is more than"},
      {{{"plan_digest", ""}}, "a solved run has an empty plan_digest"},
      {{{"invalid_reason", "collides"}}, "a valid run has an invalid_reason"},
      {{{"plan_digest", std::string(1000, 'a')}}, "plan_digest has 1000 digits; the runner writes 16"},
      {{{"moves", 0}, {"first_moves", 0}, {"moves_reference", 2}},
       "a solved run of 0 moves, though moves_reference 2 says objects are away from their goals"},
      {{{"colour", "red"}}, "'colour' is not a field"}};
  for (std::size_t i = 0; i < contradictions.size(); ++i) {
    const std::string folder =
        runsFolder("self" + std::to_string(i), {planarRun()}, someProtocol());
    nlohmann::json runs = nlohmann::json::parse(readTextFile(folder + "/runs.json"));
    runs["runs"][0].update(contradictions[i].first);
    std::ofstream(folder + "/runs.json") << runs.dump(1);
    const std::string& why = contradictions[i].second;
    expectRefused({"a run that contradicts itself",
                   {"bench", "merge", folder, "--out", "{dir}/m"},
                   {folder + "/runs.json", "runs[0]: " + why}});
  }
  const std::string unimproved = runsFolder("unimproved", {planarRun()}, someProtocol());
  nlohmann::json longer = nlohmann::json::parse(readTextFile(unimproved + "/runs.json"));
  longer["runs"][0]["first_moves"] = 50;
  std::ofstream(unimproved + "/runs.json") << longer.dump(1);
  expectRefused({"a first plan longer than the plan without improvement",
                 {"bench", "merge", unimproved, "--out", "{dir}/m"},
                 {"runs[0].first_moves: 50 is not the plan's 2 moves, and its protocol improves "
                  "no plan"}});
  const std::string extra = runsFolder("extra", {planarRun()}, someProtocol());
  nlohmann::json runs = nlohmann::json::parse(readTextFile(extra + "/runs.json"));
  runs["note"] = "x";
  std::ofstream(extra + "/runs.json") << runs.dump(1);
  expectRefused({"an unknown top-level field",
                 {"bench", "merge", extra, "--out", "{dir}/m"},
                 {"'note' is not a field (fields: protocols, runs)"}});
  expectRefused({"no runs at all",
                 {"bench", "merge", runsFolder("none", {}, someProtocol()), "--out", "{dir}/m"},
                 {"hold no run"}});
}

TEST_F(HostileInput, AMergeFolderBehindAMissingFolderAndDotDotIsRefused) {
  // Before: `--out nothere/../o` was taken lexically as ./o, which the kernel never names while
  // nothere is missing.
  const std::string runs = runsFolder("runs", {planarRun()}, someProtocol());
  expectRefused({"--out behind a missing folder and ..",
                 {"bench", "merge", runs, "--no-plots", "--out", "{dir}/nothere/../o"},
                 {"'{dir}/nothere' does not exist, so the '..' after it names no folder"}});
}

}  // namespace
}  // namespace rearrange::testing
