// PlanarSpace: grasp geometry, exact labels against dense sampling, move queries against the
// independent plan check, the test scenes, and bad input.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "rearrange/core/error.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/space/planar_scenes.hpp"

using namespace rearrange;

namespace {

template <typename F>
void expectError(ErrorKind kind, F&& f) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
  }
}

std::vector<GraspId> graspsOf(const PlanarSpace& space, PoseId pose) {
  std::vector<GraspId> out;
  for (const roadmap::GraspVertices& g : space.graph().graspsAt(pose)) out.push_back(g.grasp);
  return out;
}

/// Poses of `arrangement` except object o's.
std::vector<PoseId> othersOf(const Arrangement& arrangement, ObjectId o) {
  std::vector<PoseId> out;
  for (ObjectId i = 0; i < static_cast<ObjectId>(arrangement.size()); ++i)
    if (i != o) out.push_back(arrangement[i]);
  return out;
}

/// Minimum distance from c to segment ab by dense sampling (independent of the space's code).
double sampledDistance(const Eigen::Vector2d& c, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  double best = INFINITY;
  for (int i = 0; i <= 2000; ++i) best = std::min(best, (a + (b - a) * (i / 2000.0) - c).norm());
  return best;
}

}  // namespace

TEST(PlanarSpace, GraspConfigurationsAndVertices) {
  const PlanarProblem problem = planarCorridorSwap();
  const PlanarSpace space(problem.scene);
  const PlanarScene& s = problem.scene;
  const double offset = s.typeRadii[0] + s.options.gripperRadius + s.options.clearance;
  for (GraspId g = 0; g < s.options.grasps; ++g) {
    const double angle = 2 * M_PI * g / s.options.grasps;
    const Eigen::Vector2d expected = Eigen::Vector2d(s.poses[3].x, s.poses[3].y) +
                                     offset * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    EXPECT_NEAR((space.graspConfiguration(3, g) - expected).norm(), 0.0, 1e-12);
  }
  // In the corridor the deep object is reachable only from the open end (grasp 2, angle π); the
  // one at the mouth also from the deep side.
  EXPECT_EQ(graspsOf(space, 0), (std::vector<GraspId>{2}));
  EXPECT_EQ(graspsOf(space, 1), (std::vector<GraspId>{0, 2}));
  EXPECT_EQ(graspsOf(space, 5).size(), 4u);  // a buffer in the open
  const VertexId gv = space.graph().graspVertex(0, 2);
  EXPECT_NEAR(
      (Eigen::Vector2d(space.graph().configuration(gv)) - space.graspConfiguration(0, 2)).norm(),
      0.0, 1e-12);
  const roadmap::GraspVertices g = space.graph().graspsAt(0)[0];
  EXPECT_NEAR(space.graph().edgeCost(g.approach), s.options.retreat, 1e-12);
  EXPECT_EQ(space.graph().kind(space.graph().home()), roadmap::VertexKind::Home);
  EXPECT_EQ(space.reachablePoses(0).size(), space.poseCount());  // every corridor pose
}

TEST(PlanarSpace, LabelsMatchDenseSampling) {
  const PlanarProblem problem = planarClutteredField(8, 4);
  PlanarSpace space(problem.scene);
  const PlanarScene& s = problem.scene;
  const roadmap::LabeledGraph& graph = space.graph();
  Rng rng(9);
  int labelled = 0, blocked = 0, checked = 0;
  for (int k = 0; k < 150; ++k) {
    const auto e = static_cast<EdgeId>(rng.index(graph.edgeCount()));
    const TypeId held = static_cast<TypeId>(rng.index(2));
    const GraspId grasp = static_cast<GraspId>(rng.index(s.options.grasps));
    const roadmap::LabelMode mode = rng.bernoulli(0.5) ? roadmap::LabelMode::transit()
                                                       : roadmap::LabelMode::transfer(held, grasp);
    const roadmap::EdgeLabels labels = space.labelSource().labels(e, mode, Termination::never());
    const Eigen::Vector2d a = graph.configuration(graph.edgeSource(e));
    const Eigen::Vector2d b = graph.configuration(graph.edgeTarget(e));
    const double angle = 2 * M_PI * grasp / s.options.grasps;
    const Eigen::Vector2d heldOffset =
        (space.radius(held) + s.options.gripperRadius + s.options.clearance) *
        Eigen::Vector2d(std::cos(angle), std::sin(angle));
    if (labels.blocked) {
      ++blocked;
      EXPECT_EQ(mode.kind, roadmap::MotionKind::Transfer);
      continue;
    }
    const std::set<PoseId> got(labels.poses.begin(), labels.poses.end());
    for (PoseId p = 0; p < static_cast<PoseId>(space.poseCount()); ++p) {
      const Eigen::Vector2d c = space.posePosition(p);
      const double r = space.radius(space.poseType(p));
      double margin = sampledDistance(c, a, b) - (r + s.options.gripperRadius);
      if (mode.kind == roadmap::MotionKind::Transfer)
        margin = std::min(
            margin, sampledDistance(c, a - heldOffset, b - heldOffset) - (r + space.radius(held)));
      if (std::abs(margin) < 1e-3) continue;  // too close to call by sampling
      ++checked;
      EXPECT_EQ(got.count(p) > 0, margin < 0)
          << "edge " << e << " pose " << p << " margin " << margin;
      labelled += margin < 0;
    }
  }
  EXPECT_GT(labelled, 25);
  EXPECT_GT(blocked, 0);
  EXPECT_GT(checked, 5000);
}

