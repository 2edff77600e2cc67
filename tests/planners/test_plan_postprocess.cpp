#include <gtest/gtest.h>

#include "rearrange/planners/birrt.hpp"
#include "rearrange/planners/plan_postprocess.hpp"
#include "rearrange/primitives/pick_place.hpp"
#include "rearrange/space/planar_scenes.hpp"
#include "rearrange/space/planar_space.hpp"
#include "support/fake_scenes.hpp"

using namespace rearrange;
using namespace rearrange::testing;

namespace {

// Ten free poses on a line; every path is free unless the table says otherwise.
FakeScene open() {
  FakeScene s;
  for (int i = 0; i < 10; ++i) s.space.addPose(i, 0.0);
  s.space.setRule([](ObjectId, PoseId, PoseId) { return std::vector<FakeSpace::Path>{{{}, 1.0}}; });
  s.instance.objectTypes = {0, 0};
  s.instance.start = Arrangement({0, 1});
  return s;
}

Move moveOf(FakeSpace& space, ObjectId o, PoseId from, PoseId to) {
  MoveQuery q;
  q.object = o;
  q.from = from;
  q.to = to;
  MoveResult r = space.findMove(q, Termination::never());
  EXPECT_TRUE(r.found);
  return r.move;
}

Plan planOf(std::vector<Move> moves) {
  Plan p;
  p.moves = std::move(moves);
  return p;
}

/// A to 5, B to its goal 6, A on to its goal 7 (the goal is set in `s`).
Plan aBThenA(FakeScene& s) {
  s.instance.goal = Arrangement({7, 6});
  return planOf({moveOf(s.space, A, 0, 5), moveOf(s.space, B, 1, 6), moveOf(s.space, A, 5, 7)});
}

/// B's shortest way to A's start 0 passes A's goal 2, a longer one does not; A parks at 3 while
/// B takes the short way, then goes to its goal (the goal is set in `s`).
std::vector<Move> aParksWhileBTakesTheShortWay(FakeScene& s) {
  s.space.addPath(B, 1, 0, {2}, 1.0);
  s.space.addPath(B, 1, 0, {}, 3.0);
  s.instance.goal = Arrangement({2, 0});
  return {moveOf(s.space, A, 0, 3), moveOf(s.space, B, 1, 0), moveOf(s.space, A, 3, 2)};
}

}  // namespace

TEST(PlanPostprocess, BringsLaterMovesForwardAndMerges) {
  FakeScene s = open();
  const Plan in = aBThenA(s);
  SearchCounters c;
  const Plan out = postProcessPlan(s.space, s.instance.start, in, c);
  ASSERT_EQ(out.moves.size(), 2u);
  EXPECT_EQ(out.moves[0].object, A);
  EXPECT_EQ(out.moves[0].from, 0);
  EXPECT_EQ(out.moves[0].to, 7);
  EXPECT_TRUE(s.space.checkPlan(s.instance, out));
  EXPECT_EQ(c.queries, 1u);
}

TEST(PlanPostprocess, KeepsOrderWhenAMoveInBetweenConflicts) {
  FakeScene s = open();
  // B's path crosses pose 7, where A would be if its second move came first.
  s.space.addPath(B, 1, 6, {7});
  const Plan in = aBThenA(s);
  SearchCounters c;
  const Plan out = postProcessPlan(s.space, s.instance.start, in, c);
  ASSERT_EQ(out.moves.size(), 3u);
  EXPECT_TRUE(s.space.checkPlan(s.instance, out));
}

TEST(PlanPostprocess, KeepsBothMovesWhenNoDirectMoveExists) {
  FakeScene s = open();
  s.space.addPath(A, 0, 7, {1});  // the direct path crosses B
  s.instance.goal = Arrangement({7, 1});
  const Plan in = planOf({moveOf(s.space, A, 0, 5), moveOf(s.space, A, 5, 7)});
  SearchCounters c;
  const Plan out = postProcessPlan(s.space, s.instance.start, in, c);
  ASSERT_EQ(out.moves.size(), 2u);
  EXPECT_TRUE(s.space.checkPlan(s.instance, out));
}

TEST(PlanPostprocess, DropsMovesThatReturnAnObject) {
  FakeScene s = open();
  s.instance.goal = Arrangement({0, 4});
  const Plan in =
      planOf({moveOf(s.space, A, 0, 5), moveOf(s.space, B, 1, 4), moveOf(s.space, A, 5, 0)});
  SearchCounters c;
  const Plan out = postProcessPlan(s.space, s.instance.start, in, c);
  ASSERT_EQ(out.moves.size(), 1u);
  EXPECT_EQ(out.moves[0].object, B);
  EXPECT_TRUE(s.space.checkPlan(s.instance, out));
  EXPECT_EQ(c.queries, 0u);
}

TEST(PlanPostprocess, StopsWithTheTerminationAndKeepsAnExecutablePlan) {
  FakeScene s = open();
  const Plan in = aBThenA(s);
  SearchCounters c;
  Termination spent = Termination::afterWork(1);
  spent.count();
  ASSERT_TRUE(spent.shouldStop());
  const Plan out = postProcessPlan(s.space, s.instance.start, in, c, spent);
  ASSERT_EQ(out.moves.size(), 3u);  // unchanged: the merge of A's moves is not tried
  EXPECT_TRUE(s.space.checkPlan(s.instance, out));
  EXPECT_EQ(c.queries, 0u);
}

TEST(PlanPostprocess, RejectsAPlanThatDoesNotStartHere) {
  FakeScene s = open();
  const Plan in = planOf({moveOf(s.space, A, 3, 5)});
  SearchCounters c;
  EXPECT_THROW(postProcessPlan(s.space, s.instance.start, in, c), Error);
}

