// Tests of SRDF planning descriptions (robot/srdf.hpp): toSrdf() and RobotSetup::load of a .srdf
// give back the same group, home, fixed joints and allowed pairs; malformed and unsupported files
// raise specific errors naming the file.

#include "rearrange/robot/srdf.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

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
  // Well-formed XML: no "--" inside a comment (the option's name was in it).
  for (std::size_t open = text.find("<!--"); open != std::string::npos;
       open = text.find("<!--", open + 4)) {
    const std::size_t close = text.find("-->", open + 4);
    ASSERT_NE(close, std::string::npos);
    EXPECT_EQ(text.substr(open + 4, close - open - 4).find("--"), std::string::npos) << text;
  }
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
  e = load(group + home + R"(<disable_default_collisions link="a"/>)");
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "<disable_default_collisions> is not supported")) << e.what();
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
  // Read as written, as on the command line: `1e-320` was taken as a subnormal.
  e = load(group + R"(<group_state name="home" group="g">)"
                   R"(<joint name="arm_left_joint_1_s" value="1e-320"/></group_state>)");
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "attribute 'value' is out of range: '1e-320' is not 0 and below "
                                 "the smallest normal double"))
      << e.what();
  e = load(group + fullHome + R"(<disable_collisions link1="arm_left_link_1_s" link2="no_link"/>)");
  EXPECT_EQ(e.kind(), ErrorKind::UnknownName);
  EXPECT_TRUE(contains(e.what(), "no_link")) << e.what();
  // Subgroups shared by many groups are expanded once (40 levels of doubling took days), and
  // they nest at most 100 deep (a chain of 5 000 took minutes).
  std::string doubling;
  for (int level = 0; level < 40; ++level)
    for (const char* side : {"a", "b"}) {
      doubling += "<group name=\"" + std::string(side) + std::to_string(level) + "\">";
      doubling += level == 39 ? std::string("<joint name=\"arm_right_joint_1_s\"/>")
                              : "<group name=\"a" + std::to_string(level + 1) +
                                    "\"/><group name=\"b" + std::to_string(level + 1) + "\"/>";
      doubling += "</group>";
    }
  EXPECT_NO_THROW(RobotSetup::load(dir.write("doubling.srdf",
                                             "<robot name=\"r\">" + group + fullHome + doubling +
                                                 "</robot>"),
                                   {}, kUrdf));
  std::string deep;
  for (int level = 0; level < 150; ++level)
    deep += "<group name=\"s" + std::to_string(level) + "\">" +
            (level == 149 ? std::string("<joint name=\"arm_right_joint_1_s\"/>")
                          : "<group name=\"s" + std::to_string(level + 1) + "\"/>") +
            "</group>";
  e = load(group + fullHome + deep);
  EXPECT_TRUE(contains(e.what(), "levels deep, more than the 100 subgroups may nest")) << e.what();
  // A link paired with itself; a home out of its joint's limits, named.
  e = load(group + fullHome +
           R"(<disable_collisions link1="arm_left_link_1_s" link2="arm_left_link_1_s"/>)");
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "pairs link 'arm_left_link_1_s' with itself")) << e.what();
  std::string farHome = fullHome;
  farHome.replace(farHome.find("value=\"0\""), 9, "value=\"1e308\"");
  e = load(group + farHome);
  EXPECT_TRUE(contains(e.what(), "home of joint 'arm_left_joint_1_s' is 1e+308, outside its limits"))
      << e.what();
  // A control character in a name or reason (written back into SRDFs and reports as it was).
  e = load(group + fullHome +
           "<disable_collisions link1=\"arm_left_link_1_s\" link2=\"torso_link_b1\" "
           "reason=\"A\x1b[2Jforged\"/>");
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "attribute 'reason' holds a control character: 'A\\x1b[2Jforged'"))
      << e.what();
  // Home misses six of the group's seven joints.
  e = load(group + home);
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "home has no value for group joint 'arm_left_joint_2_l'"))
      << e.what();
}