TEST(PlanarSpace, CorridorIsNotMonotoneAndFourMovesSolveIt) {
  const PlanarProblem problem = planarCorridorSwap();
  PlanarSpace space(problem.scene);
  const Instance& inst = problem.instance;
  const PoseId deep = inst.start[0], mouth = inst.start[1];
  // Neither object can go first to its goal (the other sits there), and the deep one cannot
  // leave at all while the mouth is occupied.
  MoveQuery q{0, deep, mouth, {mouth}, {}};
  EXPECT_FALSE(space.findMove(q, Termination::never()).found);
  q = MoveQuery{1, mouth, deep, {deep}, {}};
  EXPECT_FALSE(space.findMove(q, Termination::never()).found);
  const PoseId bufferA = 2, bufferB = 7;
  q = MoveQuery{0, deep, bufferA, {mouth}, {}};
  EXPECT_FALSE(space.findMove(q, Termination::never()).found);
  // MCR: the deep object's move to a buffer must remove the mouth object, and says so.
  q.hard.clear();
  q.soft = {mouth};
  for (mcr::Strategy mode : {mcr::Strategy::Greedy, mcr::Strategy::Exact}) {
    const MoveResult r = space.findMove(q.with(mode), Termination::never());
    ASSERT_TRUE(r.found);
    EXPECT_EQ(r.labels, (std::vector<PoseId>{mouth}));
    EXPECT_EQ(space.moveLabels(r.move, {mouth}), r.labels);
  }

  // The four-move solution, each move a feasible query against the current poses.
  Plan plan;
  Arrangement current = inst.start;
  const std::pair<ObjectId, PoseId> steps[] = {{1, bufferA}, {0, bufferB}, {1, deep}, {0, mouth}};
  for (const auto& [object, to] : steps) {
    const MoveResult r =
        space.findMove(MoveQuery{object, current[object], to, othersOf(current, object), {}},
                       Termination::never());
    ASSERT_TRUE(r.found) << "object " << object << " to " << to;
    EXPECT_EQ(r.move.object, object);
    plan.moves.push_back(r.move);
    current[object] = to;
  }
  EXPECT_EQ(current, inst.goal);
  const auto violation = space.checkPlan(inst, plan);
  EXPECT_FALSE(violation.has_value()) << *violation;

  // Reordered, the plan collides: the deep object cannot come out past the mouth object.
  Plan bad = plan;
  std::swap(bad.moves[0], bad.moves[1]);
  ASSERT_TRUE(space.checkPlan(inst, bad).has_value());
  EXPECT_NE(space.checkPlan(inst, bad)->find("hits object 1"), std::string::npos)
      << *space.checkPlan(inst, bad);
}

