// The bad-input matrix of the CLI (docs/architecture.md, "Bad input"): each broken file or option
// given to `rearrange solve`, `validate`, `scene`, `roadmap` or `robot` exits 2 with a message on
// stderr naming the file (or option) at fault and the problem, prints no result line, and leaves no
// file in the output directory. Inputs are written into a scratch directory by each test.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "rearrange/core/file_io.hpp"
#include "support/arm_test_scene.hpp"
#include "support/cli_run.hpp"

namespace rearrange::testing {
namespace {

namespace fs = std::filesystem;

const std::string kData = REARRANGE_DATA_DIR;

/// One object of the tabletop scene that rests on the table at both ends (its start and goal
/// are overridden by the tests that break them).
nlohmann::json tabletopObject(const std::string& name, double x, double y) {
  return {{"name", name},
          {"type", "cylinder"},
          {"start", {{"x", x}, {"y", y}}},
          {"goal", {{"x", x + 0.05}, {"y", y + 0.10}}}};
}

class BadInput : public ::testing::Test {
 protected:
  /// Writes `text` to a file of the scratch directory and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = dir_.file(name);
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  /// A problem file on `scene` (default: the tabletop) with these objects.
  std::string problem(const std::string& name, const std::vector<nlohmann::json>& objects,
                      const std::string& scene = kData + "/scenes/tabletop.json") const {
    nlohmann::json document = {{"scene", scene}};
    document["objects"] = objects;
    return write(name, document.dump(1));
  }
  /// `rearrange solve PROBLEM` with a plan output in the (empty) output directory.
  CliRun solve(const std::string& problem, const std::string& method = "fmrs") const {
    return runCli("solve " + problem + " --method " + method + " --time-limit 30 --cache-dir " +
                  sharedCliCacheDir() + " --vertices 300 --out " + outDir() + "/plan.json");
  }
  std::string outDir() const {
    fs::create_directories(dir_.path() / "out");
    return dir_.file("out");
  }
  /// The tabletop scene copied here (absolute references), with `edit` applied to its JSON.
  std::string editedTabletop(const std::string& name,
                             const std::function<void(nlohmann::json&)>& edit) const {
    nlohmann::json scene = nlohmann::json::parse(readTextFile(dir_.scene("tabletop")));
    edit(scene);
    return write(name, scene.dump(1));
  }

  /// The run exited 2 (bad input), named every one of `parts` on stderr, printed no result and
  /// wrote nothing.
  void expectRejected(const CliRun& r, const std::vector<std::string>& parts) const {
    EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
    for (const std::string& part : parts)
      EXPECT_NE(r.err.find(part), std::string::npos) << "stderr does not name '" << part << "':\n"
                                                     << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    if (fs::exists(dir_.path() / "out"))
      for (const auto& entry : fs::directory_iterator(dir_.path() / "out"))
        ADD_FAILURE() << "left behind: " << entry.path();
  }

