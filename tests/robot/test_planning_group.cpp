// Tests of PlanningGroup (robot/planning_group.hpp): its fast kinematics against the model's,
// the Jacobian against finite differences, limits and construction errors.

#include <gtest/gtest.h>

#include <set>

#include "rearrange/core/error.hpp"
#include "rearrange/robot/planning_group.hpp"

namespace rearrange::robot {
namespace {

const std::vector<std::string> kLeftArm = {
    "arm_left_joint_1_s", "arm_left_joint_2_l", "arm_left_joint_3_e", "arm_left_joint_4_u",
    "arm_left_joint_5_r", "arm_left_joint_6_b", "arm_left_joint_7_t"};

std::shared_ptr<const RobotModel> sda10f() {
  static const auto model = std::make_shared<const RobotModel>(
      RobotModel::loadUrdf(std::string(REARRANGE_DATA_DIR) + "/robots/sda10f.urdf"));
  return model;
}

/// The left arm with the torso turned and the right arm bent, so fixed values matter.
PlanningGroup leftArm() {
  const auto model = sda10f();
  const Eigen::VectorXd fixed = model->configuration(
      {{"torso_joint_b1", 0.4}, {"arm_right_joint_2_l", 0.8}, {"arm_left_joint_4_u", 0.3}});
  return PlanningGroup(model, "base_link", "arm_left_tcp", kLeftArm, fixed);
}

TEST(PlanningGroup, HasTheLeftArmJointsAndLimits) {
  const PlanningGroup group = leftArm();
  EXPECT_EQ(group.dof(), 7);
  EXPECT_EQ(group.jointNames(), kLeftArm);
  EXPECT_DOUBLE_EQ(group.upper()[1], 1.91986);
  EXPECT_DOUBLE_EQ(group.lower()[3], -2.35619);
  EXPECT_DOUBLE_EQ(group.velocity()[6], 6.98132);
  // Empty joint list: every movable joint of the chain, the torso included.
  const PlanningGroup all(sda10f(), "base_link", "arm_left_tcp", {}, sda10f()->configuration());
  EXPECT_EQ(all.dof(), 8);
  EXPECT_EQ(all.jointNames().front(), "torso_joint_b1");
}

TEST(PlanningGroup, FastKinematicsMatchesTheModelForRandomConfigurations) {
  const PlanningGroup group = leftArm();
  const RobotModel& model = group.model();
  Rng rng(5);
  std::vector<Eigen::Isometry3d> moving(group.movingLinks().size());
  for (int trial = 0; trial < 200; ++trial) {
    const GroupConfiguration q = group.sample(rng);
    const auto X_WL = model.forwardKinematics(group.fullConfiguration(q));
    EXPECT_TRUE(group.tipPose(q).isApprox(X_WL[group.tipLink()], 1e-12));
    group.movingLinkPoses(q.data(), moving.data());
    for (std::size_t i = 0; i < moving.size(); ++i)
      EXPECT_TRUE(moving[i].isApprox(X_WL[group.movingLinks()[i]], 1e-12))
          << model.link(group.movingLinks()[i]).name;
    for (int l : group.staticLinks())
      EXPECT_TRUE(group.fixedLinkPoses()[l].isApprox(X_WL[l], 1e-12));
  }
}

TEST(PlanningGroup, MovingLinksAreTheArmAndGripper) {
  const PlanningGroup group = leftArm();
  std::set<std::string> moving;
  for (int l : group.movingLinks()) moving.insert(group.model().link(l).name);
  EXPECT_EQ(moving.size(), 12u);  // 7 arm links, tool0, gripper body, two fingers, tcp
  EXPECT_TRUE(moving.count("arm_left_link_1_s"));
  EXPECT_TRUE(moving.count("arm_left_gripper_finger_neg_y"));
  EXPECT_FALSE(moving.count("torso_link_b1"));
  EXPECT_FALSE(moving.count("arm_right_link_1_s"));
}

TEST(PlanningGroup, ReachBoundHoldsEveryTipPositionAndRejectsFarOnes) {
  const PlanningGroup group = leftArm();
  Rng rng(17);
  double farthest = 0.0;
  const Eigen::Vector3d shoulder =
      group.model()
          .forwardKinematics(
              group.fixedConfiguration())[group.model().linkIndex("arm_left_link_1_s")]
          .translation();
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p = group.tipPose(group.sample(rng)).translation();
    EXPECT_TRUE(group.mayReach(p));
    farthest = std::max(farthest, (p - shoulder).norm());
  }
  // Shoulder to TCP: 0.36 + 0.36 + 0.155 + 0.135 m at most.
  EXPECT_LE(farthest, 1.01 + 1e-9);
  EXPECT_TRUE(group.mayReach(shoulder + Eigen::Vector3d(0, 1.0, 0)));
  EXPECT_FALSE(group.mayReach(shoulder + Eigen::Vector3d(0, 1.02, 0)));
}

TEST(PlanningGroup, JacobianMatchesFiniteDifferences) {
  const PlanningGroup group = leftArm();
  Rng rng(9);
  for (int trial = 0; trial < 50; ++trial) {
    const GroupConfiguration q = group.sample(rng);
    Eigen::Isometry3d X;
    Jacobian J;
    group.tipPoseAndJacobian(q.data(), X, J);
    EXPECT_TRUE(X.isApprox(group.tipPose(q), 1e-12));
    const double h = 1e-7;
    for (int i = 0; i < group.dof(); ++i) {
      GroupConfiguration qh = q;
      qh[i] += h;
      const Eigen::Isometry3d Xh = group.tipPose(qh);
      const Eigen::Vector3d v = (Xh.translation() - X.translation()) / h;
      const Eigen::AngleAxisd dR(Xh.linear() * X.linear().transpose());
      const Eigen::Vector3d w = dR.angle() * dR.axis() / h;
      EXPECT_LT((v - J.col(i).head<3>()).norm(), 1e-5) << i;
      EXPECT_LT((w - J.col(i).tail<3>()).norm(), 1e-5) << i;
    }
  }
}

TEST(PlanningGroup, LimitsSamplingAndFullConfigurations) {
  const PlanningGroup group = leftArm();
  Rng rng(1);
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(group.withinLimits(group.sample(rng)));
  GroupConfiguration q = GroupConfiguration::Zero(7);
  q[1] = 2.5;
  EXPECT_FALSE(group.withinLimits(q));
  EXPECT_TRUE(group.withinLimits(group.clamp(q)));
  EXPECT_DOUBLE_EQ(group.clamp(q)[1], 1.91986);
  EXPECT_FALSE(group.withinLimits(GroupConfiguration::Zero(6)));
  const Eigen::VectorXd full = group.fullConfiguration(group.clamp(q));
  EXPECT_DOUBLE_EQ(full[group.model().joint(group.model().jointIndex("torso_joint_b1")).variable],
                   0.4);
  EXPECT_TRUE(group.groupConfiguration(full).isApprox(group.clamp(q)));
  EXPECT_THROW(group.fullConfiguration(GroupConfiguration::Zero(3)), Error);
}

TEST(PlanningGroup, MatchesTheModelForGeneralAxesPrismaticAndMimicJoints) {
  const std::string urdf = R"(<robot name="r">
    <link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="e"/><link name="side"/>
    <joint name="tilt" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.1 0 0.2" rpy="0.3 0.2 0.1"/>
      <axis xyz="1 2 3"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
    <joint name="slide" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="0 0.3 0"/>
      <axis xyz="0 1 1"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
    <joint name="spin" type="continuous"><parent link="c"/><child link="d"/><axis xyz="0 -1 0"/></joint>
    <joint name="follow" type="revolute"><parent link="d"/><child link="e"/><origin xyz="0.2 0 0"/>
      <axis xyz="1 0 0"/><mimic joint="tilt" multiplier="0.5" offset="0.1"/>
      <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
    <joint name="branch" type="revolute"><parent link="c"/><child link="side"/><origin xyz="0 0 0.1"/>
      <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  </robot>)";
  const auto model = std::make_shared<const RobotModel>(RobotModel::parseUrdf(urdf, "test", "."));
  const PlanningGroup group(model, "a", "e", {"spin", "tilt", "slide"},
                            model->configuration({{"branch", 0.7}}));
  EXPECT_DOUBLE_EQ(group.upper()[0], M_PI);  // continuous joints sample in [-pi, pi]
  Rng rng(21);
  std::vector<Eigen::Isometry3d> moving(group.movingLinks().size());
  for (int trial = 0; trial < 100; ++trial) {
    const GroupConfiguration q = group.sample(rng);
    const auto X_WL = model->forwardKinematics(group.fullConfiguration(q));
    EXPECT_TRUE(group.tipPose(q).isApprox(X_WL[group.tipLink()], 1e-12));
    group.movingLinkPoses(q.data(), moving.data());
    for (std::size_t i = 0; i < moving.size(); ++i)
      EXPECT_TRUE(moving[i].isApprox(X_WL[group.movingLinks()[i]], 1e-12));
    Eigen::Isometry3d X;
    Jacobian J;
    group.tipPoseAndJacobian(q.data(), X, J);
    for (int i = 0; i < group.dof(); ++i) {
      GroupConfiguration qh = q;
      qh[i] += 1e-7;
      EXPECT_LT(
          ((group.tipPose(qh).translation() - X.translation()) / 1e-7 - J.col(i).head<3>()).norm(),
          1e-5);
    }
  }
}

