#include "rearrange/world/grasp_set.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rearrange/core/error.hpp"

using namespace rearrange;
using namespace rearrange::world;

namespace {

ObjectType cylinderWithTopGrasps() {
  ObjectType t = ObjectType::cylinder("cyl", 0.03, 0.20);
  t.grasps.sideCount = 8;
  t.grasps.sideHeight = 0.10;
  t.grasps.topCount = 4;
  t.grasps.topDepth = 0.03;
  t.grasps.preGraspDistance = 0.08;
  return t;
}

void expectRightHandedFrame(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  // x = y × z, the gripper convention.
  EXPECT_TRUE(R.col(0).isApprox(R.col(1).cross(R.col(2)), 1e-12));
}

}  // namespace

TEST(GraspSet, SideGraspsFollowTheConvention) {
  const ObjectType type = cylinderWithTopGrasps();
  const GraspSet set(type);
  ASSERT_EQ(set.size(), 12u);
  for (int i = 0; i < 8; ++i) {
    const Grasp& g = set.grasp(i);
    SCOPED_TRACE(i);
    EXPECT_EQ(g.kind, GraspKind::Side);
    EXPECT_NEAR(g.angle, i * 2 * EIGEN_PI / 8, 1e-12);
    expectRightHandedFrame(g.X_OG);
    const Eigen::Vector3d x = g.X_OG.linear().col(0), z = g.X_OG.linear().col(2);
    // TCP on the axis at the grasp height; approach horizontal, from direction θ; x up.
    EXPECT_TRUE(g.X_OG.translation().isApprox(Eigen::Vector3d(0, 0, 0.10)));
    EXPECT_TRUE(z.isApprox(-Eigen::Vector3d(std::cos(g.angle), std::sin(g.angle), 0.0)));
    EXPECT_TRUE(x.isApprox(Eigen::Vector3d::UnitZ()));
    // The open pads (±0.043 along y_G from the TCP) clear the object (radius 0.03).
    for (double side : {-1.0, 1.0}) {
      const Eigen::Vector3d pad = g.X_OG * Eigen::Vector3d(0, side * 0.043, 0);
      EXPECT_GT(pad.head<2>().norm(), type.radius);
      EXPECT_NEAR(pad.z(), 0.10, 1e-12);
    }
    // The pre-grasp is the TCP retreated 0.08 m against the approach direction: outside the object.
    const Eigen::Vector3d retreat = g.X_OP.translation() - g.X_OG.translation();
    EXPECT_NEAR(retreat.norm(), 0.08, 1e-12);
    EXPECT_TRUE(retreat.normalized().isApprox(-z));
    EXPECT_TRUE(g.X_OP.linear().isApprox(g.X_OG.linear()));
    EXPECT_GT(g.X_OP.translation().head<2>().norm(), type.radius);
  }
  // Every side approach direction is distinct.
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < i; ++j)
      EXPECT_FALSE(set.grasp(i).X_OG.linear().isApprox(set.grasp(j).X_OG.linear(), 1e-6));
}

TEST(GraspSet, TopGraspsPointDownBelowTheTop) {
  const GraspSet set(cylinderWithTopGrasps());
  for (GraspId id = 8; id < 12; ++id) {
    const Grasp& g = set.grasp(id);
    SCOPED_TRACE(id);
    EXPECT_EQ(g.kind, GraspKind::Top);
    expectRightHandedFrame(g.X_OG);
    EXPECT_TRUE(g.X_OG.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ()));
    EXPECT_TRUE(g.X_OG.translation().isApprox(Eigen::Vector3d(0, 0, 0.17)));
    EXPECT_GE(g.angle, 0.0);
    EXPECT_LT(g.angle, EIGEN_PI);
    // Pre-grasp straight above the object.
    EXPECT_TRUE(g.X_OP.translation().isApprox(Eigen::Vector3d(0, 0, 0.25)));
  }
}

