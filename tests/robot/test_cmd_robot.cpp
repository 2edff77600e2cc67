// Tests of the `rearrange robot` subcommand (apps/rearrange/cmd_robot.cpp), run as a process.

#include <gtest/gtest.h>

#include <sstream>

#include "rearrange/core/file_io.hpp"
#include "rearrange/robot/robot_model.hpp"
#include "rearrange/robot/robot_setup.hpp"
#include "support/cli_run.hpp"
#include "support/temp_dir.hpp"

namespace rearrange::robot {
namespace {

using testing::CliRun;

/// `rearrange robot ARGUMENTS`.
CliRun run(const std::string& arguments) { return testing::runCli("robot " + arguments); }

const std::string kUrdf = std::string(REARRANGE_DATA_DIR) + "/robots/sda10f.urdf";

TEST(CmdRobot, FkPrintsOneLineWithTheLinkPose) {
  const CliRun r = run(kUrdf + " --q arm_left_joint_2_l=0.5,torso_joint_b1=-0.2 --fk arm_left_tcp");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::istringstream in(r.out);
  std::string name;
  double v[7];
  in >> name;
  for (double& x : v) in >> x;
  ASSERT_TRUE(in) << r.out;
  EXPECT_EQ(name, "arm_left_tcp");
  std::string rest;
  in >> rest;
  EXPECT_TRUE(rest.empty()) << "more than one line: " << r.out;

  const RobotModel model = RobotModel::loadUrdf(kUrdf);
  const Eigen::Isometry3d X = model.forwardKinematics(model.configuration(
      {{"arm_left_joint_2_l", 0.5}, {"torso_joint_b1", -0.2}}))[model.linkIndex("arm_left_tcp")];
  EXPECT_NEAR((X.translation() - Eigen::Vector3d(v[0], v[1], v[2])).norm(), 0.0, 1e-8);
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  EXPECT_NEAR(q.norm(), 1.0, 1e-8);
  EXPECT_GE(v[6], 0.0);
  EXPECT_NEAR(Eigen::AngleAxisd(q.toRotationMatrix() * X.linear().transpose()).angle(), 0.0, 1e-7);
}

TEST(CmdRobot, ListsLinksJointsAndTheChain) {
  const CliRun r = run(kUrdf);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("arm_left_joint_4_u  revolute"), std::string::npos);
  EXPECT_NE(r.out.find("[-2.35619, 2.35619]"), std::string::npos);
  EXPECT_NE(r.out.find("planning chain base_link -> arm_left_tcp"), std::string::npos);
  const CliRun planning = run(std::string(REARRANGE_DATA_DIR) + "/robots/sda10f.planning.json");
  ASSERT_EQ(planning.exitCode, 0) << planning.err;
  EXPECT_NE(planning.out.find("planning chain base_link -> arm_left_tcp: 7 joints"),
            std::string::npos);
}

TEST(CmdRobot, BadInputExitsTwoNamingTheCulprit) {
  CliRun r = run("/no/such/robot.urdf");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("/no/such/robot.urdf"), std::string::npos);
  r = run(kUrdf + " --fk no_such_link");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("no_such_link"), std::string::npos);
  r = run(kUrdf + " --q no_such_joint=1 --fk base_link");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("no_such_joint"), std::string::npos);
  r = run(kUrdf + " --q arm_left_joint_1_s --fk base_link");
  EXPECT_EQ(r.exitCode, 2);
}

TEST(CmdRobot, WriteSrdfWritesTheGroupHomeAndPairsWithReasons) {
  const rearrange::testing::TempDir dir;
  const std::string planning = std::string(REARRANGE_DATA_DIR) + "/robots/sda10f.planning.json";
  const std::string out = dir.file("sda10f.srdf");
  CliRun r = run(planning + " --write-srdf " + out);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("group arm_left (7 joints)"), std::string::npos) << r.out;
  const RobotSetup json = RobotSetup::load(planning), srdf = RobotSetup::load(out, {}, kUrdf);
  EXPECT_EQ(srdf.group->jointNames(), json.group->jointNames());
  EXPECT_EQ(srdf.home, json.home);
  EXPECT_EQ(srdf.allowedCollisions.size(), json.allowedCollisions.size());
  // Without --compute-acm the file's pairs keep their reason: joined by a joint, else listed.
  const std::string text = readTextFile(out);
  EXPECT_NE(text.find("link1=\"arm_left_link_1_s\" link2=\"torso_link_b1\" reason=\"Adjacent\""),
            std::string::npos);
  EXPECT_NE(text.find("reason=\"User\""), std::string::npos);

  // A URDF alone: the chain to the tip, home from --q, the adjacent pairs.
  r = run(kUrdf + " --q arm_left_joint_4_u=0.5 --write-srdf " + dir.file("urdf.srdf"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const RobotSetup fromUrdf = RobotSetup::load(dir.file("urdf.srdf"), {}, kUrdf);
  EXPECT_EQ(fromUrdf.model->link(fromUrdf.group->tipLink()).name, "arm_left_tcp");
  EXPECT_FALSE(fromUrdf.allowedCollisions.empty());
  for (const std::string& reason : fromUrdf.allowedCollisionReasons) EXPECT_EQ(reason, "Adjacent");
}

TEST(CmdRobot, AMalformedSrdfExitsTwoNamingTheFile) {
  const rearrange::testing::TempDir dir;
  const std::string bad = dir.write("bad.srdf", "<robot name=\"r\"><group name=\"g\">");
  const CliRun r = run(bad);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("bad.srdf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("malformed XML"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace rearrange::robot
