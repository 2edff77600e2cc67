#include <gtest/gtest.h>

#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/mrs.hpp"
#include "support/fake_scenes.hpp"

using namespace rearrange;
using namespace rearrange::testing;

TEST(FMRS, AgreesWithMrsOnFig2WithoutSearch) {
  FakeScene s = fig2();
  FMRS fmrs(s.space);
  MRS mrs(s.space);
  const ExtendResult f =
      fmrs.extend(s.instance.start, s.instance.goal, false, Termination::never());
  const ExtendResult m = mrs.extend(s.instance.start, s.instance.goal, false, Termination::never());
  ASSERT_TRUE(f.complete);
  ASSERT_TRUE(m.complete);
  EXPECT_EQ(objectsOf(f.moves), std::vector<ObjectId>({B, A, D, C}));
  EXPECT_EQ(objectsOf(f.moves), objectsOf(m.moves));
  EXPECT_TRUE(fmrs.lastReport().coupledComponents.empty());
  Plan plan;
  plan.append(f.moves);
  EXPECT_TRUE(s.space.checkPlan(s.instance, plan));
  // One MCR query per object and nothing else; mRS backtracked.
  EXPECT_EQ(f.counters.queries, 4u);
  EXPECT_EQ(s.space.mcrCalls(), 4u);
  EXPECT_LT(f.counters.queries, m.counters.queries);
}

TEST(FMRS, PartialMovesDAndReportsTheCycle) {
  FakeScene s = fig3Cycle();
  FMRS fmrs(s.space);
  const ExtendResult r = fmrs.extend(s.instance.start, s.instance.goal, true, Termination::never());
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({D}));
  Arrangement expected = s.instance.start;
  expected[D] = goalOf(D);
  EXPECT_EQ(r.reached, expected);
  ASSERT_EQ(fmrs.lastReport().coupledComponents.size(), 1u);
  EXPECT_EQ(fmrs.lastReport().coupledComponents[0], std::vector<ObjectId>({A, B, C}));
  EXPECT_EQ(fmrs.lastReport().notPlaced, std::vector<ObjectId>({A, B, C}));
}

TEST(FMRS, CompleteModeReturnsNothingOnAnUnresolvedCycle) {
  FakeScene s = fig3Cycle();
  FMRS fmrs(s.space);
  const ExtendResult r =
      fmrs.extend(s.instance.start, s.instance.goal, false, Termination::never());
  EXPECT_FALSE(r.complete);
  EXPECT_FALSE(r.stopped);
  EXPECT_TRUE(r.moves.empty());
  EXPECT_EQ(r.reached, s.instance.start);
}

TEST(FMRS, DecouplesACycleOnceItsDependencyHasMoved) {
  FakeScene s = fig3Decouplable();
  FMRS fmrs(s.space);
  const ExtendResult r =
      fmrs.extend(s.instance.start, s.instance.goal, false, Termination::never());
  ASSERT_TRUE(r.complete);
  // D first (B's path crosses its start); then, with D placed, A takes its longer path and the
  // cycle breaks into A before C before B.
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({D, A, C, B}));
  EXPECT_EQ(r.moves[1].grasp, 1);  // A's second path
  // D moved along its MCR path (nothing had moved before it): no feasible query at all.
  EXPECT_EQ(s.space.feasibleCalls(), 0u);
  ASSERT_EQ(fmrs.lastReport().coupledComponents.size(), 1u);
  EXPECT_EQ(fmrs.lastReport().coupledComponents[0], std::vector<ObjectId>({A, B, C}));
  Plan plan;
  plan.append(r.moves);
  EXPECT_TRUE(s.space.checkPlan(s.instance, plan));
  // mRS solves it too, with the same order.
  MRS mrs(s.space);
  const ExtendResult m = mrs.extend(s.instance.start, s.instance.goal, false, Termination::never());
  ASSERT_TRUE(m.complete);
  EXPECT_EQ(objectsOf(m.moves), objectsOf(r.moves));
}

TEST(FMRS, StandaloneFailsOnTheCorridorSwapAndPartialSolvesIt) {
  FakeScene s = corridorSwap();
  FMRS fmrs(s.space);
  const ExtendResult standalone =
      fmrs.extend(s.instance.start, s.instance.goal, false, Termination::never());
  EXPECT_FALSE(standalone.complete);
  EXPECT_TRUE(standalone.moves.empty());
  EXPECT_EQ(fmrs.lastReport().coupledComponents.size(), 1u);
  EXPECT_TRUE(fmrs.lastReport().parked.empty());

  // One cycle of both objects: the progress rule parks A (the first of equals), which leaves B's
  // path free of A, then B; from the buffers the graph is acyclic.
  const ExtendResult r = fmrs.extend(s.instance.start, s.instance.goal, true, Termination::never());
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.reached, s.instance.goal);
  ASSERT_EQ(r.moves.size(), 4u);
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({A, B, A, B}));
  EXPECT_EQ(r.moves[0].to, 2);
  EXPECT_EQ(r.moves[1].to, 3);
  EXPECT_EQ(fmrs.lastReport().parked, std::vector<ObjectId>({A, B}));
  Plan plan;
  plan.append(r.moves);
  EXPECT_TRUE(s.space.checkPlan(s.instance, plan));
  // 2 MCR queries, a parking move, 2 MCR queries, a parking move, 2 MCR queries.
  EXPECT_EQ(r.counters.queries, 8u);
}