TEST(GraspSet, WorldGraspIsPlacementTimesGrasp) {
  // A side grasp from θ = π approaches along +x of the object; with the object turned by a yaw ψ
  // the world approach direction turns with it.
  const Eigen::Isometry3d X_OG = GraspSet::sideGrasp(EIGEN_PI, 0.1);
  const Eigen::Isometry3d X_WO = makePlacement(0.7, 0.2, 0.8, EIGEN_PI / 2);
  const Eigen::Isometry3d X_WG = X_WO * X_OG;
  EXPECT_TRUE(X_WG.translation().isApprox(Eigen::Vector3d(0.7, 0.2, 0.9)));
  EXPECT_TRUE(X_WG.linear().col(2).isApprox(Eigen::Vector3d(0, 1, 0)));
  // The held object in the gripper is the inverse.
  const Eigen::Isometry3d X_GO = X_OG.inverse();
  EXPECT_TRUE((X_WG * X_GO).isApprox(X_WO));
}

TEST(GraspSet, TopGraspsOnlyWhereTheRegionAllowsThem) {
  const GraspSet set(cylinderWithTopGrasps());
  SupportRegion open, shelf;
  shelf.topGraspsAllowed = false;
  EXPECT_EQ(set.allowedOn(open).size(), 12u);
  const std::vector<GraspId> side = set.allowedOn(shelf);
  ASSERT_EQ(side.size(), 8u);
  for (GraspId id : side) EXPECT_EQ(set.grasp(id).kind, GraspKind::Side);
}

TEST(GraspSet, YawRangeAndCounts) {
  ObjectType t = ObjectType::cylinder("cyl", 0.03, 0.2);
  t.grasps.sideCount = 10;
  t.grasps.sideYawMin = 1.5;
  t.grasps.sideYawMax = 4.7;
  const GraspSet set(t);
  ASSERT_EQ(set.size(), 10u);
  EXPECT_DOUBLE_EQ(set.grasp(0).angle, 1.5);
  EXPECT_NEAR(set.grasp(9).angle, 1.5 + 9 * 0.32, 1e-12);
  EXPECT_EQ(set.preGraspDistance(), 0.08);
}

TEST(GraspSet, BadParametersAndIdsThrow) {
  ObjectType t = ObjectType::cylinder("cyl", 0.03, 0.2);
  t.grasps.sideCount = 0;
  EXPECT_THROW(GraspSet{t}, Error);
  t = ObjectType::cylinder("cyl", 0.03, 0.2);
  t.grasps.preGraspDistance = 0.0;
  EXPECT_THROW(GraspSet{t}, Error);
  t = ObjectType::cylinder("cyl", 0.03, 0.2);
  t.grasps.sideHeight = 0.3;
  EXPECT_THROW(GraspSet{t}, Error);
  const GraspSet set(ObjectType::cylinder("cyl", 0.03, 0.2));
  try {
    set.grasp(8);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
  }
  EXPECT_THROW(set.grasp(-1), Error);
}

TEST(GraspSet, AnAxisymmetricTypeHasOneClassPerGraspKind) {
  ObjectType t = cylinderWithTopGrasps();
  ASSERT_TRUE(t.axisymmetric);
  const GraspSet set(t);
  for (GraspId g = 0; g < 8; ++g) EXPECT_EQ(set.graspClass(g), 0);
  for (GraspId g = 8; g < 12; ++g) EXPECT_EQ(set.graspClass(g), 8);
  // Grasps of one class differ by a rotation about the object's axis: the object held in grasp
  // a and placed with grasp b lands turned about z, at the same place.
  for (const auto& [a, b] : {std::pair<GraspId, GraspId>{1, 6}, {9, 11}}) {
    const Eigen::Isometry3d turn = set.grasp(b).X_OG * set.grasp(a).X_OG.inverse();
    EXPECT_TRUE(turn.translation().isZero(1e-12));
    EXPECT_TRUE(turn.linear().col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  }
  EXPECT_THROW(set.graspClass(12), Error);

  t.axisymmetric = false;  // e.g. a mesh the scene does not declare symmetric
  const GraspSet own(t);
  for (GraspId g = 0; g < 12; ++g) EXPECT_EQ(own.graspClass(g), g);
  EXPECT_EQ(own.graspClasses().size(), 12u);
}