/// A three-joint arm with a hand whose right finger mimics the left, as a MoveIt package has it.
const char* kHandArmUrdf = R"(<?xml version="1.0"?>
<robot name="hand_arm">
  <link name="base"/> <link name="l1"/> <link name="l2"/> <link name="flange"/>
  <link name="hand"><collision><geometry><box size="0.04 0.1 0.04"/></geometry></collision></link>
  <link name="finger_l"/> <link name="finger_r"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="flange"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="hand_mount" type="fixed"><parent link="flange"/><child link="hand"/></joint>
  <joint name="finger_l_joint" type="prismatic"><parent link="hand"/><child link="finger_l"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="0.1"/></joint>
  <joint name="finger_r_joint" type="prismatic"><parent link="hand"/><child link="finger_r"/>
    <axis xyz="0 -1 0"/><mimic joint="finger_l_joint"/>
    <limit lower="0" upper="0.04" effort="1" velocity="0.1"/></joint>
</robot>
)";

/// An SRDF as MoveIt's setup assistant writes one for it: groups of a chain, of links and of
/// subgroups, several named states, an end effector, a virtual and a passive joint.
const char* kHandArmSrdf = R"(<?xml version="1.0"?>
<robot name="hand_arm">
  <virtual_joint name="world_joint" type="fixed" parent_frame="world" child_link="base"/>
  <group name="arm"><chain base_link="base" tip_link="l2"/></group>
  <group name="hand"><link name="hand"/><link name="finger_l"/><link name="finger_r"/></group>
  <group name="arm_hand"><group name="arm"/><group name="hand"/></group>
  <group_state name="ready" group="arm">
    <joint name="j1" value="0.1"/><joint name="j2" value="-0.2"/>
  </group_state>
  <group_state name="open" group="hand"><joint name="finger_l_joint" value="0.04"/></group_state>
  <group_state name="closed" group="hand"><joint name="finger_r_joint" value="0.01"/></group_state>
  <end_effector name="gripper" parent_link="flange" group="hand" parent_group="arm"/>
  <passive_joint name="j3"/>
  <disable_collisions link1="hand" link2="flange" reason="Adjacent"/>
  <disable_collisions link1="hand" link2="l1" reason="Never"/>
  <enable_collisions link1="l1" link2="hand"/>
</robot>
)";

class MoveItSrdf : public ::testing::Test {
 protected:
  world::RobotFiles files(const std::string& srdf) {
    world::RobotFiles robot;
    robot.urdf = dir_.write("hand_arm.urdf", kHandArmUrdf);
    robot.planning = dir_.write("hand_arm.srdf", srdf);
    return robot;
  }
  testing::TempDir dir_;
};

TEST_F(MoveItSrdf, GroupsStatesEndEffectorAndPassiveJointsAsMoveItWritesThem) {
  world::RobotFiles robot = files(kHandArmSrdf);
  robot.homeState = "ready";
  robot.states = {{"hand", "closed"}};
  const RobotSetup setup = RobotSetup::load(robot);
  EXPECT_EQ(setup.groupName, "arm");
  // The chain ends at l2 and j3 is passive: the group plans j1 and j2, and its tip is the end
  // effector's parent link.
  EXPECT_EQ(setup.group->jointNames(), (std::vector<std::string>{"j1", "j2"}));
  EXPECT_EQ(setup.model->link(setup.group->tipLink()).name, "flange");
  EXPECT_EQ(setup.home, Eigen::Vector2d(0.1, -0.2));
  // The closed state names the mimic finger: its master follows.
  const RobotModel& model = *setup.model;
  const Eigen::VectorXd& fixed = setup.group->fixedConfiguration();
  EXPECT_DOUBLE_EQ(fixed[model.joint(model.jointIndex("finger_l_joint")).variable], 0.01);
  // enable_collisions takes back the pair disabled in either order.
  ASSERT_EQ(setup.allowedCollisions.size(), 1u);
  EXPECT_EQ(setup.allowedCollisions[0], std::make_pair(std::string("hand"), std::string("flange")));

  // Without a chosen state, the hand's joints stay at 0; "open" opens them.
  robot.states = {{"hand", "open"}};
  const RobotSetup open = RobotSetup::load(robot);
  EXPECT_DOUBLE_EQ(
      open.group->fixedConfiguration()[model.joint(model.jointIndex("finger_l_joint")).variable],
      0.04);
}

