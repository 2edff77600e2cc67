// The repository's second robot, data/robots/rearrange_arm6 (a 6-joint arm with a parallel
// gripper, packaged as a MoveIt configuration), through the CLI as a user's robot goes: its scene
// names the URDF, the SRDF, the group, the home state, the gripper's state and the TCP, and
// `robot`, `scene`, `solve`, `validate`, `view` and `export` work on it. Bad choices in the
// scene's robot are refused naming the scene and the problem (exit 2).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "rearrange/core/file_io.hpp"
#include "support/arm_test_scene.hpp"
#include "support/cli_run.hpp"

namespace rearrange {
namespace {

using testing::CliRun;
using testing::lastJsonLine;
using testing::runCli;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The arm6 scene copied into `dir` (paths absolute, a sparse pool), with `edit` applied to its
/// text, and a problem of three cans for it: the swap of data/problems/arm6_tabletop_swap.json.
struct Arm6Files {
  std::string scene, problem;
};
Arm6Files arm6Files(const testing::ArmTestDir& dir,
                    const std::function<std::string(std::string)>& edit = nullptr) {
  Arm6Files files;
  files.scene = dir.scene("arm6-tabletop", 0.05, 0);
  if (edit) writeFileAtomically(files.scene, edit(readTextFile(files.scene)));
  nlohmann::json problem = nlohmann::json::parse(
      readTextFile(std::string(REARRANGE_DATA_DIR) + "/problems/arm6_tabletop_swap.json"));
  problem["scene"] = files.scene;
  files.problem = dir.file("swap.json");
  writeFileAtomically(files.problem, problem.dump(2));
  return files;
}

/// x y z qx qy qz qw of `robot SCENE --fk LINK`.
std::vector<double> fk(const std::string& scene, const std::string& link) {
  const CliRun r = runCli("robot " + scene + " --fk " + link);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  std::istringstream in(r.out);
  std::string name;
  in >> name;
  std::vector<double> pose(7);
  for (double& v : pose) in >> v;
  return pose;
}

TEST(OwnRobot, TheSceneNamesTheMoveItConfigurationAndTheTcp) {
  const testing::ArmTestDir dir;
  const Arm6Files files = arm6Files(dir);
  const CliRun r = runCli("robot " + files.scene);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // package:// URIs found by the package.xml's name (the folder is called otherwise).
  EXPECT_TRUE(contains(r.out, "rearrange_arm6/meshes/hand.obj")) << r.out;
  EXPECT_TRUE(contains(r.out, "planning chain base_link -> tcp: 6 joints")) << r.out;
  EXPECT_TRUE(contains(r.out, "home: 0 -0.6 2.2 0 0.9 0")) << r.out;  // the "ready" state
  EXPECT_TRUE(contains(r.out, "allowed collision pairs: 28")) << r.out;
  // The TCP is 0.125 m along the flange's z axis, and the gripper is open (the scene's state).
  const std::vector<double> flange = fk(files.scene, "flange"), tcp = fk(files.scene, "tcp");
  const Eigen::Quaterniond q(flange[6], flange[3], flange[4], flange[5]);
  const Eigen::Vector3d offset = q.inverse() * (Eigen::Vector3d(tcp[0], tcp[1], tcp[2]) -
                                                Eigen::Vector3d(flange[0], flange[1], flange[2]));
  EXPECT_TRUE(offset.isApprox(Eigen::Vector3d(0, 0, 0.125), 1e-8)) << offset.transpose();
  const std::vector<double> hand = fk(files.scene, "hand"),
                            finger = fk(files.scene, "finger_right");
  const Eigen::Quaterniond qh(hand[6], hand[3], hand[4], hand[5]);
  const Eigen::Vector3d inHand = qh.inverse() * (Eigen::Vector3d(finger[0], finger[1], finger[2]) -
                                                 Eigen::Vector3d(hand[0], hand[1], hand[2]));
  EXPECT_NEAR(inHand.y(), -0.045, 1e-8);  // the mimic finger follows the open state
}

TEST(OwnRobot, SolveValidateViewAndExport) {
  const testing::ArmTestDir dir;
  const Arm6Files files = arm6Files(dir);
  const std::string plan = dir.file("swap.plan.json");
  const CliRun solved =
      runCli("solve " + files.problem + " --method birrt-fmrs --seed 1 --time-limit 120" +
             " --cache-dir " + testing::sharedCliCacheDir() + " --vertices 300 --out " + plan);
  ASSERT_EQ(solved.exitCode, 0) << solved.err;
  const nlohmann::json line = lastJsonLine(solved.out);
  EXPECT_TRUE(line.at("solved").get<bool>());
  EXPECT_TRUE(line.at("valid").get<bool>());
  // Three objects, a swap among them: at least one object moves twice.
  EXPECT_GE(line.at("moves").get<int>(), 4);

  const CliRun validated = runCli("validate " + files.problem + " " + plan);
  ASSERT_EQ(validated.exitCode, 0) << validated.err;
  EXPECT_TRUE(lastJsonLine(validated.out).at("valid").get<bool>());

  const CliRun viewed =
      runCli("view " + files.problem + " " + plan + " --out " + dir.file("p.html"));
  ASSERT_EQ(viewed.exitCode, 0) << viewed.err;
  EXPECT_TRUE(contains(readTextFile(dir.file("p.html")), "finger_left")) << "the gripper is drawn";

  const CliRun exported =
      runCli("export " + files.problem + " " + plan + " --out " + dir.file("t.json"));
  ASSERT_EQ(exported.exitCode, 0) << exported.err;
  const nlohmann::json trajectory = nlohmann::json::parse(readTextFile(dir.file("t.json")));
  EXPECT_EQ(trajectory.at("tcp_link"), "tcp");
  EXPECT_EQ(trajectory.at("joint_names").size(), 7u);  // six arm joints and the finger master
  // config/joint_limits.yaml, beside the SRDF as MoveIt keeps it, gives the accelerations.
  EXPECT_EQ(trajectory.at("acceleration_limits").at(0).get<double>(), 4.0);
  EXPECT_EQ(trajectory.at("acceleration_limits").at(2).get<double>(), 5.0);
}

TEST(OwnRobot, CheckListsWhatIsLeftToFixWithTheLineToAdd) {
  const testing::ArmTestDir dir;
  const std::string data = REARRANGE_DATA_DIR;
  const std::string robots = data + "/robots/rearrange_arm6/";
  const CliRun clean = runCli("robot " + arm6Files(dir).scene + " --check");
  ASSERT_EQ(clean.exitCode, 0) << clean.out << clean.err;
  EXPECT_EQ(lastJsonLine(clean.out).at("problems"), 0);
  EXPECT_EQ(lastJsonLine(clean.out).at("suggestions"), 0);

  // Copies of the URDF and SRDF beside the scene, edited; the meshes stay in the package.
  auto copy = [&](const std::string& from, const std::string& to, const std::regex& cut) {
    writeFileAtomically(dir.file(to), std::regex_replace(readTextFile(robots + from), cut, ""));
    return dir.file(to);
  };
  const std::string bareSrdf =
      copy("config/rearrange_arm6.srdf", "bare.srdf", std::regex("  <disable_collisions[^\n]*\n"));
  const std::string bareUrdf =
      copy("urdf/rearrange_arm6.urdf", "bare.urdf",
           std::regex("<collision><geometry><mesh filename=\"[^\"]*upper_arm.obj\"/></geometry>"
                      "</collision>"));
  struct Row {
    const char* what;
    int exitCode;  // 1 for a problem, 0 for suggestions only
    std::function<std::string(std::string)> edit;
    std::vector<std::string> output;
  };
  const std::vector<Row> rows = {
      {"no allowed pairs",
       0,
       [&](std::string t) {
         return std::regex_replace(t, std::regex("\"[^\"]*rearrange_arm6.srdf\""),
                                   "\"" + bareSrdf + "\"");
       },
       {"check: links 'finger_left' and 'finger_right' collide in none of 10000 sampled",
        "add to the SRDF: <disable_collisions link1=\"finger_left\" link2=\"finger_right\" "
        "reason=\"Never\"/>"}},
      {"a link without geometry",
       1,
       [&](std::string t) {
         return std::regex_replace(t, std::regex("\"[^\"]*rearrange_arm6.urdf\""),
                                   "\"" + bareUrdf + "\"");
       },
       {"link 'upper_arm_link' moves with joint 'joint_2' and has no collision geometry",
        "add to the URDF's <link name=\"upper_arm_link\">: <collision>"}},
      {"a TCP out of reach",
       1,
       [](std::string t) {
         return std::regex_replace(t, std::regex("\\[0, 0, 0.125\\]"), "[0, 0, 1.5]");
       },
       {"no grasp of object type 'can' reaches",
        "set the scene's robot \"tcp\": {\"link\": \"flange\""}},
      {"home in the table",
       1,
       [](std::string t) {
         return std::regex_replace(t, std::regex("\"home\": \"ready\""),
                                   "\"home\": [0, 1.9, 0, 0, 0, 0]");
       },
       {"at home, the robot collides with a static obstacle of the scene"}},
  };
  for (const Row& row : rows) {
    const CliRun r = runCli("robot " + arm6Files(dir, row.edit).scene + " --check");
    EXPECT_EQ(r.exitCode, row.exitCode) << row.what << ": " << r.out << r.err;
    for (const std::string& part : row.output)
      EXPECT_TRUE(contains(r.out, part)) << row.what << ": " << r.out << r.err;
  }
}

TEST(OwnRobot, BadRobotChoicesAreRefusedNamingTheSceneAndTheProblem) {
  const testing::ArmTestDir dir;
  struct Row {
    const char* what;
    std::function<std::string(std::string)> edit;
    std::vector<std::string> message;
  };
  const std::string data = REARRANGE_DATA_DIR;
  const std::vector<Row> rows = {
      {"unknown TCP link",
       [](std::string t) {
         return std::regex_replace(t, std::regex("\"link\": \"flange\""), "\"link\": \"flang\"");
       },
       {"the TCP frame 'tcp' on link 'flang'", "no such link"}},
      {"package not found",
       [&](std::string t) {
         return std::regex_replace(t, std::regex("\"package_paths\": \\[[^\\]]*\\]"),
                                   "\"package_paths\": [\"" + dir.path().string() + "\"]");
       },
       {"package 'rearrange_arm6_description' not found", dir.path().string()}},
      {"unknown home state",
       [](std::string t) { return std::regex_replace(t, std::regex("\"ready\""), "\"up\""); },
       {"group 'arm' has no <group_state name=\"up\"> (its states: 'ready', 'all-zeros')"}},
      {"unknown gripper state",
       [](std::string t) { return std::regex_replace(t, std::regex("\"open\""), "\"ajar\""); },
       {"group 'gripper' has no state 'ajar' (its states: 'open', 'closed')"}},
      {"unknown robot key",
       [](std::string t) { return std::regex_replace(t, std::regex("\"states\""), "\"state\""); },
       {"state"}},
  };
  for (const Row& row : rows) {
    const Arm6Files files = arm6Files(dir, row.edit);
    for (const std::string& command : {"robot " + files.scene, "scene " + files.scene}) {
      const CliRun r = runCli(command);
      EXPECT_EQ(r.exitCode, 2) << row.what << ": " << r.err;
      EXPECT_TRUE(contains(r.err, files.scene)) << row.what << ": " << r.err;
      for (const std::string& part : row.message)
        EXPECT_TRUE(contains(r.err, part)) << row.what << ": " << r.err;
    }
  }
}

}  // namespace
}  // namespace rearrange