TEST(PlanarSpace, MovesPassTheIndependentCheckAndLabelsAgreeWithGeometry) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (bool cluttered : {false, true}) {
      const PlanarProblem problem =
          cluttered ? planarClutteredField(12, seed) : planarOpenField(12, seed);
      PlanarSpace space(problem.scene);
      const Instance& inst = problem.instance;
      int feasible = 0;
      for (ObjectId o = 0; o < static_cast<ObjectId>(inst.objectCount()); ++o) {
        // MCR query of the paper: soft = αI and αF of the others.
        MoveQuery q{o, inst.start[o], inst.goal[o], {}, {}};
        for (ObjectId j = 0; j < static_cast<ObjectId>(inst.objectCount()); ++j)
          if (j != o) q.soft.insert(q.soft.end(), {inst.start[j], inst.goal[j]});
        const MoveResult exact = space.findMove(q.with(mcr::Strategy::Exact), Termination::never());
        const MoveResult greedy =
            space.findMove(q.with(mcr::Strategy::Greedy), Termination::never());
        ASSERT_TRUE(exact.found) << "object " << o << " seed " << seed << " cluttered "
                                 << cluttered;
        ASSERT_TRUE(greedy.found);
        EXPECT_LE(exact.labels.size(), greedy.labels.size());
        EXPECT_EQ(space.moveLabels(exact.move, q.soft), exact.labels);
        EXPECT_EQ(space.moveLabels(greedy.move, q.soft), greedy.labels);
        EXPECT_GT(exact.counters.nodesExpanded, 0u);
        // Feasible query against the others' start poses; when found, the single move is a
        // valid plan by the independent check.
        const MoveResult r =
            space.findMove(MoveQuery{o, inst.start[o], inst.goal[o], othersOf(inst.start, o), {}},
                           Termination::never());
        if (!r.found) continue;
        Instance one = inst;
        one.goal = inst.start;
        one.goal[o] = inst.goal[o];
        if (!space.validArrangement(one.goal)) continue;
        ++feasible;
        Plan plan;
        plan.moves.push_back(r.move);
        const auto violation = space.checkPlan(one, plan);
        EXPECT_FALSE(violation.has_value()) << *violation;
        EXPECT_TRUE(space.moveLabels(r.move, othersOf(inst.start, o)).empty());
        // Backwards, the move is valid too.
        Instance back = one;
        std::swap(back.start, back.goal);
        Plan reversed;
        reversed.moves.push_back(space.reverse(r.move));
        EXPECT_FALSE(space.checkPlan(back, reversed).has_value());
      }
      EXPECT_GT(feasible, 0);
    }
  }
}

TEST(PlanarSpace, CheckPlanReportsViolations) {
  const PlanarProblem problem = planarCorridorSwap();
  PlanarSpace space(problem.scene);
  Instance inst = problem.instance;
  inst.goal = Arrangement{inst.start[0], 4};
  const MoveResult r =
      space.findMove(MoveQuery{1, inst.start[1], 4, {inst.start[0]}, {}}, Termination::never());
  ASSERT_TRUE(r.found);
  Plan plan;
  plan.moves.push_back(r.move);
  ASSERT_FALSE(space.checkPlan(inst, plan).has_value());

  Plan wrongObject = plan;
  wrongObject.moves[0].object = 0;
  EXPECT_TRUE(space.checkPlan(inst, wrongObject).has_value());
  Plan notJoined = plan;
  notJoined.moves[0].transfer.front() += Eigen::Vector2d(0.01, 0);
  EXPECT_NE(space.checkPlan(inst, notJoined)->find("transfer"), std::string::npos);
  Plan detour = plan;
  detour.moves[0].transitIn.insert(detour.moves[0].transitIn.begin() + 1,
                                   Eigen::Vector2d(1.5, 0.3));  // in a wall
  EXPECT_NE(space.checkPlan(inst, detour)->find("obstacle"), std::string::npos)
      << *space.checkPlan(inst, detour);
  EXPECT_NE(space.checkPlan(inst, Plan{})->find("goal"), std::string::npos);
  Instance overlapping = inst;
  overlapping.start = Arrangement{0, 0};
  EXPECT_NE(space.checkPlan(overlapping, plan)->find("overlap"), std::string::npos);
}

TEST(PlanarSpace, AddedPosesGetGraspsAndLabels) {
  const PlanarProblem problem = planarOpenField(4, 7);
  PlanarSpace space(problem.scene);
  const Instance& inst = problem.instance;
  const MoveResult before =
      space.findMove(MoveQuery{0, inst.start[0], inst.goal[0], {}, {}}, Termination::never());
  ASSERT_TRUE(before.found);
  // A new pose right on the transfer path.
  const Eigen::VectorXd mid = before.move.transfer[before.move.transfer.size() / 2];
  const PlanarPose onPath{0, mid[0] + 0.01, mid[1]};
  ASSERT_TRUE(space.reachable(onPath));
  const std::size_t n = space.poseCount();
  const PoseId added = space.addPose(onPath);
  EXPECT_EQ(static_cast<std::size_t>(added), n);
  EXPECT_EQ(space.poseCount(), n + 1);
  EXPECT_FALSE(graspsOf(space, added).empty());
  EXPECT_EQ(space.reachablePoses(0).back(), added);
  EXPECT_EQ(space.moveLabels(before.move, {added}), (std::vector<PoseId>{added}));
  // Queries now see it: as soft it is reported (or avoided), as hard it is avoided.
  const MoveResult mcr =
      space.findMove(MoveQuery{0, inst.start[0], inst.goal[0], {}, {added}, mcr::Strategy::Exact},
                     Termination::never());
  ASSERT_TRUE(mcr.found);
  EXPECT_EQ(space.moveLabels(mcr.move, {added}), mcr.labels);
  const MoveResult avoid =
      space.findMove(MoveQuery{0, inst.start[0], inst.goal[0], {added}, {}}, Termination::never());
  ASSERT_TRUE(avoid.found);
  EXPECT_TRUE(space.moveLabels(avoid.move, {added}).empty());
  EXPECT_GT(avoid.length, before.length);
  // And moves to the new pose work.
  EXPECT_TRUE(
      space.findMove(MoveQuery{0, inst.start[0], added, {}, {}}, Termination::never()).found);
}