/// kHandArmSrdf with a group "joints" of `joints` (<joint> elements) and its home state.
std::string withJointsGroup(const std::string& joints) {
  std::string srdf = kHandArmSrdf;
  srdf.replace(srdf.find("<group name=\"arm\">"), 0,
               "<group name=\"joints\">" + joints +
                   "</group>\n  <group_state name=\"home\" group=\"joints\"><joint name=\"j1\" "
                   "value=\"0\"/><joint name=\"j2\" value=\"0\"/></group_state>\n");
  return srdf;
}

TEST_F(MoveItSrdf, AGroupOfJointsRunsFromTheRootToItsDeepestJoint) {
  world::RobotFiles robot = files(withJointsGroup("<joint name=\"j2\"/><joint name=\"j1\"/>"));
  robot.group = "joints";
  const RobotSetup setup = RobotSetup::load(robot);
  EXPECT_EQ(setup.group->jointNames(), (std::vector<std::string>{"j1", "j2"}));
  EXPECT_EQ(setup.model->link(setup.group->baseLink()).name, "base");
  EXPECT_EQ(setup.model->link(setup.group->tipLink()).name, "l2");
}

TEST_F(MoveItSrdf, AGroupOfJointsMayListTheFixedVirtualJoint) {
  // Before: the setup assistant's joint groups, which list the virtual joint, were refused: "names
  // joint 'world_joint', which robot ... does not have".
  std::string srdf =
      withJointsGroup("<joint name=\"world_joint\"/><joint name=\"j1\"/><joint name=\"j2\"/>");
  world::RobotFiles robot = files(srdf);
  robot.group = "joints";
  const RobotSetup setup = RobotSetup::load(robot);
  EXPECT_EQ(setup.group->jointNames(), (std::vector<std::string>{"j1", "j2"}));
  // A moving base is not planned: a floating virtual joint in the group is refused, saying so.
  srdf.replace(srdf.find("type=\"fixed\""), 12, "type=\"floating\"");
  world::RobotFiles floating = files(srdf);
  floating.group = "joints";
  const Error e = errorOf([&] { RobotSetup::load(floating); });
  EXPECT_TRUE(contains(e.what(),
                       "names the floating virtual joint 'world_joint': a moving base "
                       "is not planned; leave it out of the group"))
      << e.what();
}

TEST_F(MoveItSrdf, ATcpFrameOnALinkBecomesThePlanningTip) {
  world::RobotFiles robot = files(kHandArmSrdf);
  robot.homeState = "ready";
  world::TcpFrame tcp;
  tcp.link = "hand";
  tcp.X_LT = Eigen::Translation3d(0.0, 0.0, 0.1) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
  robot.tcp = tcp;
  const RobotSetup setup = RobotSetup::load(robot);
  const RobotModel& model = *setup.model;
  ASSERT_EQ(model.link(setup.group->tipLink()).name, "tcp");
  const Eigen::Vector2d q(0.3, 0.4);
  const Eigen::Isometry3d X_WH =
      model.forwardKinematics(setup.group->fullConfiguration(q))[model.linkIndex("hand")];
  EXPECT_TRUE(setup.group->tipPose(q).isApprox(X_WH * tcp.X_LT, 1e-12));

  tcp.link = "no_such_link";
  robot.tcp = tcp;
  Error e = errorOf([&] { RobotSetup::load(robot); });
  EXPECT_EQ(e.kind(), ErrorKind::UnknownName);
  EXPECT_TRUE(contains(e.what(), "the TCP frame 'tcp' on link 'no_such_link'")) << e.what();
  tcp.link = "hand";
  tcp.name = "finger_l";
  robot.tcp = tcp;
  e = errorOf([&] { RobotSetup::load(robot); });
  EXPECT_EQ(e.kind(), ErrorKind::Robot);
  EXPECT_TRUE(contains(e.what(), "already has a link or joint of this name")) << e.what();
}

