// Tests of SRDF planning descriptions (robot/srdf.hpp): toSrdf() and RobotSetup::load of a .srdf
// give back the same group, home, fixed joints and allowed pairs; malformed and unsupported files
// raise specific errors naming the file.

#include "rearrange/robot/srdf.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "support/error_of.hpp"
#include "support/temp_dir.hpp"

namespace rearrange::robot {
namespace {

using rearrange::testing::contains;
using rearrange::testing::errorOf;

const std::string kRobots = std::string(REARRANGE_DATA_DIR) + "/robots/";
const std::string kUrdf = kRobots + "sda10f.urdf";

std::vector<DisabledCollision> disabledOf(const RobotSetup& setup, const std::string& reason) {
  std::vector<DisabledCollision> out;
  for (const auto& [a, b] : setup.allowedCollisions) out.push_back({a, b, reason});
  return out;
}

/// Same robot description: group name, chain, joints, home, every fixed value, the pairs.
void expectSame(const RobotSetup& a, const RobotSetup& b) {
  EXPECT_EQ(a.groupName, b.groupName);
  EXPECT_EQ(a.group->baseLink(), b.group->baseLink());
  EXPECT_EQ(a.group->tipLink(), b.group->tipLink());
  EXPECT_EQ(a.group->jointNames(), b.group->jointNames());
  EXPECT_EQ(a.home, b.home);  // exact: values are written with 17 digits
  EXPECT_EQ(a.group->fixedConfiguration(), b.group->fixedConfiguration());
  auto sorted = [](std::vector<std::pair<std::string, std::string>> pairs) {
    for (auto& p : pairs)
      if (p.second < p.first) std::swap(p.first, p.second);
    std::sort(pairs.begin(), pairs.end());
    return pairs;
  };
  EXPECT_EQ(sorted(a.allowedCollisions), sorted(b.allowedCollisions));
}

TEST(Srdf, WrittenFromThePlanningJsonReadsBackTheSameRobot) {
  const testing::TempDir dir;
  const RobotSetup json = RobotSetup::load(kRobots + "sda10f.planning.json");
  ASSERT_EQ(json.groupName, "arm_left");
  const std::string path = dir.write("sda10f.srdf", toSrdf(json, disabledOf(json, "Never")));
  const RobotSetup srdf = RobotSetup::load(path, {}, kUrdf);
  expectSame(json, srdf);
  EXPECT_EQ(srdf.source, path);
  ASSERT_EQ(srdf.allowedCollisionReasons.size(), srdf.allowedCollisions.size());
  EXPECT_EQ(srdf.allowedCollisionReasons.front(), "Never");
  // The group lists its joints (the chain from base_link also holds the torso joint), and the
  // torso and right arm are held by a second group's home state.
  const std::string text = readTextFile(path);
  EXPECT_TRUE(contains(text, "<chain base_link=\"base_link\" tip_link=\"arm_left_tcp\"/>"));
  EXPECT_TRUE(contains(text, "<joint name=\"arm_left_joint_1_s\"/>"));
  EXPECT_TRUE(contains(text, "<group_state name=\"home\" group=\"arm_left_fixed\">"));
  EXPECT_TRUE(contains(text, "<joint name=\"arm_right_joint_2_l\" value=\"-1.2\"/>"));
  // Written twice, the same text.
  EXPECT_EQ(toSrdf(srdf, disabledOf(srdf, "Never")), text);
}

TEST(Srdf, TheShippedSrdfIsThePlanningJson) {
  // data/robots/sda10f.srdf names no URDF: the sda10f.urdf beside it is read.
  expectSame(RobotSetup::load(kRobots + "sda10f.planning.json"),
             RobotSetup::load(kRobots + "sda10f.srdf"));
}

TEST(Srdf, AChainAloneGivesEveryMovableJointOfTheChain) {
  const testing::TempDir dir;
  const std::string path = dir.write("arm.srdf", R"(<?xml version="1.0"?>
<robot name="motoman_sda10f">
  <virtual_joint name="world" type="fixed" parent_frame="world" child_link="base_link"/>
  <group name="left"><chain base_link="torso_link_b1" tip_link="arm_left_tcp"/></group>
  <group_state name="home" group="left">
    <joint name="arm_left_joint_1_s" value="0"/> <joint name="arm_left_joint_2_l" value="0"/>
    <joint name="arm_left_joint_3_e" value="0"/> <joint name="arm_left_joint_4_u" value="0"/>
    <joint name="arm_left_joint_5_r" value="0"/> <joint name="arm_left_joint_6_b" value="0"/>
    <joint name="arm_left_joint_7_t" value="0.5"/>
  </group_state>
  <group_state name="ready" group="left"/>
  <disable_collisions link1="arm_left_link_1_s" link2="torso_link_b1" reason="Adjacent"/>
</robot>
)");
  const RobotSetup setup = RobotSetup::load(path, {}, kUrdf);
  EXPECT_EQ(setup.groupName, "left");
  ASSERT_EQ(setup.group->dof(), 7);
  EXPECT_EQ(setup.group->jointNames().front(), "arm_left_joint_1_s");
  EXPECT_DOUBLE_EQ(setup.home[6], 0.5);
  ASSERT_EQ(setup.allowedCollisions.size(), 1u);
  EXPECT_EQ(setup.allowedCollisionReasons[0], "Adjacent");
}

TEST(Srdf, BadFilesRaiseSpecificErrors) {
  const testing::TempDir dir;
  const std::string group =
      R"(<group name="g"><chain base_link="torso_link_b1" tip_link="arm_left_tcp"/></group>)";
  const std::string home = R"(<group_state name="home" group="g">)"
                           R"(<joint name="arm_left_joint_1_s" value="0"/></group_state>)";
  std::string fullHome = R"(<group_state name="home" group="g">)";
  for (const char* j : {"1_s", "2_l", "3_e", "4_u", "5_r", "6_b", "7_t"})
    fullHome += std::string(R"(<joint name="arm_left_joint_)") + j + R"(" value="0"/>)";
  fullHome += "</group_state>";
  auto load = [&](const std::string& body) {
    const std::string path = dir.write("bad.srdf", "<robot name=\"r\">" + body + "</robot>");
    return errorOf([&] { RobotSetup::load(path, {}, kUrdf); });
  };

  Error e = errorOf([&] {
    RobotSetup::load(dir.write("broken.srdf", "<robot name=\"r\"><group name=\"g\">"), {}, kUrdf);
  });
  EXPECT_EQ(e.kind(), ErrorKind::Parse);
  EXPECT_TRUE(contains(e.what(), "broken.srdf")) << e.what();
  EXPECT_TRUE(contains(e.what(), "malformed XML")) << e.what();

  e = errorOf([&] { RobotSetup::load(dir.write("root.srdf", "<urdf/>"), {}, kUrdf); });
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "<robot>")) << e.what();

