// Tests of solveIk (robot/inverse_kinematics.hpp) on the SDA10F left arm.

#include <gtest/gtest.h>

#include "rearrange/core/error.hpp"
#include "rearrange/robot/inverse_kinematics.hpp"

namespace rearrange::robot {
namespace {

PlanningGroup leftArm() {
  const auto model = std::make_shared<const RobotModel>(
      RobotModel::loadUrdf(std::string(REARRANGE_DATA_DIR) + "/robots/sda10f.urdf"));
  return PlanningGroup(
      model, "base_link", "arm_left_tcp",
      {"arm_left_joint_1_s", "arm_left_joint_2_l", "arm_left_joint_3_e", "arm_left_joint_4_u",
       "arm_left_joint_5_r", "arm_left_joint_6_b", "arm_left_joint_7_t"},
      model->configuration());
}

TEST(InverseKinematics, SolvesRandomReachablePosesAccurately) {
  const PlanningGroup group = leftArm();
  Rng targets(2024), solver(77);
  const int n = 1000;
  int solved = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Isometry3d X_WT = group.tipPose(group.sample(targets));
    const auto solutions = solveIk(group, X_WT, solver);
    if (solutions.empty()) continue;
    ++solved;
    ASSERT_EQ(solutions.size(), 1u);
    EXPECT_TRUE(group.withinLimits(solutions[0]));
    const PoseError error = poseError(group.tipPose(solutions[0]), X_WT);
    EXPECT_LE(error.position, 1e-5);
    EXPECT_LE(error.orientation, 1e-4);
  }
  EXPECT_GE(solved, 990) << solved << " of " << n << " solved";
}

TEST(InverseKinematics, ReturnsDistinctSolutions) {
  const PlanningGroup group = leftArm();
  Rng rng(3);
  const Eigen::Isometry3d X_WT = group.tipPose(group.sample(rng));
  IkOptions options;
  options.maxSolutions = 5;
  options.distinctDistance = 0.3;
  const auto solutions = solveIk(group, X_WT, rng, options);
  ASSERT_EQ(solutions.size(), 5u);
  for (std::size_t a = 0; a < solutions.size(); ++a) {
    EXPECT_LE(poseError(group.tipPose(solutions[a]), X_WT).position, 1e-5);
    for (std::size_t b = a + 1; b < solutions.size(); ++b)
      EXPECT_GT((solutions[a] - solutions[b]).norm(), 0.3);
  }
}

TEST(InverseKinematics, StartsFromTheSeedAndHonoursAccept) {
  const PlanningGroup group = leftArm();
  Rng rng(8);
  const GroupConfiguration q = group.sample(rng);
  const Eigen::Isometry3d X_WT = group.tipPose(q);
  // A seed near the answer converges to the nearby solution.
  GroupConfiguration seed = q;
  seed.array() += 0.02;
  IkStats stats;
  auto solutions = solveIk(group, X_WT, rng, {}, {seed}, nullptr, &stats);
  ASSERT_EQ(solutions.size(), 1u);
  EXPECT_EQ(stats.attempts, 1);
  EXPECT_LT((solutions[0] - q).norm(), 0.1);
  // Refusing every solution near q forces another branch.
  auto farFromQ = [&](const GroupConfiguration& s) { return (s - q).norm() > 0.5; };
  solutions = solveIk(group, X_WT, rng, {}, {seed}, farFromQ, &stats);
  ASSERT_EQ(solutions.size(), 1u);
  EXPECT_GT((solutions[0] - q).norm(), 0.5);
  EXPECT_GE(stats.rejected, 1);
}

TEST(InverseKinematics, FailsOnUnreachablePosesAndIsDeterministic) {
  const PlanningGroup group = leftArm();
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0.0, 1.2);
  Rng rng(1);
  IkOptions options;
  options.maxAttempts = 20;
  EXPECT_TRUE(solveIk(group, far, rng, options).empty());

  Rng a(42), b(42), c(5);
  const Eigen::Isometry3d X_WT = group.tipPose(group.sample(c));
  const auto first = solveIk(group, X_WT, a), second = solveIk(group, X_WT, b);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(first[0], second[0]);

  Eigen::Isometry3d bad = X_WT;
  bad.translation().x() = std::nan("");
  EXPECT_THROW(solveIk(group, bad, rng), Error);
  EXPECT_THROW(solveIk(group, X_WT, rng, {}, {GroupConfiguration::Zero(3)}), Error);
}

}  // namespace
}  // namespace rearrange::robot