  ArmTestDir dir_;
};

TEST_F(BadInput, MissingFiles) {
  const std::string missing = dir_.file("no_such_file.json");
  expectRejected(solve(missing), {missing, "does not exist"});
  expectRejected(runCli("validate " + kData + "/problems/grid_tabletop_4.json " + missing),
                 {missing, "does not exist"});
  expectRejected(runCli("scene " + missing), {missing, "does not exist"});
  expectRejected(runCli("roadmap " + missing + " --cache-dir " + outDir()),
                 {missing, "does not exist"});
  expectRejected(runCli("robot " + dir_.file("no_such_robot.urdf")),
                 {dir_.file("no_such_robot.urdf"), "does not exist"});
  // A problem whose scene is missing names both.
  const std::string orphan =
      problem("orphan.json", {tabletopObject("c0", 0.6, 0.1)}, dir_.file("no_such_scene.json"));
  expectRejected(solve(orphan), {dir_.file("no_such_scene.json"), orphan, "does not exist"});
}

TEST_F(BadInput, EmptyFiles) {
  const std::string empty = write("empty.json", "");
  expectRejected(solve(empty), {empty, "empty"});
  expectRejected(runCli("validate " + kData + "/problems/grid_tabletop_4.json " + empty),
                 {empty, "empty"});
  expectRejected(runCli("scene " + empty), {empty, "empty"});
  const std::string emptyUrdf = write("empty.urdf", "");
  expectRejected(runCli("robot " + emptyUrdf), {emptyUrdf, "empty"});
}

TEST_F(BadInput, MalformedJson) {
  const std::string truncated =
      write("truncated.json", "{\"scene\": \"" + kData + "/scenes/tabletop.json\", \"objects\": [");
  expectRejected(solve(truncated),
                 {truncated, "line 1", "syntax error", "unexpected end of input"});
  const std::string scene = write("scene.json", "{\"name\": ");
  expectRejected(runCli("scene " + scene), {scene, "syntax error"});
  expectRejected(runCli("roadmap " + scene + " --cache-dir " + outDir()), {scene, "syntax error"});
  const std::string plan = write("plan.json", "{\"format\": \"rearrange-plan\",, }");
  expectRejected(runCli("validate " + kData + "/problems/grid_tabletop_4.json " + plan),
                 {plan, "line 1 column 29", "syntax error"});
}

TEST_F(BadInput, WrongTypes) {
  nlohmann::json object = tabletopObject("c0", 0.6, 0.1);
  object["start"]["x"] = "0.6";
  const std::string text = problem("string_x.json", {object});
  expectRejected(solve(text), {text, "objects[0].start.x", "number"});
  nlohmann::json objectsNotAList = {{"scene", kData + "/scenes/tabletop.json"}};
  objectsNotAList["objects"]["c0"] = tabletopObject("c0", 0.6, 0.1);
  const std::string notAList = write("objects_object.json", objectsNotAList.dump(1));
  expectRejected(solve(notAList), {notAList, "objects", "array"});
  const std::string plan = write(
      "plan.json",
      R"({"format": "rearrange-plan", "version": 1, "problem": {"fingerprint": "x"}, "moves": [{}]})");
  expectRejected(runCli("validate " + kData + "/problems/grid_tabletop_4.json " + plan),
                 {plan, "moves[0]"});
}

TEST_F(BadInput, UnknownObjectType) {
  nlohmann::json object = tabletopObject("c0", 0.6, 0.1);
  object["type"] = "teapot";
  const std::string path = problem("teapot.json", {object});
  expectRejected(solve(path),
                 {path, "objects[0].type", "unknown object type 'teapot'", "cylinder"});
}

TEST_F(BadInput, UnknownMethod) {
  // Refused before the environment is built.
  expectRejected(solve(kData + "/problems/grid_tabletop_4.json", "astar"),
                 {"--method", "'astar'", "birrt-fmrs"});
}

TEST_F(BadInput, UnknownMcrStrategy) {
  // Refused before the environment is built.
  expectRejected(runCli("solve " + kData +
                        "/problems/grid_tabletop_4.json --method fmrs --mcr "
                        "fastest --out " +
                        outDir() + "/plan.json"),
                 {"--mcr", "'fastest'", "greedy or exact"});
}

TEST_F(BadInput, NonFinitePoses) {
  // JSON has no NaN; a file that writes one anyway is named with the field's line.
  const std::string nan = write(
      "nan.json", "{\"scene\": \"" + kData +
                      "/scenes/tabletop.json\", \"objects\": [{\"name\": \"c0\", \"type\": "
                      "\"cylinder\",\n \"start\": {\"x\": NaN, \"y\": 0.1}, \"goal\": {\"x\": "
                      "0.65, \"y\": 0.2}}]}");
  expectRejected(solve(nan), {nan, "line 2", "NaN is not a number", "finite"});
  // 1e999 overflows a double.
  const std::string inf =
      write("inf.json", "{\"scene\": \"" + kData +
                            "/scenes/tabletop.json\", \"objects\": [{\"name\": \"c0\", \"type\": "
                            "\"cylinder\", \"start\": {\"x\": 0.6, \"y\": 0.1}, \"goal\": {\"x\": "
                            "0.65, \"y\": -1e999}}]}");
  expectRejected(solve(inf), {inf, "-1e999", "finite"});
}

TEST_F(BadInput, OverlappingStartObjects) {
  const std::string path =
      problem("overlap.json", {tabletopObject("c0", 0.6, 0.1), tabletopObject("c1", 0.62, 0.1)});
  expectRejected(solve(path), {path, "objects[0].start and objects[1].start", "overlap"});
  // Standing in the bowl on the table.
  nlohmann::json inTheBowl = tabletopObject("c0", 0.70, 0.68);
  inTheBowl["goal"] = {{"x", 0.65}, {"y", 0.2}};
  const std::string inBowl = problem("in_bowl.json", {inTheBowl});
  expectRejected(solve(inBowl), {inBowl, "objects[0].start", "touches static obstacle 'bowl'"});
}

TEST_F(BadInput, GoalOffEverySurface) {
  nlohmann::json object = tabletopObject("c0", 0.6, 0.1);
  object["goal"] = {{"x", 2.0}, {"y", 0.1}, {"z", 0.8}};
  const std::string path = problem("off_surface.json", {object});
  expectRejected(solve(path), {path, "objects[0].goal", "rests on no support surface"});
  // Without z, the height is looked up: no surface lies under the point.
  object["goal"].erase("z");
  const std::string noHeight = problem("off_surface_xy.json", {object});
  expectRejected(solve(noHeight), {noHeight, "objects[0].goal", "no support surface lies under"});
}

TEST_F(BadInput, UnreachablePose) {
  // The back right corner of the shelf bin, against the wall: no grasp reaches it.
  const nlohmann::json object = {{"name", "lost"},
                                 {"type", "cylinder"},
                                 {"start", {{"x", 0.835}, {"y", 0.025}}},
                                 {"goal", {{"x", 0.71}, {"y", 0.30}}}};
  const std::string path = problem("unreachable.json", {object}, kData + "/scenes/shelf-deep.json");
  expectRejected(solve(path),
                 {path, "objects[0].start ('lost')", "no grasp", "collision-free IK solution"});
}

TEST_F(BadInput, MissingMesh) {
  const std::string scene = editedTabletop("no_mesh_scene.json", [](nlohmann::json& s) {
    s["static_obstacles"][1]["shape"]["file"] = "no_such_bowl.obj";
  });
  expectRejected(runCli("scene " + scene), {scene, "static_obstacles[1]", "no_such_bowl.obj"});
  const std::string path = problem("no_mesh.json", {tabletopObject("c0", 0.6, 0.1)}, scene);
  expectRejected(solve(path), {scene, "no_such_bowl.obj"});
}

TEST_F(BadInput, UrdfWithABrokenJointChain) {
  // The elbow joint hangs from a link the file does not have.
  const std::string urdf = write(
      "broken.urdf",
      std::regex_replace(readTextFile(kData + "/robots/sda10f.urdf"),
                         std::regex("(<joint name=\"arm_left_joint_4_u\"[^>]*>\\s*<parent link=)"
                                    "\"arm_left_link_3_e\""),
                         "$1\"arm_left_link_missing\""));
  ASSERT_NE(readTextFile(urdf).find("arm_left_link_missing"), std::string::npos);
  expectRejected(runCli("robot " + urdf), {urdf, "arm_left_link_missing"});

  nlohmann::json planning =
      nlohmann::json::parse(readTextFile(kData + "/robots/sda10f.planning.json"));
  planning["urdf"] = urdf;
  const std::string planningFile = write("broken.planning.json", planning.dump(1));
  const std::string scene = editedTabletop("broken_robot_scene.json", [&](nlohmann::json& s) {
    s["robot"]["urdf"] = urdf;
    s["robot"]["planning"] = planningFile;
  });
  expectRejected(runCli("scene " + scene), {urdf, "arm_left_link_missing"});
  const std::string path = problem("broken_robot.json", {tabletopObject("c0", 0.6, 0.1)}, scene);
  expectRejected(solve(path), {urdf, "arm_left_link_missing"});
}

TEST_F(BadInput, PlanForAnotherProblem) {
  const std::string plan = write(
      "other.plan.json",
      R"({"format": "rearrange-plan", "version": 1, "problem": {"file": "other.json", "fingerprint": "0123456789abcdef"}, "moves": []})");
  expectRejected(runCli("validate " + kData + "/problems/grid_tabletop_4.json " + plan),
                 {plan, "another problem"});
}

TEST_F(BadInput, PlanOutputIntoAMissingDirectory) {
  // Refused before the environment is built, not after minutes of solving.
  const std::string out = dir_.file("no_such_dir") + "/plan.json";
  const CliRun r = runCli("solve " + kData + "/problems/grid_tabletop_4.json --method fmrs --out " +
                          out + " --cache-dir " + dir_.file("cache"));
  expectRejected(r, {out, "does not exist"});
  EXPECT_FALSE(fs::exists(dir_.file("cache"))) << "an environment was built";
}

}  // namespace
}  // namespace rearrange::testing
