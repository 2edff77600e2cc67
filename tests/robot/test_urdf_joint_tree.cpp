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

// Before: urdfdom took any double, so an origin at 1e308 m reached the forward kinematics, an
// axis of 1e308 1e308 0 (infinite norm) passed the zero-axis check and normalised to 0 (FK gave
// a quaternion of norm 0.81), and a mimic multiplier of 1e308 put its link at 1e308 m; a name
// with CR LF forged the rows of a CSV trajectory.
TEST(UrdfJointTree, OriginsAxesMimicFactorsAndNamesAreBounded) {
  const auto urdf = [](const std::string& joints, const std::string& secondLink = "b") {
    return "<robot name=\"r\"><link name=\"a\"/><link name=\"" + secondLink +
           "\"/><link name=\"c\"/>" + joints + "</robot>";
  };
  const auto joint = [](const std::string& name, const std::string& child,
                        const std::string& inside) {
    return "<joint name=\"" + name + "\" type=\"prismatic\"><parent link=\"a\"/><child link=\"" +
           child + "\"/>" + inside +
           "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
  };
  const std::string axis = "<axis xyz=\"0 0 1\"/>";
  const std::string c = joint("j2", "c", axis);
  const auto reason = [](const std::string& xml) {
    try {
      RobotModel::parseUrdf(xml, "r.urdf", ".");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Robot) << e.what();
      EXPECT_EQ(e.source(), "r.urdf");
      return e.reason();
    }
    ADD_FAILURE() << "loaded: " << xml;
    return std::string();
  };
  EXPECT_NE(reason(urdf(joint("j1", "b", "<origin xyz=\"1e308 0 0\"/>" + axis) + c))
                .find("joint 'j1' has its origin at 1e+308 m, beyond the 1000 m"),
            std::string::npos);
  EXPECT_NE(reason(urdf(joint("j1", "b", "<axis xyz=\"1e308 1e308 0\"/>") + c))
                .find("joint 'j1' has an axis component beyond 1e+06"),
            std::string::npos);
  EXPECT_NE(reason(urdf(joint("j1", "b", axis) +
                        joint("j2", "c", axis + "<mimic joint=\"j1\" multiplier=\"1e308\"/>")))
                .find("joint 'j2' mimics 'j1' with a multiplier or offset beyond 1e+06"),
            std::string::npos);
  EXPECT_NE(reason(urdf(joint("j1", "b\r\nforged", axis) + c, "b\r\nforged"))
                .find("link name 'b\\r\\nforged' holds a control character"),
            std::string::npos);
  // At the bounds, it loads.
  EXPECT_NO_THROW(RobotModel::parseUrdf(
      urdf(joint("j1", "b", "<origin xyz=\"1000 0 0\"/><axis xyz=\"1e6 0 0\"/>") + c), "r.urdf",
      "."));
}

TEST(UrdfJointTree, LongChainLoadsInOrder) {
  // The longest chain a robot may have (kMaxRobotLinks), its links in order.
  constexpr int kLinks = static_cast<int>(kMaxRobotLinks);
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