// The corridor swap takes partial fmRS 4 moves (above): two parks, then both objects to their
// targets. Within a budget of 3 it gives up after the second park (2 moves made, 2 objects
// away), before the queries that would place them, not stopped by the termination.
TEST(FMRS, PartialGivesUpOnceItsMoveBudgetCannotBeKept) {
  FakeScene s = corridorSwap();
  FMRS fmrs(s.space);
  const ExtendResult r =
      fmrs.extendWithin(s.instance.start, s.instance.goal, true, Termination::never(), 3);
  EXPECT_FALSE(r.complete);
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({A, B}));
  EXPECT_EQ(r.reached, Arrangement({2, 3}));
  EXPECT_LT(r.counters.queries, 8u);
  const ExtendResult enough =
      fmrs.extendWithin(s.instance.start, s.instance.goal, true, Termination::never(), 4);
  EXPECT_TRUE(enough.complete);
  EXPECT_EQ(enough.moves.size(), 4u);
}

/// A and B coupled: A's path is free, B's path crosses A's start and A's goal. Pose 4 is a
/// buffer beside A's start that B's path also crosses, pose 5 a free buffer further away.
FakeScene coupledPairWithBuffers() {
  FakeScene s;
  s.space.addPose(0.0, 0.0);  // 0: sA
  s.space.addPose(0.0, 1.0);  // 1: sB
  s.space.addPose(1.0, 0.0);  // 2: gA
  s.space.addPose(1.0, 1.0);  // 3: gB
  s.space.addPose(0.5, 0.0);  // 4: near buffer, on B's path
  s.space.addPose(3.0, 0.0);  // 5: far buffer
  s.space.addPath(A, 0, 2, {});
  s.space.addPath(B, 1, 3, {0, 2, 4});
  for (PoseId buffer : {4, 5}) {
    s.space.addPath(A, 0, buffer, {});
    s.space.addPath(A, buffer, 2, {});
    s.space.addPath(B, 1, buffer, {});
  }
  s.instance.objectTypes = {0, 0};
  s.instance.start = Arrangement({0, 1});
  s.instance.goal = Arrangement({2, 3});
  return s;
}

TEST(FMRS, PartialParksTheObjectOnTheMostPathsWhereNoOtherPathGoes) {
  FakeScene s = coupledPairWithBuffers();
  FMRS fmrs(s.space);
  EXPECT_TRUE(
      fmrs.extend(s.instance.start, s.instance.goal, false, Termination::never()).moves.empty());
  const ExtendResult r = fmrs.extend(s.instance.start, s.instance.goal, true, Termination::never());
  ASSERT_TRUE(r.complete);
  // A's start is on B's path and B's on no path, so A is parked, at the far buffer: B's path
  // crosses the near one. B's move to its goal was tried first and was blocked by A.
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({A, B, A}));
  EXPECT_EQ(r.moves[0].to, 5);
  EXPECT_EQ(fmrs.lastReport().parked, std::vector<ObjectId>({A}));
  Plan plan;
  plan.append(r.moves);
  EXPECT_TRUE(s.space.checkPlan(s.instance, plan));
  EXPECT_EQ(r.counters.queries, 6u);
}

TEST(FMRS, PartialProgressStopsWhenTold) {
  FakeScene s = corridorSwap();
  FMRS fmrs(s.space);
  const Termination t = Termination::afterWork(4);
  const ExtendResult r = fmrs.extend(s.instance.start, s.instance.goal, true, t);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(t.work(), 4u);
  // Two MCR queries, A's parking move, then one MCR query of the next round.
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({A}));
  EXPECT_EQ(r.reached, Arrangement({2, 1}));
}

TEST(FMRS, ObjectsAtTargetAreObstaclesNotMoved) {
  FakeScene s = fig2();
  FMRS fmrs(s.space);
  Arrangement from = s.instance.start;
  from[B] = goalOf(B);
  const ExtendResult r = fmrs.extend(from, s.instance.goal, false, Termination::never());
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({A, D, C}));
  EXPECT_EQ(r.counters.queries, 3u);
}

TEST(FMRS, StopsWhenTold) {
  FakeScene s = fig3Decouplable();
  FMRS fmrs(s.space);
  const Termination t = Termination::afterWork(5);
  const ExtendResult r = fmrs.extend(s.instance.start, s.instance.goal, true, t);
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(t.work(), 5u);
  // Four MCR queries, D along its MCR path, then the recursion's first MCR query; then cut.
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({D}));
}

TEST(FMRS, TheMcrStrategyIsAnOptionGreedyByDefault) {
  FakeScene s = fig2();
  FMRS greedy(s.space);
  const std::vector<MoveQuery> queries{
      FMRS::mcrQuery(0, {0, 1}, s.instance.start, s.instance.goal),
      FMRS::mcrQuery(0, {0, 1}, s.instance.start, s.instance.goal, mcr::Strategy::Exact)};
  EXPECT_EQ(queries[0].strategy, mcr::Strategy::Greedy);
  EXPECT_EQ(queries[1].strategy, mcr::Strategy::Exact);
  std::size_t before = s.space.mcrCalls();
  EXPECT_TRUE(
      greedy.extend(s.instance.start, s.instance.goal, false, Termination::never()).complete);
  EXPECT_GT(s.space.mcrCalls(), before);
  EXPECT_EQ(s.space.lastMcrStrategy(), mcr::Strategy::Greedy);
  FmrsOptions options;
  options.mcr = mcr::Strategy::Exact;
  FMRS exact(s.space, options);
  before = s.space.mcrCalls();
  EXPECT_TRUE(
      exact.extend(s.instance.start, s.instance.goal, false, Termination::never()).complete);
  EXPECT_GT(s.space.mcrCalls(), before);
  EXPECT_EQ(s.space.lastMcrStrategy(), mcr::Strategy::Exact);
}