TEST_F(MoveItSrdf, BadChoicesAndGroupsRaiseErrorsWithTheLine) {
  auto errorFor = [&](const std::string& srdf,
                      const std::function<void(world::RobotFiles&)>& choose) {
    world::RobotFiles robot = files(srdf);
    robot.homeState = "ready";
    choose(robot);
    return errorOf([&] { RobotSetup::load(robot); });
  };
  auto none = [](world::RobotFiles&) {};

  std::string cycle = kHandArmSrdf;
  cycle.replace(cycle.find("<group name=\"hand\">") + 19, 0, "<group name=\"arm_hand\"/>");
  Error e = errorFor(cycle, [](world::RobotFiles& r) { r.group = "arm_hand"; });
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  // Found in file order, whichever group is planned.
  EXPECT_TRUE(contains(e.what(),
                       "line 5: <group name=\"hand\"> is its own subgroup: "
                       "hand -> arm_hand -> hand"))
      << e.what();

  e = errorFor(kHandArmSrdf, [](world::RobotFiles& r) { r.homeState = "up"; });
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(),
                       "group 'arm' has no <group_state name=\"up\"> (its states: "
                       "'ready')"))
      << e.what();
  e = errorFor(kHandArmSrdf, [](world::RobotFiles& r) { r.states = {{"hand", "half"}}; });
  EXPECT_TRUE(contains(e.what(),
                       "group 'hand' has no state 'half' (its states: 'open', "
                       "'closed')"))
      << e.what();
  e = errorFor(kHandArmSrdf, [](world::RobotFiles& r) { r.states = {{"gripper", "open"}}; });
  EXPECT_TRUE(contains(e.what(), "has no group 'gripper'")) << e.what();
  e = errorFor(kHandArmSrdf, [](world::RobotFiles& r) { r.group = "legs"; });
  EXPECT_TRUE(contains(e.what(), "has no group 'legs' (groups: 'arm', 'hand', 'arm_hand')"))
      << e.what();

  std::string badLink = kHandArmSrdf;
  badLink.replace(badLink.find("<link name=\"finger_r\"/>"), 22, "<link name=\"finger_x\"/>");
  e = errorFor(badLink, none);
  EXPECT_EQ(e.kind(), ErrorKind::UnknownName);
  EXPECT_TRUE(contains(e.what(), "line 5: <group name=\"hand\"> names link 'finger_x'"))
      << e.what();

  std::string twoChains = kHandArmSrdf;
  twoChains.replace(
      twoChains.find("<group name=\"hand\">"), 0,
      "<group name=\"arm2\"><chain base_link=\"base\" tip_link=\"flange\"/></group>\n");
  e = errorFor(twoChains, none);
  EXPECT_TRUE(contains(e.what(), "line 5: <group name=\"arm2\"> is a second group with a chain"))
      << e.what();

  // Two chosen states that give the mimic pair values that disagree.
  std::string clash = kHandArmSrdf;
  clash.replace(clash.find("<joint name=\"j2\" value=\"-0.2\"/>"), 0,
                "<joint name=\"finger_l_joint\" value=\"0.03\"/>");
  e = errorFor(clash, [](world::RobotFiles& r) { r.states = {{"hand", "open"}}; });
  EXPECT_TRUE(contains(e.what(), "gives joint 'finger_l_joint' another value than state 'ready'"))
      << e.what();
}