TEST(PlanarSpace, PoseGeometry) {
  const PlanarProblem problem = planarClutteredField(6, 2);
  const PlanarSpace space(problem.scene);
  for (PoseId a = 0; a < static_cast<PoseId>(space.poseCount()); ++a) {
    EXPECT_TRUE(space.posesOverlap(a, a));
    for (PoseId b = a + 1; b < static_cast<PoseId>(space.poseCount()); ++b) {
      const double d = space.poseDistance(a, b);
      EXPECT_NEAR(d, (space.posePosition(a) - space.posePosition(b)).norm(), 1e-12);
      EXPECT_EQ(space.posesOverlap(a, b),
                d < space.radius(space.poseType(a)) + space.radius(space.poseType(b)));
      EXPECT_EQ(space.posesOverlap(a, b), space.posesOverlap(b, a));
    }
  }
  for (TypeId t : {0, 1})
    for (PoseId p : space.reachablePoses(t)) EXPECT_EQ(space.poseType(p), t);
}

TEST(PlanarSpace, ScenesAreValidAndDeterministic) {
  for (int k : {1, 6, 16}) {
    const PlanarProblem a = planarOpenField(k, 5), b = planarOpenField(k, 5),
                        c = planarOpenField(k, 6);
    EXPECT_EQ(a.instance.start, b.instance.start);
    ASSERT_EQ(a.scene.poses.size(), b.scene.poses.size());
    for (std::size_t i = 0; i < a.scene.poses.size(); ++i)
      EXPECT_EQ(a.scene.poses[i].x, b.scene.poses[i].x);
    EXPECT_NE(a.scene.poses[0].x, c.scene.poses[0].x);
    const PlanarSpace space(a.scene);
    EXPECT_EQ(a.instance.objectCount(), static_cast<std::size_t>(k));
    EXPECT_TRUE(space.validArrangement(a.instance.start));
    EXPECT_TRUE(space.validArrangement(a.instance.goal));
    for (ObjectId o = 0; o < k; ++o) {
      const auto& reach = space.reachablePoses(a.instance.objectTypes[o]);
      EXPECT_NE(std::find(reach.begin(), reach.end(), a.instance.start[o]), reach.end());
      EXPECT_NE(std::find(reach.begin(), reach.end(), a.instance.goal[o]), reach.end());
    }
  }
  const PlanarProblem cluttered = planarClutteredField(16, 3);
  const PlanarSpace space(cluttered.scene);
  EXPECT_TRUE(space.validArrangement(cluttered.instance.start));
  EXPECT_TRUE(space.validArrangement(cluttered.instance.goal));
  EXPECT_EQ(cluttered.instance.objectTypes[1], 1);
  expectError(ErrorKind::InvalidArgument, [] { planarOpenField(0, 1); });
  expectError(ErrorKind::InvalidArgument, [] { planarOpenField(400, 1); });
}

TEST(PlanarSpace, RandomRoadmapIsSeeded) {
  PlanarScene scene = planarOpenField(3, 1).scene;
  scene.options.roadmap = PlanarRoadmap::Random;
  scene.options.randomSamples = 300;
  PlanarSpace a(scene);
  const PlanarSpace b(scene);
  scene.options.seed = 2;
  const PlanarSpace c(scene);
  ASSERT_EQ(a.graph().vertexCount(), b.graph().vertexCount());
  EXPECT_EQ(a.graph().edgeCount(), b.graph().edgeCount());
  EXPECT_EQ(a.graph().configuration(5), b.graph().configuration(5));
  EXPECT_NE(a.graph().configuration(5), c.graph().configuration(5));
  // Poses 0 and 3 are the first object's start and goal.
  const MoveResult r = a.findMove(MoveQuery{0, 0, 3, {}, {}}, Termination::never());
  ASSERT_TRUE(r.found);
  EXPECT_EQ(a.graph().kind(a.graph().home()), roadmap::VertexKind::Home);
}

