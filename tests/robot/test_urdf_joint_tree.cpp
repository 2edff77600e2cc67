// Tests of the URDF loader (robot/robot_model.hpp) on joint graphs that are not trees, and on a
// chain longer than the call stack is deep. The corpus files are inputs the fuzz target
// tests/fuzz/fuzz_urdf.cpp found (a leak inside urdfdom) or that stand for what it found; they
// stay in its seed corpus too.

#include <gtest/gtest.h>

#include <string>

#include "rearrange/core/error.hpp"
#include "rearrange/robot/robot_model.hpp"

namespace rearrange::robot {
namespace {

const std::string kCorpus = std::string(REARRANGE_TEST_DIR) + "/fuzz/corpus/urdf/";

Error errorOf(const std::string& path) {
  try {
    RobotModel::loadUrdf(path);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << path << " loaded";
  return Error(ErrorKind::InvalidArgument, "", "");
}

void expectRobotError(const std::string& name, const std::string& reasonPart) {
  const std::string path = kCorpus + name;
  const Error e = errorOf(path);
  EXPECT_EQ(e.kind(), ErrorKind::Robot) << e.what();
  EXPECT_EQ(e.source(), path);
  EXPECT_NE(e.reason().find(reasonPart), std::string::npos) << e.what();
}

// The SDA10F with one joint's child changed so that two links are each other's parent: urdfdom
// rejects it (two root links) but never frees the loop's links.
TEST(UrdfJointTree, LoopBesideTheRootIsRobotErrorAndLeaksNothing) {
  expectRobotError("leak_joint_loop_two_roots.urdf",
                   "link 'arm_right_link_2_l' is the child of joints 'arm_right_joint_2_l' and "
                   "'arm_right_joint_4_u'");
}

// urdfdom accepts a loop below a single root; walking the tree from the root never ended.
TEST(UrdfJointTree, LoopBelowTheRootIsRobotError) {
  expectRobotError("loop_below_root.urdf", "link 'gripper_frame' is the child of joints");
}

TEST(UrdfJointTree, JointFromALinkToItselfIsRobotError) {
  expectRobotError("self_loop.urdf", "link 'b' is the child of joints 'ab' and 'bb'");
}

// Two links that are each other's only parent, apart from the root.
TEST(UrdfJointTree, LoopOfLinksWithOneParentEachIsRobotError) {
  expectRobotError("isolated_loop.urdf", "closes a kinematic loop through link 'x'");
}

// A link reached by two joints used to be read twice, as two links of the same name.
TEST(UrdfJointTree, LinkWithTwoParentJointsIsRobotError) {
  expectRobotError("diamond.urdf", "link 'd' is the child of joints 'bd' and 'cd'");
}

TEST(UrdfJointTree, LongChainLoadsInOrder) {
  constexpr int kLinks = 20000;
  std::string xml = "<robot name=\"chain\"><link name=\"l0\"/>";
  for (int i = 1; i < kLinks; ++i) {
    const std::string p = "l" + std::to_string(i - 1), c = "l" + std::to_string(i);
    xml += "<link name=\"" + c + "\"/><joint name=\"j" + std::to_string(i) +
           "\" type=\"prismatic\"><parent link=\"" + p + "\"/><child link=\"" + c +
           "\"/><origin xyz=\"0 0 0.001\"/><axis xyz=\"1 0 0\"/>"
           "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>";
  }
  xml += "</robot>";
  const RobotModel model = RobotModel::parseUrdf(xml, "chain.urdf", ".");
  ASSERT_EQ(model.links().size(), static_cast<std::size_t>(kLinks));
  ASSERT_EQ(model.variableCount(), kLinks - 1);
  for (int i = 0; i < kLinks; ++i) ASSERT_EQ(model.link(i).name, "l" + std::to_string(i));
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.variableCount(), 0.001);
  const auto X_WL = model.forwardKinematics(q);
  EXPECT_NEAR(X_WL.back().translation().x(), 0.001 * (kLinks - 1), 1e-9);
  EXPECT_NEAR(X_WL.back().translation().z(), 0.001 * (kLinks - 1), 1e-9);
  EXPECT_EQ(model.chain(0, kLinks - 1).size(), static_cast<std::size_t>(kLinks - 1));
}

}  // namespace
}  // namespace rearrange::robot