TEST_F(MoveItSrdf, APlanningGroupOfAPassiveJointOrOfLooseLinksIsRefused) {
  auto errorFor = [&](std::string srdf, const std::string& group) {
    world::RobotFiles robot = files(srdf);
    robot.homeState = "ready";
    robot.group = group;
    return errorOf([&] { RobotSetup::load(robot); });
  };
  // Before: j2, passive, was left out of the group's joints without a word.
  std::string passive = kHandArmSrdf;
  passive.replace(passive.find("<passive_joint name=\"j3\"/>"), 25, "<passive_joint name=\"j2\"/>");
  Error e = errorFor(passive, "");
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(),
                       "hand_arm.srdf: line 4: <group name=\"arm\"> is the planning "
                       "group and holds joint 'j2', which is a passive joint (line 13)"))
      << e.what();
  // Before: links l1 and flange planned j1 and j3 around a held j2, and reached no pose.
  std::string loose = kHandArmSrdf;
  loose.replace(loose.find("<group name=\"hand\">"), 0,
                "<group name=\"loose\"><link name=\"l1\"/><link name=\"flange\"/></group>\n"
                "<group_state name=\"ready\" group=\"loose\"><joint name=\"j1\" value=\"0\"/>"
                "<joint name=\"j3\" value=\"0\"/></group_state>\n");
  loose.replace(loose.find("<passive_joint name=\"j3\"/>"), 25, "");
  e = errorFor(loose, "loose");
  EXPECT_TRUE(contains(e.what(),
                       "hand_arm.srdf: line 5: <group name=\"loose\"> is not one chain: "
                       "joint 'j2' lies between its joints 'j1' and 'j3'"))
      << e.what();
  // The same group of consecutive links is a chain.
  std::string joined = loose;
  joined.replace(joined.find("<link name=\"flange\"/>"), 0, "<link name=\"l2\"/>");
  joined.replace(joined.find("<joint name=\"j3\" value=\"0\"/>"), 0,
                 "<joint name=\"j2\" value=\"0\"/>");
  world::RobotFiles robot = files(joined);
  robot.homeState = "ready";
  robot.group = "loose";
  EXPECT_EQ(RobotSetup::load(robot).group->jointNames(),
            (std::vector<std::string>{"j1", "j2", "j3"}));
}

TEST_F(MoveItSrdf, AMimicJointIsNeverDrivenPastItsOwnLimits) {
  // Before: the right finger, whose stop is at 0.02, followed the left one to 0.04.
  std::string urdf = kHandArmUrdf;
  const std::string mimicLimit = R"(<mimic joint="finger_l_joint"/>
    <limit lower="0" upper="0.04")";
  urdf.replace(urdf.find(mimicLimit) + mimicLimit.size() - 5, 4, "0.02");
  world::RobotFiles robot = files(kHandArmSrdf);
  robot.urdf = dir_.write("hand_arm.urdf", urdf);
  robot.homeState = "ready";
  robot.states = {{"hand", "open"}};
  const Error e = errorOf([&] { RobotSetup::load(robot); });
  EXPECT_EQ(e.kind(), ErrorKind::Robot);
  EXPECT_TRUE(contains(e.what(),
                       "hand_arm.urdf: mimic joint 'finger_r_joint' is 0.04 with joint "
                       "'finger_l_joint' at 0.04, outside its limits [0, 0.02]"))
      << e.what();
  // Planned, the master's range is cut to what keeps the mimic within its own.
  const auto model = std::make_shared<const RobotModel>(RobotModel::loadUrdf(robot.urdf));
  const PlanningGroup fingers(model, "hand", "finger_l", {},
                              Eigen::VectorXd::Zero(model->variableCount()));
  EXPECT_DOUBLE_EQ(fingers.upper()[0], 0.02);
}

