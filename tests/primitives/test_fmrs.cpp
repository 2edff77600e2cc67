#include <gtest/gtest.h>

#include "fake_scenes.hpp"
#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/mrs.hpp"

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
  EXPECT_FALSE(r.interrupted);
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

TEST(FMRS, FailsOnTheCorridorSwap) {
  FakeScene s = corridorSwap();
  FMRS fmrs(s.space);
  const ExtendResult r = fmrs.extend(s.instance.start, s.instance.goal, true, Termination::never());
  EXPECT_FALSE(r.complete);
  EXPECT_TRUE(r.moves.empty());
  EXPECT_EQ(fmrs.lastReport().coupledComponents.size(), 1u);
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
  EXPECT_TRUE(r.interrupted);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(t.work(), 5u);
  // Four MCR queries, then D's feasible move; the recursion was cut.
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({D}));
}

TEST(FMRS, McrModeIsAnOptionGreedyByDefault) {
  FakeScene s = fig2();
  FMRS greedy(s.space);
  EXPECT_TRUE(
      greedy.extend(s.instance.start, s.instance.goal, false, Termination::never()).complete);
  EXPECT_EQ(s.space.lastMcrMode(), McrMode::Greedy);
  FMRS exact(s.space, FmrsOptions{McrMode::Exact});
  EXPECT_TRUE(
      exact.extend(s.instance.start, s.instance.goal, false, Termination::never()).complete);
  EXPECT_EQ(s.space.lastMcrMode(), McrMode::Exact);
}
