// Tests of the arm world and roadmap (arm/arm_world.hpp, arm/arm_roadmap.hpp) on a small
// shelf: grasp configurations, edge validity against the exact scene, the motion-step bound,
// determinism across thread counts, poses added on demand, option errors.

#include <gtest/gtest.h>

#include "rearrange/arm/arm_roadmap.hpp"
#include "rearrange/arm/arm_world.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/rng.hpp"
#include "support/arm_test_scene.hpp"
#include "support/error_of.hpp"

namespace rearrange::arm {
namespace {

using rearrange::testing::kindOf;

ArmRoadmapOptions smallOptions(int threads = 2) {
  ArmRoadmapOptions o;
  o.vertices = 250;
  o.neighbors = 8;
  o.threads = threads;
  return o;
}

/// One small shelf environment shared by the tests of this file.
struct Shelf {
  testing::ArmTestDir dir;
  std::shared_ptr<const arm::ArmWorld> armWorld;
  std::unique_ptr<ArmRoadmap> roadmap;

  Shelf() {
    armWorld = arm::ArmWorld::load(dir.scene("shelf-deep", 0.08, 4));
    roadmap = buildArmRoadmap(*armWorld, smallOptions());
  }
  static Shelf& get() {
    static Shelf shelf;
    return shelf;
  }
};

TEST(ArmRoadmap, PoolPosesHaveGraspAndPreGraspConfigurationsOnTheSameBranch) {
  const Shelf& s = Shelf::get();
  const world::PosePool& pool = s.roadmap->pool;
  const arm::ArmWorld& armWorld = *s.armWorld;
  ASSERT_GT(pool.size(), 10u);
  ASSERT_EQ(s.roadmap->grasps.size(), pool.size());
  const ArmRoadmapOptions options = smallOptions();
  for (PoseId p = 0; p < static_cast<PoseId>(pool.size()); ++p) {
    const auto& configs = s.roadmap->grasps[static_cast<std::size_t>(p)];
    ASSERT_FALSE(configs.empty()) << "pool pose " << p << " has no grasp";
    const world::GraspSet& set = armWorld.graspSet(pool.type(p));
    for (const GraspConfiguration& g : configs) {
      const world::Grasp& grasp = set.grasp(g.grasp);
      EXPECT_EQ(grasp.kind, world::GraspKind::Side) << "the shelf allows side grasps only";
      const Eigen::Isometry3d X_WG = pool.X_WO(p) * grasp.X_OG;
      EXPECT_LT((armWorld.group().tipPose(g.q).translation() - X_WG.translation()).norm(), 1e-5);
      EXPECT_TRUE(armWorld.group().tipPose(g.q).linear().isApprox(X_WG.linear(), 1e-5));
      const Eigen::Isometry3d X_WP =
          Eigen::Translation3d(0, 0, options.approachLift) * pool.X_WO(p) * grasp.X_OP;
      EXPECT_LT((armWorld.group().tipPose(g.preGrasp).translation() - X_WP.translation()).norm(),
                1e-5);
      EXPECT_LE((g.q - g.preGrasp).norm(), kMaxApproachJump);
      EXPECT_TRUE(armWorld.planningChecker().isValid(g.q));
      EXPECT_TRUE(armWorld.motionValid(g.preGrasp, g.q));
      // The open gripper clears the object it grasps.
      EXPECT_FALSE(armWorld.exactChecker().collidesWithObject(
          g.q, collision::PreparedShape(armWorld.scene().type(pool.type(p)).shape),
          pool.X_WO(p) * armWorld.scene().type(pool.type(p)).X_OS));
      // The grasp and pre-grasp vertices exist, joined by the approach edge.
      const roadmap::LabeledGraph& graph = s.roadmap->graph;
      const VertexId v = graph.graspVertex(p, g.grasp);
      ASSERT_NE(v, kInvalidId);
      EXPECT_TRUE(graph.configuration(v).isApprox(g.q));
      EXPECT_EQ(graph.neighbors(v).size(), 1u);
    }
  }
}

TEST(ArmRoadmap, GraphHasHomeAndEveryEdgeIsCollisionFreeWhenCheckedFinely) {
  const Shelf& s = Shelf::get();
  const roadmap::LabeledGraph& graph = s.roadmap->graph;
  const arm::ArmWorld& armWorld = *s.armWorld;
  ASSERT_TRUE(graph.finalized());
  ASSERT_NE(graph.home(), kInvalidId);
  EXPECT_TRUE(graph.configuration(graph.home()).isApprox(armWorld.home()));
  EXPECT_GE(graph.neighbors(graph.home()).size(), 3u);
  std::size_t roadmapVertices = 0;
  for (VertexId v = 0; v < static_cast<VertexId>(graph.vertexCount()); ++v)
    roadmapVertices += graph.kind(v) == roadmap::VertexKind::Roadmap;
  EXPECT_EQ(roadmapVertices, 250u + s.roadmap->stats.retreatVertices);
  EXPECT_GT(s.roadmap->stats.retreatVertices, 0u);
  ASSERT_GT(graph.edgeCount(), graph.vertexCount());
  // Every 7th edge, at four times the planner's states, against the exact scene.
  for (EdgeId e = 0; e < static_cast<EdgeId>(graph.edgeCount()); e += 7) {
    const Eigen::VectorXd a = graph.configuration(graph.edgeSource(e));
    const Eigen::VectorXd b = graph.configuration(graph.edgeTarget(e));
    const int n = 4 * armWorld.motionSteps(a, b);
    for (int k = 0; k <= n; ++k)
      ASSERT_TRUE(armWorld.exactChecker().isValid(a + (b - a) * (static_cast<double>(k) / n)))
          << "edge " << e;
  }
}

TEST(ArmRoadmap, MotionStepsBoundTheWorkspaceDisplacementByTheResolution) {
  const arm::ArmWorld& armWorld = *Shelf::get().armWorld;
  const robot::PlanningGroup& group = armWorld.group();
  Rng rng(3);
  std::vector<Eigen::Isometry3d> poses(group.movingLinks().size()), previous(poses.size());
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd a = group.sample(rng), b = group.sample(rng);
    const int n = armWorld.motionSteps(a, b);
    EXPECT_GE(n, 1);
    // Points of the links: their origins, and the far end of a held object (0.25 m out along
    // the TCP axis bounds every grasp of the data scenes).
    double worst = 0.0;
    Eigen::Vector3d tipPrevious = Eigen::Vector3d::Zero();
    for (int k = 0; k <= n; ++k) {
      const Eigen::VectorXd q = a + (b - a) * (static_cast<double>(k) / n);
      group.movingLinkPoses(q.data(), poses.data());
      const Eigen::Vector3d tip = group.tipPose(q) * Eigen::Vector3d(0, 0, 0.1);
      if (k > 0) {
        for (std::size_t i = 0; i < poses.size(); ++i)
          worst = std::max(worst, (poses[i].translation() - previous[i].translation()).norm());
        worst = std::max(worst, (tip - tipPrevious).norm());
      }
      previous = poses;
      tipPrevious = tip;
    }
    EXPECT_LE(worst, armWorld.options().resolution + 1e-9) << "trial " << trial;
  }
}

TEST(ArmRoadmap, SameSeedGivesTheSameGraphWithOneOrTwoThreads) {
  const Shelf& s = Shelf::get();
  const std::unique_ptr<ArmRoadmap> one = buildArmRoadmap(*s.armWorld, smallOptions(1));
  const roadmap::LabeledGraph& a = one->graph;
  const roadmap::LabeledGraph& b = s.roadmap->graph;
  ASSERT_EQ(a.vertexCount(), b.vertexCount());
  ASSERT_EQ(a.edgeCount(), b.edgeCount());
  for (VertexId v = 0; v < static_cast<VertexId>(a.vertexCount()); ++v) {
    EXPECT_EQ(a.kind(v), b.kind(v));
    EXPECT_EQ(a.configuration(v), b.configuration(v)) << v;
  }
  for (EdgeId e = 0; e < static_cast<EdgeId>(a.edgeCount()); ++e) {
    EXPECT_EQ(a.edgeSource(e), b.edgeSource(e));
    EXPECT_EQ(a.edgeTarget(e), b.edgeTarget(e));
  }
  // Another seed gives another roadmap.
  ArmRoadmapOptions other = smallOptions();
  other.seed = 2;
  const std::unique_ptr<ArmRoadmap> reseeded = buildArmRoadmap(*s.armWorld, other);
  EXPECT_FALSE(reseeded->graph.configuration(0).isApprox(b.configuration(0)));
}

TEST(ArmRoadmap, ProblemPosesAreAddedOnDemandWithTheirGraspVertices) {
  const Shelf& s = Shelf::get();
  ArmRoadmap roadmap = *s.roadmap;  // a copy: the shared one stays as built
  const ArmRoadmapOptions options = smallOptions();
  const std::size_t poses = roadmap.pool.size();
  const std::size_t vertices = roadmap.graph.vertexCount();
  const Eigen::Isometry3d X_WO = world::makePlacement(0.70, 0.31, 0.80);
  const PoseId id = addRoadmapPose(roadmap, *s.armWorld, options, 0, X_WO);
  EXPECT_EQ(id, static_cast<PoseId>(poses));
  EXPECT_EQ(roadmap.pool.size(), poses + 1);
  ASSERT_FALSE(roadmap.grasps[static_cast<std::size_t>(id)].empty());
  EXPECT_TRUE(roadmap.graph.finalized());
  // Grasp and pre-grasp vertices, and retreat vertices (ordinary roadmap vertices) behind them.
  const std::size_t configs = roadmap.grasps[static_cast<std::size_t>(id)].size();
  EXPECT_EQ(roadmap.graph.graspsAt(id).size(), configs);
  EXPECT_GT(roadmap.graph.vertexCount(), vertices + 2 * configs);
  for (VertexId v = static_cast<VertexId>(vertices);
       v < static_cast<VertexId>(roadmap.graph.vertexCount()); ++v)
    if (roadmap.graph.kind(v) == roadmap::VertexKind::Roadmap) {
      EXPECT_GE(roadmap.graph.neighbors(v).size(), 2u);
    }
  for (const roadmap::GraspVertices& g : roadmap.graph.graspsAt(id))
    EXPECT_GT(roadmap.graph.neighbors(g.preGrasp).size(), 1u) << "pre-grasp joined to the roadmap";
  // The same placement again is the same pose.
  EXPECT_EQ(addRoadmapPose(roadmap, *s.armWorld, options, 0, X_WO), id);
  // Against the left wall no grasp fits: unreachable, and the pool is unchanged.
  EXPECT_EQ(kindOf([&] {
              addRoadmapPose(roadmap, *s.armWorld, options, 0,
                             world::makePlacement(0.70, 0.575, 0.80));
            }),
            ErrorKind::Unreachable);
  EXPECT_EQ(kindOf([&] {
              addRoadmapPose(roadmap, *s.armWorld, options, 0,
                             world::makePlacement(0.30, 0.30, 0.80));
            }),
            ErrorKind::OffSurface);
  EXPECT_EQ(roadmap.pool.size(), poses + 1);
}

TEST(ArmRoadmap, BadOptionsAreRejected) {
  const Shelf& s = Shelf::get();
  ArmRoadmapOptions o = smallOptions();
  o.vertices = 0;
  EXPECT_EQ(kindOf([&] { buildArmRoadmap(*s.armWorld, o); }), ErrorKind::InvalidArgument);
  o = smallOptions();
  o.graspBias = 1.5;
  EXPECT_EQ(kindOf([&] { buildArmRoadmap(*s.armWorld, o); }), ErrorKind::InvalidArgument);
  arm::ArmWorldOptions setupOptions;
  setupOptions.resolution = 3.0 * setupOptions.margin;
  EXPECT_EQ(kindOf([&] { arm::ArmWorld::load(s.dir.file("shelf-deep.json"), setupOptions); }),
            ErrorKind::InvalidArgument);
  EXPECT_EQ(kindOf([&] { arm::ArmWorld::load(s.dir.file("missing.json")); }), ErrorKind::Io);
}

}  // namespace
}  // namespace rearrange::arm