TEST_F(MoveItSrdf, StatesOfThePlanningGroupAndUncheckedElementsAreRefused) {
  world::RobotFiles robot = files(kHandArmSrdf);
  robot.homeState = "ready";
  // Before: a state chosen for the planning group itself was taken without a word.
  robot.states = {{"arm", "ready"}};
  Error e = errorOf([&] { RobotSetup::load(robot); });
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "robot.states names the planning group 'arm' (state 'ready')"))
      << e.what();
  // Elements read and never checked: each is an error naming its line.
  const std::vector<std::pair<std::pair<std::string, std::string>, std::string>> edits = {
      {{"group=\"hand\" parent_group", "group=\"paw\" parent_group"},
       "<end_effector name=\"gripper\"> names group 'paw', which the file does not define"},
      {{"parent_group=\"arm\"", "parent_group=\"leg\""},
       "<end_effector name=\"gripper\"> names group 'leg'"},
      // Before: an end effector that is its own parent group was accepted.
      {{"parent_group=\"arm\"", "parent_group=\"hand\""},
       "<end_effector name=\"gripper\"> has group 'hand' as its own parent_group"},
      {{"type=\"fixed\"", "type=\"wobbly\""},
       "line 3: <virtual_joint> has type 'wobbly'; a virtual joint is fixed, floating or planar"},
      {{"tip_link=\"l2\"/>", "tip_link=\"l2\"/><chain base_link=\"base\" tip_link=\"l1\"/>"},
       "line 4: <chain> is a second chain of group 'arm'; a group has one chain"},
      {{"<group name=\"hand\">", "<group name=\"none\"/><group name=\"hand\">"},
       "line 5: <group> is empty: a group holds links, joints, a chain or subgroups"},
      {{"<passive_joint name=\"j3\"/>", "<passive_joint name=\"j9\"/>"},
       "<passive_joint name=\"j9\"> names a joint robot"}};
  for (const auto& [edit, why] : edits) {
    std::string srdf = kHandArmSrdf;
    const std::size_t at = srdf.find(edit.first);
    ASSERT_NE(at, std::string::npos) << edit.first;
    srdf.replace(at, edit.first.size(), edit.second);
    world::RobotFiles bad = files(srdf);
    bad.homeState = "ready";
    e = errorOf([&] { RobotSetup::load(bad); });
    EXPECT_TRUE(contains(e.what(), "hand_arm.srdf")) << e.what();
    EXPECT_TRUE(contains(e.what(), why)) << e.what();
  }
}

TEST_F(MoveItSrdf, EndEffectorsAreCheckedAsMoveItReadsThem) {
  // Before: each of these was taken, exit 0. The parent link was checked only where the end
  // effector gave the tip; a scene's tcp gives it, and "nolink" passed.
  const std::string effector =
      R"(<end_effector name="gripper" parent_link="flange" group="hand" parent_group="arm"/>)";
  const std::vector<std::pair<std::string, std::string>> edits = {
      {R"(<end_effector name="gripper" parent_link="nolink" group="hand" parent_group="arm"/>)",
       "line 12: <end_effector name=\"gripper\"> names parent link 'nolink', which robot"},
      {R"(<end_effector name="gripper" parent_link="flange" group="hand" parent_group=""/>)",
       "line 12: <end_effector> has an empty attribute 'parent_group'"},
      {R"(<end_effector name="gripper" parent_link="flange" group="hand" parent_group="arm_hand"/>)",
       "line 12: <end_effector name=\"gripper\"> has parent_group 'arm_hand', which holds its "
       "own group 'hand' as a subgroup"},
      {R"(<end_effector name="gripper" parent_link="flange" group="arm" parent_group="hand"/>)",
       "line 12: <end_effector name=\"gripper\"> has the planning group 'arm' as its group"},
      {effector + effector,
       "line 12: <end_effector> is a second end effector named 'gripper' (the first is on line "
       "12)"}};
  for (const bool tcpGiven : {false, true})
    for (const auto& [edit, why] : edits) {
      std::string srdf = kHandArmSrdf;
      srdf.replace(srdf.find(effector), effector.size(), edit);
      world::RobotFiles bad = files(srdf);
      bad.homeState = "ready";
      if (tcpGiven) bad.tcp = world::TcpFrame{"tcp", "flange", Eigen::Isometry3d::Identity()};
      const Error e = errorOf([&] { RobotSetup::load(bad); });
      EXPECT_TRUE(contains(e.what(), "hand_arm.srdf: " + why)) << e.what();
    }
  // A parent link inside the end effector's own group is MoveIt's to take (Universal Robots'
  // configuration attaches its group 'endeffector', link tool0, at tool0).
  std::string srdf = kHandArmSrdf;
  srdf.replace(
      srdf.find(effector), effector.size(),
      R"(<end_effector name="gripper" parent_link="hand" group="hand" parent_group="arm"/>)");
  world::RobotFiles inside = files(srdf);
  inside.homeState = "ready";
  EXPECT_NO_THROW(RobotSetup::load(inside));
}

}  // namespace
}  // namespace rearrange::robot
