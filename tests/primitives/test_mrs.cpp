#include <gtest/gtest.h>

#include "rearrange/core/rng.hpp"
#include "rearrange/primitives/mrs.hpp"
#include "support/fake_scenes.hpp"

using namespace rearrange;
using namespace rearrange::testing;

TEST(MRS, FindsTheOnlyMonotoneOrderOfFig2) {
  FakeScene s = fig2();
  MRS mrs(s.space);
  const ExtendResult r = mrs.extend(s.instance.start, s.instance.goal, false, Termination::never());
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({B, A, D, C}));
  EXPECT_EQ(r.reached, s.instance.goal);
  Plan plan;
  plan.append(r.moves);
  EXPECT_TRUE(s.space.checkPlan(s.instance, plan));
  // Trying A first is a dead end, so the search backtracked: more queries than moves.
  EXPECT_GT(r.counters.queries, 4u);
}

TEST(MRS, ProvesTheCorridorSwapHasNoMonotoneSolution) {
  FakeScene s = corridorSwap();
  MRS mrs(s.space);
  const ExtendResult r = mrs.extend(s.instance.start, s.instance.goal, false, Termination::never());
  EXPECT_FALSE(r.complete);
  EXPECT_FALSE(r.stopped);
  EXPECT_TRUE(r.moves.empty());
}

TEST(MRS, PartialReturnsTheDeepestSequence) {
  // Fig. 3 bottom: only D can move.
  FakeScene s = fig3Cycle();
  MRS mrs(s.space);
  const ExtendResult r = mrs.extend(s.instance.start, s.instance.goal, true, Termination::never());
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({D}));
  Arrangement expected = s.instance.start;
  expected[D] = goalOf(D);
  EXPECT_EQ(r.reached, expected);
}

TEST(MRS, PartialKeepsTheDeepestBranchNotTheFirst) {
  // Fig. 2 with C sent to a pose no path reaches: the first branch A, D dead-ends at depth 2
  // (B is then blocked by A's goal); the later branch B, A, D reaches depth 3.
  FakeScene s = fig2();
  const PoseId nowhere = s.space.addPose(9.0, 9.0);
  MRS mrs(s.space);
  Arrangement to = s.instance.goal;
  to[C] = nowhere;
  const ExtendResult r = mrs.extend(s.instance.start, to, true, Termination::never());
  EXPECT_FALSE(r.complete);
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({B, A, D}));
  const ExtendResult none = mrs.extend(s.instance.start, to, false, Termination::never());
  EXPECT_TRUE(none.moves.empty());
  EXPECT_EQ(none.reached, s.instance.start);
}

TEST(MRS, ObjectsAtTargetGetNoMove) {
  FakeScene s = fig2();
  MRS mrs(s.space);
  Arrangement from = s.instance.start;
  from[B] = goalOf(B);  // B already placed
  const ExtendResult r = mrs.extend(from, s.instance.goal, false, Termination::never());
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(objectsOf(r.moves), std::vector<ObjectId>({A, D, C}));
}

TEST(MRS, StopsWhenToldAndSaysSo) {
  FakeScene s = fig2();
  MRS mrs(s.space);
  const Termination t = Termination::afterWork(3);
  const ExtendResult r = mrs.extend(s.instance.start, s.instance.goal, false, t);
  EXPECT_FALSE(r.complete);
  EXPECT_TRUE(r.stopped);
  EXPECT_TRUE(r.moves.empty());
  EXPECT_EQ(t.work(), 3u);
}

TEST(MRS, SkippingVisitedStatesGivesTheSameMovesWithFewerQueries) {
  // Random tables: each of six objects has one or two paths crossing random start and goal
  // poses of the others.
  Rng rng(17);
  std::uint64_t plainQueries = 0, skipQueries = 0;
  int solved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    FakeScene s;
    const int k = 6;
    for (int i = 0; i < 2 * k; ++i) s.space.addPose(i, 0.0);
    std::vector<PoseId> start, goal;
    for (ObjectId o = 0; o < k; ++o) {
      start.push_back(o);
      goal.push_back(o + k);
      s.instance.objectTypes.push_back(0);
    }
    s.instance.start = Arrangement(start);
    s.instance.goal = Arrangement(goal);
    for (ObjectId o = 0; o < k; ++o) {
      const int paths = 1 + static_cast<int>(rng.index(2));
      for (int p = 0; p < paths; ++p) {
        std::vector<PoseId> labels;
        for (PoseId q = 0; q < 2 * k; ++q)
          if (q != start[o] && q != goal[o] && rng.bernoulli(0.12)) labels.push_back(q);
        s.space.addPath(o, start[o], goal[o], labels, 1.0 + p);
      }
    }
    MRS plain(s.space);
    MRS skip(s.space, MrsOptions{true});
    for (bool partial : {false, true}) {
      const ExtendResult a =
          plain.extend(s.instance.start, s.instance.goal, partial, Termination::never());
      const ExtendResult b =
          skip.extend(s.instance.start, s.instance.goal, partial, Termination::never());
      EXPECT_EQ(a.complete, b.complete);
      EXPECT_EQ(objectsOf(a.moves), objectsOf(b.moves));
      EXPECT_EQ(a.reached, b.reached);
      EXPECT_LE(b.counters.queries, a.counters.queries);
      plainQueries += a.counters.queries;
      skipQueries += b.counters.queries;
      solved += a.complete ? 1 : 0;
    }
  }
  EXPECT_GT(solved, 0);
  EXPECT_LT(solved, 80);
  EXPECT_LT(skipQueries, plainQueries);
}