  e = load(home);
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "no planning group")) << e.what();
  e = load(group);
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "no home")) << e.what();
  e = load(group + home + R"(<enable_collisions link1="a" link2="b"/>)");
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "<enable_collisions> is not supported")) << e.what();
  e = load(group + R"(<group_state name="home" group="g">)"
                   R"(<joint name="arm_left_joint_1_s" value="up"/></group_state>)");
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "'up'")) << e.what();
  e = load(group + R"(<group_state name="home" group="g">)"
                   R"(<joint name="arm_left_joint_1_s" value="nan"/></group_state>)");
  EXPECT_EQ(e.kind(), ErrorKind::NonFinite);
  // One rule for every number written outside JSON: plain decimal (strtod took hex).
  e = load(group + R"(<group_state name="home" group="g">)"
                   R"(<joint name="arm_left_joint_1_s" value="0x1p-1"/></group_state>)");
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "not a number in decimal notation: '0x1p-1'")) << e.what();
  e = load(group + fullHome + R"(<disable_collisions link1="arm_left_link_1_s" link2="no_link"/>)");
  EXPECT_EQ(e.kind(), ErrorKind::UnknownName);
  EXPECT_TRUE(contains(e.what(), "no_link")) << e.what();
  // Home misses six of the group's seven joints.
  e = load(group + home);
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "home has no value for group joint 'arm_left_joint_2_l'"))
      << e.what();
}

}  // namespace
}  // namespace rearrange::robot