TEST(PlanningGroup, RejectsBrokenChains) {
  const auto model = sda10f();
  const Eigen::VectorXd zero = model->configuration();
  auto kindOf = [&](const std::string& base, const std::string& tip,
                    const std::vector<std::string>& joints) {
    try {
      PlanningGroup(model, base, tip, joints, zero);
    } catch (const Error& e) {
      return e.kind();
    }
    ADD_FAILURE() << base << " -> " << tip << " accepted";
    return ErrorKind::InvalidArgument;
  };
  EXPECT_EQ(kindOf("base_link", "no_such_tip", kLeftArm), ErrorKind::Robot);
  EXPECT_EQ(kindOf("no_such_base", "arm_left_tcp", kLeftArm), ErrorKind::Robot);
  EXPECT_EQ(kindOf("base_link", "arm_left_tcp", {"arm_left_joint_9"}), ErrorKind::Robot);
  EXPECT_EQ(kindOf("arm_right_link_1_s", "arm_left_tcp", kLeftArm), ErrorKind::Robot);
  EXPECT_EQ(kindOf("base_link", "arm_left_tcp", {"arm_right_joint_1_s"}), ErrorKind::Robot);
  EXPECT_EQ(kindOf("base_link", "arm_left_tcp", {"arm_left_joint_tool0"}), ErrorKind::Robot);
  EXPECT_EQ(kindOf("base_link", "arm_left_tcp", {"arm_left_joint_1_s", "arm_left_joint_1_s"}),
            ErrorKind::Robot);
  EXPECT_THROW(
      PlanningGroup(model, "base_link", "arm_left_tcp", kLeftArm, Eigen::VectorXd::Zero(2)), Error);
}

}  // namespace
}  // namespace rearrange::robot
