#include <gtest/gtest.h>

#include "rearrange/primitives/pick_place.hpp"
#include "support/fake_scenes.hpp"

using namespace rearrange;
using namespace rearrange::testing;

TEST(PickPlace, CompleteModeMovesTheOnlyDifferingObject) {
  FakeScene s = fig2();
  PickPlace pp(s.space);
  Arrangement to = s.instance.start;
  to[A] = goalOf(A);
  const ExtendResult r = pp.extend(s.instance.start, to, false, Termination::never());
  EXPECT_TRUE(r.complete);
  ASSERT_EQ(r.moves.size(), 1u);
  EXPECT_EQ(r.moves[0].object, A);
  EXPECT_EQ(r.reached, to);
  EXPECT_EQ(r.counters.queries, 1u);
}

TEST(PickPlace, CompleteModeRefusesSeveralObjectsWithoutQuerying) {
  FakeScene s = fig2();
  PickPlace pp(s.space);
  const ExtendResult r = pp.extend(s.instance.start, s.instance.goal, false, Termination::never());
  EXPECT_FALSE(r.complete);
  EXPECT_TRUE(r.moves.empty());
  EXPECT_EQ(r.reached, s.instance.start);
  EXPECT_EQ(s.space.feasibleCalls(), 0u);
}

TEST(PickPlace, CompleteModeFailsOnABlockedMove) {
  FakeScene s = fig2();
  PickPlace pp(s.space);
  Arrangement to = s.instance.start;
  to[D] = goalOf(D);  // D's path crosses A's start, where A still is
  const ExtendResult r = pp.extend(s.instance.start, to, false, Termination::never());
  EXPECT_FALSE(r.complete);
  EXPECT_TRUE(r.moves.empty());
  EXPECT_FALSE(r.stopped);
}

TEST(PickPlace, PartialModeMovesTheFirstFeasibleObject) {
  // In Fig. 3 bottom, A, B and C are blocked at the start; D is free.
  FakeScene s = fig3Cycle();
  PickPlace pp(s.space);
  const ExtendResult r = pp.extend(s.instance.start, s.instance.goal, true, Termination::never());
  ASSERT_EQ(r.moves.size(), 1u);
  EXPECT_EQ(r.moves[0].object, D);
  EXPECT_FALSE(r.complete);
  Arrangement expected = s.instance.start;
  expected[D] = goalOf(D);
  EXPECT_EQ(r.reached, expected);
  EXPECT_EQ(r.counters.queries, 4u);
}

TEST(PickPlace, PartialModeNeverMovesOntoAnOccupiedPose) {
  FakeScene s = corridorSwap();
  PickPlace pp(s.space);
  // Each object's target is the other's pose.
  const ExtendResult r = pp.extend(s.instance.start, s.instance.goal, true, Termination::never());
  EXPECT_TRUE(r.moves.empty());
  EXPECT_EQ(r.reached, s.instance.start);
}

TEST(PickPlace, EqualArrangementsAreComplete) {
  FakeScene s = fig2();
  PickPlace pp(s.space);
  const ExtendResult r = pp.extend(s.instance.start, s.instance.start, false, Termination::never());
  EXPECT_TRUE(r.complete);
  EXPECT_TRUE(r.moves.empty());
}

TEST(PickPlace, StopsWhenTold) {
  FakeScene s = fig3Cycle();
  PickPlace pp(s.space);
  const Termination t = Termination::afterWork(2);
  const ExtendResult r = pp.extend(s.instance.start, s.instance.goal, true, t);
  EXPECT_TRUE(r.stopped);
  EXPECT_TRUE(r.moves.empty());
  EXPECT_EQ(t.work(), 2u);
}

TEST(PickPlace, RejectsArrangementsOfDifferentSizes) {
  FakeScene s = fig2();
  PickPlace pp(s.space);
  EXPECT_THROW(pp.extend(s.instance.start, Arrangement({4, 5}), true, Termination::never()), Error);
}