// B's every path from its start passes pose 9, A's goal, so A must wait somewhere until B has
// gone; the plan parks A twice (5, then 6) and B once. One wait for A at a pose no move in
// between touches, and B's stay at its start instead of its park, leave the three moves needed.
TEST(ReselectWaits, TwoBuffersBecomeOneAndAStayReplacesAPark) {
  FakeScene s = open();
  s.space.setRule([](ObjectId o, PoseId a, PoseId b) {
    if (o == B && (a == 1 || b == 1)) return std::vector<FakeSpace::Path>{{{9}, 1.0}};
    return std::vector<FakeSpace::Path>{{{}, 1.0}};
  });
  s.instance.goal = Arrangement({9, 0});
  std::vector<Move> moves = {moveOf(s.space, A, 0, 5), moveOf(s.space, B, 1, 3),
                             moveOf(s.space, A, 5, 6), moveOf(s.space, B, 3, 0),
                             moveOf(s.space, A, 6, 9)};
  ASSERT_TRUE(s.space.checkPlan(s.instance, planOf(moves)));
  SearchCounters c;
  EXPECT_TRUE(reselectWaits(s.space, s.instance.start, moves, Termination::never(), c));
  ASSERT_EQ(moves.size(), 3u);
  EXPECT_TRUE(s.space.checkPlan(s.instance, planOf(moves)));
  EXPECT_EQ(moves[0].object, A);
  EXPECT_NE(moves[0].to, 9);  // A cannot go to its goal before B has left pose 1
  EXPECT_EQ(moves[1].object, B);
  EXPECT_EQ(moves[1].from, 1);
  EXPECT_EQ(moves[1].to, 0);
  EXPECT_GT(c.queries, 0u);
  // Nothing more applies: a second call changes nothing.
  EXPECT_FALSE(reselectWaits(s.space, s.instance.start, moves, Termination::never(), c));
}

// Going to its goal at once needs B's move planned again the long way.
TEST(ReselectWaits, PlansAMoveInBetweenAgainAroundTheWait) {
  FakeScene s = open();
  std::vector<Move> moves = aParksWhileBTakesTheShortWay(s);
  ASSERT_TRUE(s.space.checkPlan(s.instance, planOf(moves)));
  SearchCounters c;
  EXPECT_TRUE(reselectWaits(s.space, s.instance.start, moves, Termination::never(), c));
  ASSERT_EQ(moves.size(), 2u);
  EXPECT_TRUE(s.space.checkPlan(s.instance, planOf(moves)));
  EXPECT_EQ(moves[0].to, 2);
  EXPECT_EQ(moves[1].grasp, 1);  // the long way
}

// With replanning not allowed, the touched wait is not taken and the plan stays as it was.
TEST(ReselectWaits, KeepsThePlanWhenTheMovesInBetweenMayNotBePlannedAgain) {
  FakeScene s = open();
  std::vector<Move> moves = aParksWhileBTakesTheShortWay(s);
  SearchCounters c;
  WaitReselection none;
  none.replans = 0;
  EXPECT_FALSE(reselectWaits(s.space, s.instance.start, moves, Termination::never(), c, none));
  EXPECT_EQ(moves.size(), 3u);
}

// A parks and comes back to its start while B passes: the stay at the start is the one wait,
// and it is taken only if B's move can be planned around A (here it cannot).
TEST(ReselectWaits, AnObjectThatReturnsStaysOnlyIfTheMovesInBetweenMissIt) {
  FakeScene s = open();
  s.space.addPath(B, 1, 4, {0});
  s.instance.goal = Arrangement({0, 4});
  std::vector<Move> moves = {moveOf(s.space, A, 0, 5), moveOf(s.space, B, 1, 4),
                             moveOf(s.space, A, 5, 0)};
  SearchCounters c;
  EXPECT_FALSE(reselectWaits(s.space, s.instance.start, moves, Termination::never(), c));
  EXPECT_EQ(moves.size(), 3u);
  EXPECT_TRUE(s.space.checkPlan(s.instance, planOf(moves)));
  s.space.addPath(B, 1, 4, {}, 2.0);
  EXPECT_TRUE(reselectWaits(s.space, s.instance.start, moves, Termination::never(), c));
  ASSERT_EQ(moves.size(), 1u);
  EXPECT_TRUE(s.space.checkPlan(s.instance, planOf(moves)));
}

// Detours removed: on long pick-and-place plans of cluttered fields, where an object steps
// aside from a pose and comes back, what made it step aside runs before it got there; the plan
// stays valid and never grows, and on some field it loses moves.
TEST(PlanPostProcess, DetoursGoWhenWhatCausedThemRunsEarlier) {
  std::size_t shortened = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const PlanarProblem p = planarClutteredField(7, seed);
    PlanarSpace space(p.scene);
    PickPlace pp(space);
    BiRRTOptions options;
    options.postProcess = false;
    BiRRT birrt(space, pp, seed, options);
    ASSERT_EQ(birrt.solve(p.instance, Termination::afterSeconds(60)),
              PlannerStatus::ExactSolution);
    std::vector<Move> moves = birrt.plan().moves;
    SearchCounters counters;
    const bool changed =
        removeDetours(space, p.instance.start, moves, Termination::never(), counters);
    EXPECT_EQ(space.checkPlan(p.instance, Plan{moves}), std::nullopt) << "seed " << seed;
    EXPECT_LE(moves.size(), birrt.plan().moves.size()) << "seed " << seed;
    EXPECT_EQ(changed, moves.size() < birrt.plan().moves.size()) << "seed " << seed;
    shortened += changed;
  }
  EXPECT_GT(shortened, 0u);
}