TEST(PlanarSpace, RejectsBadInput) {
  const PlanarScene base = planarCorridorSwap().scene;
  auto build = [&](auto edit) {
    return [=] {
      PlanarScene s = base;
      edit(s);
      PlanarSpace space(s);
    };
  };
  expectError(ErrorKind::InvalidArgument, build([](PlanarScene& s) { s.options.grasps = 0; }));
  expectError(ErrorKind::InvalidArgument,
              build([](PlanarScene& s) { s.options.gripperRadius = -1; }));
  expectError(ErrorKind::InvalidArgument, build([](PlanarScene& s) { s.typeRadii.clear(); }));
  expectError(ErrorKind::UnknownName, build([](PlanarScene& s) {
                s.poses.push_back({3, 0.5, 0.5});
              }));
  expectError(ErrorKind::NonFinite, build([](PlanarScene& s) {
                s.poses.push_back({0, std::nan(""), 0.5});
              }));
  expectError(ErrorKind::OffSurface, build([](PlanarScene& s) {
                s.poses.push_back({0, 1.99, 0.5});
              }));
  expectError(ErrorKind::Overlap, build([](PlanarScene& s) { s.poses.push_back({0, 1.5, 0.3}); }));
  expectError(ErrorKind::Overlap, build([](PlanarScene& s) {
                s.poses.push_back({0, 0.12, 0.5});
              }));  // home
  expectError(ErrorKind::Overlap,
              build([](PlanarScene& s) { s.home = Eigen::Vector2d(1.5, 0.2); }));

  PlanarSpace space(base);
  expectError(ErrorKind::InvalidArgument, [&] {
    space.findMove(MoveQuery{0, 0, 0, {}, {}}, Termination::never());
  });
  expectError(ErrorKind::InvalidArgument, [&] {
    space.findMove(MoveQuery{0, 0, 99, {}, {}}, Termination::never());
  });
  expectError(ErrorKind::InvalidArgument, [&] {
    space.findMove(MoveQuery{0, 0, 2, {-4}, {}}, Termination::never());
  });
  expectError(ErrorKind::OffSurface, [&] { space.addPose({0, 1.99, 0.5}); });
  expectError(ErrorKind::InvalidArgument, [&] { space.poseType(-1); });
  PlanarSpace twoTypes(planarClutteredField(2, 1).scene);  // objects of types 0 and 1
  expectError(ErrorKind::Mismatch, [&] {
    twoTypes.findMove(MoveQuery{0, 0, 1, {}, {}}, Termination::never());
  });
  EXPECT_FALSE(space.reachable({0, 1.5, 0.3}));
  EXPECT_FALSE(space.reachable({0, 1.99, 0.5}));
}

TEST(PlanarSpace, ARepeatedQueryGivesTheSameMoveWithoutASearchUntilAPoseIsAdded) {
  const PlanarProblem problem = planarClutteredField(8, 2);
  PlanarSpace space(problem.scene);
  const Instance& inst = problem.instance;
  MoveQuery q{0, inst.start[0], inst.goal[0], {}, {}};
  for (ObjectId j = 1; j < static_cast<ObjectId>(inst.objectCount()); ++j)
    q.soft.insert(q.soft.end(), {inst.start[j], inst.goal[j]});
  const MoveQuery greedy = q.with(mcr::Strategy::Greedy);
  const MoveResult first = space.findMove(greedy, Termination::never());
  ASSERT_TRUE(first.found);
  ASSERT_GT(first.counters.nodesExpanded, 0u);
  MoveQuery reordered = greedy;
  std::reverse(reordered.soft.begin(), reordered.soft.end());
  const MoveResult again = space.findMove(reordered, Termination::never());
  EXPECT_EQ(again.counters.nodesExpanded, 0u);
  EXPECT_EQ(again.labels, first.labels);
  EXPECT_EQ(again.length, first.length);
  EXPECT_EQ(again.move.transfer, first.move.transfer);
  // A pose added changes the graph: the query is searched again, with the same answer here.
  space.addPose(problem.scene.poses.back());  // a copy of a buffer pose
  const MoveResult after = space.findMove(greedy, Termination::never());
  EXPECT_GT(after.counters.nodesExpanded, 0u);
  EXPECT_EQ(after.labels, first.labels);
}
