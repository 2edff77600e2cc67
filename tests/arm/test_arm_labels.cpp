// Tests of ArmLabels (arm/arm_labels.hpp): lazily computed edge labels equal a brute-force
// check of every pool pose at every checked state, in transit and transfer; transfer blocking;
// precomputation on two threads; poses added later; records for the disk cache.

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <set>

#include "rearrange/arm/arm_labels.hpp"
#include "rearrange/arm/arm_roadmap.hpp"
#include "rearrange/arm/arm_world.hpp"
#include "support/arm_test_scene.hpp"

namespace rearrange::arm {
namespace {

struct Shelf {
  testing::ArmTestDir dir;
  std::shared_ptr<const arm::ArmWorld> armWorld;
  std::unique_ptr<ArmRoadmap> roadmap;

  Shelf() {
    armWorld = arm::ArmWorld::load(dir.scene("shelf-deep", 0.08, 4));
    ArmRoadmapOptions o;
    o.vertices = 150;
    o.neighbors = 6;
    roadmap = buildArmRoadmap(*armWorld, o);
  }
  static Shelf& get() {
    static Shelf shelf;
    return shelf;
  }
};

struct Expected {
  bool blocked = false;
  std::vector<PoseId> poses;
};

/// Every pose against every checked state of the edge, with no prefilter.
Expected bruteForce(const arm::ArmWorld& armWorld, const roadmap::LabeledGraph& graph,
                    const world::PosePool& pool, EdgeId e, const roadmap::LabelMode& mode) {
  const Eigen::VectorXd a = graph.configuration(graph.edgeSource(e));
  const Eigen::VectorXd b = graph.configuration(graph.edgeTarget(e));
  // Tested against every robot shape: the brute force trusts no bound of hold().
  std::optional<collision::HeldObject> full;
  if (mode.kind == roadmap::MotionKind::Transfer) {
    full = armWorld.heldObject(mode.heldType, mode.grasp);
    full->targets = nullptr;
  }
  const collision::HeldObject* held = full ? &*full : nullptr;
  Expected out;
  const int n = armWorld.motionSteps(a, b);
  // An approach edge in a grasp of the held grasp's class rests the object where it stands.
  bool approach = false;
  for (const VertexId v : {graph.edgeSource(e), graph.edgeTarget(e)})
    approach |= graph.kind(v) == roadmap::VertexKind::Grasp && held &&
                pool.type(graph.vertexPose(v)) == mode.heldType &&
                armWorld.graspSet(mode.heldType).graspClass(graph.vertexGrasp(v)) ==
                    armWorld.graspSet(mode.heldType).graspClass(mode.grasp);
  if (held && !approach)
    for (int k = 0; k <= n && !out.blocked; ++k)
      out.blocked =
          !armWorld.planningChecker().isValid(a + (b - a) * (static_cast<double>(k) / n), held);
  if (out.blocked) return out;
  for (PoseId p = 0; p < static_cast<PoseId>(pool.size()); ++p)
    for (int k = 0; k <= n; ++k)
      if (armWorld.planningChecker().collidesWithObject(
              a + (b - a) * (static_cast<double>(k) / n), armWorld.restingShape(pool.type(p)),
              armWorld.restingShapePose(pool.type(p), pool.X_WO(p)), held)) {
        out.poses.push_back(p);
        break;
      }
  return out;
}

std::vector<PoseId> toVector(const roadmap::EdgeLabels& labels) {
  return {labels.poses.begin(), labels.poses.end()};
}

/// Edges near the poses (those at pre-grasp and grasp vertices) and a spread of the others.
std::vector<EdgeId> sampleEdges(const roadmap::LabeledGraph& graph) {
  std::vector<EdgeId> edges;
  for (EdgeId e = 0; e < static_cast<EdgeId>(graph.edgeCount()); ++e) {
    const bool nearPoses = graph.kind(graph.edgeSource(e)) >= roadmap::VertexKind::PreGrasp ||
                           graph.kind(graph.edgeTarget(e)) >= roadmap::VertexKind::PreGrasp;
    if ((nearPoses && e % 3 == 0) || e % 97 == 0) edges.push_back(e);
  }
  return edges;
}

TEST(ArmLabels, LazyTransitLabelsEqualBruteForceOverEveryPose) {
  const Shelf& s = Shelf::get();
  ArmLabels labels(s.armWorld, s.roadmap->graph, s.roadmap->pool);
  std::size_t nonEmpty = 0, checked = 0;
  for (EdgeId e : sampleEdges(s.roadmap->graph)) {
    const Expected want = bruteForce(*s.armWorld, s.roadmap->graph, s.roadmap->pool, e,
                                     roadmap::LabelMode::transit());
    const roadmap::EdgeLabels got =
        labels.labels(e, roadmap::LabelMode::transit(), Termination::never());
    EXPECT_FALSE(got.blocked);
    EXPECT_EQ(toVector(got), want.poses) << "edge " << e;
    nonEmpty += !want.poses.empty();
    ++checked;
  }
  EXPECT_GT(checked, 30u);
  EXPECT_GT(nonEmpty, 5u) << "the sample must include edges that hit poses";
  EXPECT_EQ(labels.labelsComputed(), checked);
}

TEST(ArmLabels, LazyTransferLabelsEqualBruteForceIncludingBlockedEdges) {
  const Shelf& s = Shelf::get();
  ArmLabels labels(s.armWorld, s.roadmap->graph, s.roadmap->pool);
  // The grasp most poses have (the shelf's front approach).
  std::vector<int> count(s.armWorld->graspSet(0).size(), 0);
  for (const auto& configs : s.roadmap->grasps)
    for (const GraspConfiguration& g : configs) ++count[static_cast<std::size_t>(g.grasp)];
  const auto grasp =
      static_cast<GraspId>(std::max_element(count.begin(), count.end()) - count.begin());
  const roadmap::LabelMode mode = roadmap::LabelMode::transfer(0, grasp);
  std::size_t blocked = 0, nonEmpty = 0, approaches = 0;
  for (EdgeId e : sampleEdges(s.roadmap->graph)) {
    const Expected want = bruteForce(*s.armWorld, s.roadmap->graph, s.roadmap->pool, e, mode);
    const roadmap::EdgeLabels got = labels.labels(e, mode, Termination::never());
    EXPECT_EQ(got.blocked, want.blocked) << "edge " << e;
    EXPECT_EQ(toVector(got), want.poses) << "edge " << e;
    blocked += want.blocked;
    nonEmpty += !want.poses.empty();
  }
  // The approach edges of poses in this grasp are never blocked, and label their own pose (the
  // held object sits on it).
  for (PoseId p = 0; p < static_cast<PoseId>(s.roadmap->pool.size()); ++p)
    for (const roadmap::GraspVertices& g : s.roadmap->graph.graspsAt(p)) {
      if (g.grasp != grasp) continue;
      const roadmap::EdgeLabels got = labels.labels(g.approach, mode, Termination::never());
      EXPECT_FALSE(got.blocked);
      EXPECT_TRUE(std::binary_search(got.poses.begin(), got.poses.end(), p));
      ++approaches;
    }
  EXPECT_GT(approaches, 5u);
  EXPECT_GT(nonEmpty, 5u);
  EXPECT_GT(blocked, 0u) << "some roadmap edges carry the object through the shelf";
}

TEST(ArmLabels, PrecomputedOnTwoThreadsEqualsLazyAndIsNotCountedAsComputed) {
  const Shelf& s = Shelf::get();
  ArmLabels lazy(s.armWorld, s.roadmap->graph, s.roadmap->pool);
  ArmLabels pre(s.armWorld, s.roadmap->graph, s.roadmap->pool);
  // One transfer mode per grasp class: the cylinder's side grasps, and its top grasps.
  const world::GraspSet& grasps = s.armWorld->graspSet(0);
  EXPECT_EQ(pre.modes().size(), 3u);
  std::set<GraspId> used;  // classes
  for (const auto& configs : s.roadmap->grasps)
    for (const GraspConfiguration& g : configs) used.insert(grasps.graspClass(g.grasp));
  EXPECT_EQ(used, std::set<GraspId>{0}) << "no overhand grasp in the shelf";
  EXPECT_EQ(pre.precompute(true, 2), (1 + used.size()) * s.roadmap->graph.edgeCount());
  EXPECT_EQ(pre.labelsComputed(), 0u);
  EXPECT_EQ(pre.precompute(true, 2), 0u) << "nothing left to compute";
  for (const roadmap::LabelMode& mode :
       {roadmap::LabelMode::transit(), roadmap::LabelMode::transfer(0, *used.begin())})
    for (EdgeId e = 0; e < static_cast<EdgeId>(s.roadmap->graph.edgeCount()); e += 5) {
      const roadmap::EdgeLabels a = lazy.labels(e, mode, Termination::never());
      const roadmap::EdgeLabels b = pre.labels(e, mode, Termination::never());
      EXPECT_EQ(a.blocked, b.blocked) << e;
      EXPECT_EQ(toVector(a), toVector(b)) << e;
    }
  EXPECT_EQ(pre.labelsComputed(), 0u);
}

TEST(ArmLabels, PosesAddedLaterAreLabelledIncrementally) {
  const Shelf& s = Shelf::get();
  ArmRoadmap roadmap = *s.roadmap;
  ArmLabels labels(s.armWorld, roadmap.graph, roadmap.pool);
  // Edges with labels, computed before the pool grows.
  std::vector<EdgeId> edges;
  for (EdgeId e = 0; e < static_cast<EdgeId>(roadmap.graph.edgeCount()) && edges.size() < 20; ++e)
    if (!labels.labels(e, roadmap::LabelMode::transit(), Termination::never()).poses.empty())
      edges.push_back(e);
  ASSERT_FALSE(edges.empty());
  // A new pose 5 mm from a labelled one collides with (nearly) the same motions.
  const PoseId old =
      labels.labels(edges[0], roadmap::LabelMode::transit(), Termination::never()).poses[0];
  const Eigen::Isometry3d X_WO = Eigen::Translation3d(0.005, 0.0, 0.0) * roadmap.pool.X_WO(old);
  const PoseId added = addRoadmapPose(roadmap, *s.armWorld, ArmRoadmapOptions(), 0, X_WO);
  ASSERT_EQ(added, static_cast<PoseId>(s.roadmap->pool.size()));
  bool sawNew = false;
  for (EdgeId e : edges) {
    const Expected want =
        bruteForce(*s.armWorld, roadmap.graph, roadmap.pool, e, roadmap::LabelMode::transit());
    const std::vector<PoseId> got =
        toVector(labels.labels(e, roadmap::LabelMode::transit(), Termination::never()));
    EXPECT_EQ(got, want.poses) << "edge " << e;
    sawNew |= std::binary_search(got.begin(), got.end(), added);
  }
  EXPECT_TRUE(sawNew);
  // The new pose's own edges are labelled on request too.
  const roadmap::GraspVertices& g = roadmap.graph.graspsAt(added)[0];
  for (const roadmap::Neighbor& n : roadmap.graph.neighbors(g.preGrasp))
    EXPECT_EQ(
        toVector(labels.labels(n.edge, roadmap::LabelMode::transit(), Termination::never())),
        bruteForce(*s.armWorld, roadmap.graph, roadmap.pool, n.edge, roadmap::LabelMode::transit())
            .poses);
}

TEST(ArmLabels, RecordsRestrictedToTheBaseRoadmapLoadIntoAFreshSource) {
  const Shelf& s = Shelf::get();
  ArmLabels labels(s.armWorld, s.roadmap->graph, s.roadmap->pool);
  const auto poses = static_cast<PoseId>(s.roadmap->pool.size());
  for (EdgeId e = 0; e < 60; ++e) {
    labels.labels(e, roadmap::LabelMode::transit(), Termination::never());
    labels.labels(e, roadmap::LabelMode::transfer(0, 4), Termination::never());
  }
  const std::vector<LabelRecord> records =
      labels.records(0, s.roadmap->graph.edgeCount(), 0, poses);
  // Labelling an edge labels it in every used mode at once.
  EXPECT_EQ(records.size(), 60u * labels.usedModes().size());
  ArmLabels fresh(s.armWorld, s.roadmap->graph, s.roadmap->pool);
  fresh.load(records, poses);
  for (const LabelRecord& r : records) {
    const roadmap::EdgeLabels got = fresh.labels(r.edge, r.mode, Termination::never());
    EXPECT_EQ(got.blocked, r.blocked);
    EXPECT_EQ(toVector(got), r.poses);
  }
  EXPECT_EQ(fresh.labelsComputed(), 0u) << "served from the loaded records";
  // Their swept regions come along (labelling poses added later relies on them).
  const std::vector<LabelRecord> again = fresh.records(0, s.roadmap->graph.edgeCount(), 0, poses);
  ASSERT_EQ(again.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(again[i].swept.min, records[i].swept.min);
    EXPECT_EQ(again[i].swept.max, records[i].swept.max);
    EXPECT_EQ(records[i].swept.empty(), records[i].blocked);
  }
  // Records covering fewer poses than asked are left out (blocked ones cover every pose).
  for (const LabelRecord& r : labels.records(0, s.roadmap->graph.edgeCount(), 0, poses + 1))
    EXPECT_TRUE(r.blocked);
}

}  // namespace
}  // namespace rearrange::arm
