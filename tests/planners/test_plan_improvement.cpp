#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "rearrange/planners/birrt.hpp"
#include "rearrange/planners/method_factory.hpp"
#include "rearrange/planners/plan_improvement.hpp"
#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/move_reference.hpp"
#include "rearrange/primitives/pick_place.hpp"
#include "rearrange/space/planar_scenes.hpp"
#include "rearrange/space/planar_space.hpp"

using namespace rearrange;

namespace {

constexpr double kUntilConverged = std::numeric_limits<double>::infinity();

// A long plan of `p`: Bi-RRT with pick-and-place, whose random buffers move objects often.
Plan longPlan(PlanarSpace& space, const PlanarProblem& p, std::uint64_t seed) {
  PickPlace pp(space);
  BiRRTOptions options;
  options.postProcess = false;
  BiRRT birrt(space, pp, seed, options);
  EXPECT_EQ(birrt.solve(p.instance, Termination::afterSeconds(60)), PlannerStatus::ExactSolution);
  return birrt.plan();
}

Plan improved(PlanarSpace& space, const PlanarProblem& p, const Plan& plan, std::uint64_t seed,
              ImproveReport& report) {
  FMRS fmrs(space);
  Rng rng(seed);
  ImproveOptions options;
  options.seconds = kUntilConverged;
  return improvePlan(space, fmrs, p.instance.start, plan, rng, options, Termination::never(),
                     report);
}

double pathLength(const Plan& plan) {
  double length = 0.0;
  for (const Move& m : plan.moves)
    for (const JointPath* path : {&m.transitIn, &m.transfer, &m.transitOut})
      for (std::size_t i = 0; i + 1 < path->size(); ++i)
        length += ((*path)[i + 1] - (*path)[i]).norm();
  return length;
}

}  // namespace

// Trading two objects in a dead-end corridor takes four moves (each object out and in again);
// random pick-and-place plans take more, and their improvement must reach the four.
TEST(PlanImprovement, ReachesTheFourMovesOfTheCorridorSwap) {
  const PlanarProblem p = planarCorridorSwap();
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    PlanarSpace space(p.scene);
    const Plan first = longPlan(space, p, seed);
    ImproveReport report;
    const Plan out = improved(space, p, first, seed, report);
    EXPECT_EQ(out.moves.size(), 4u) << "seed " << seed << ", first solution "
                                    << first.moves.size() << " moves";
    EXPECT_EQ(space.checkPlan(p.instance, out), std::nullopt) << "seed " << seed;
  }
}

// Rotating k objects in a dead-end corridor takes 2k moves: every object must leave it before
// the one at the mouth reaches the deep end, and come back.
TEST(PlanImprovement, ReachesTheTwoKMovesOfTheCorridorCycle) {
  for (int k : {3, 4}) {
    const PlanarProblem p = planarCorridorCycle(k);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      PlanarSpace space(p.scene);
      const Plan first = longPlan(space, p, seed);
      ImproveReport report;
      const Plan out = improved(space, p, first, seed, report);
      EXPECT_EQ(out.moves.size(), static_cast<std::size_t>(2 * k))
          << "k " << k << " seed " << seed << ", first solution " << first.moves.size();
      EXPECT_EQ(space.checkPlan(p.instance, out), std::nullopt) << "k " << k << " seed " << seed;
    }
  }
}

// The motion shortcuts drop waypoints, shorten the gripper's path and keep the plan valid.
TEST(PlanImprovement, MotionShortcutsShortenPathsAndKeepThePlanValid) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const PlanarProblem p = planarClutteredField(5, seed);
    PlanarSpace space(p.scene);
    FMRS fmrs(space);
    BiRRT birrt(space, fmrs, seed);
    ASSERT_EQ(birrt.solve(p.instance, Termination::afterSeconds(60)),
              PlannerStatus::ExactSolution);
    ImproveReport report;
    const Plan out = improved(space, p, birrt.plan(), seed, report);
    EXPECT_GT(report.waypointsRemoved, 0u) << "seed " << seed;
    EXPECT_LE(out.moves.size(), birrt.plan().moves.size());
    EXPECT_LT(pathLength(out), pathLength(birrt.plan())) << "seed " << seed;
    EXPECT_EQ(space.checkPlan(p.instance, out), std::nullopt) << "seed " << seed;
    for (const Move& m : out.moves) {
      // The approach edges stay: every segment still ends where it did.
      ASSERT_GE(m.transitIn.size(), 2u);
      EXPECT_EQ(m.transitIn.back(), space.graspConfiguration(m.from, m.grasp));
    }
  }
}

// The transit between two moves no longer passes home: it goes from one place to the next pick,
// each joined transit no longer than the two through home, and the plan stays valid; the last
// move still ends at home, and a join that breaks the chain is refused by the check.
TEST(PlanImprovement, TransitsBetweenMovesAreJoinedWithoutTheDetourHome) {
  const PlanarProblem p = planarClutteredField(5, 2);
  PlanarSpace space(p.scene);
  FMRS fmrs(space);
  BiRRT birrt(space, fmrs, 2);
  ASSERT_EQ(birrt.solve(p.instance, Termination::afterSeconds(60)), PlannerStatus::ExactSolution);
  ASSERT_GE(birrt.plan().moves.size(), 2u);
  ImproveReport report;
  Rng rng(2);
  std::vector<Move> moves = birrt.plan().moves;
  ImproveOptions options;
  shortcutMotions(space, p.instance.start, moves, rng, options, Termination::never(), report);
  const Plan through{moves};
  joinTransits(space, p.instance.start, moves, rng, options, Termination::never(), report);
  const Plan joined{moves};
  EXPECT_EQ(space.checkPlan(p.instance, joined), std::nullopt);
  const Eigen::VectorXd home = space.home();
  std::size_t skipping = moves.size();  // the first move whose transit-out skips home
  for (std::size_t m = 0; m + 1 < moves.size(); ++m) {
    EXPECT_EQ(moves[m].transitOut.back(), moves[m + 1].transitIn.front());
    if (moves[m].transitOut.back() != home && skipping == moves.size()) skipping = m;
  }
  ASSERT_LT(skipping, moves.size()) << "no transit joined";
  EXPECT_EQ(moves.back().transitOut.back(), home);
  EXPECT_LT(pathLength(joined), pathLength(through));
  Plan broken = joined;
  broken.moves[skipping + 1].transitIn.front() = home;
  EXPECT_NE(space.checkPlan(p.instance, broken), std::nullopt);
}

// Random restarts: spans of the plan drawn again by the caller are shortcut too, and the plan of
// fewest moves is kept; with the same first solution, never more moves than without restarts.
// The draws stop after the patience, or at once when the plan moves only the objects away from
// their goal.
TEST(PlanImprovement, RestartsKeepThePlanOfFewestMoves) {
  for (const PlanarProblem& p : {planarCorridorCycle(3), planarClutteredField(6, 3)}) {
    const std::size_t displaced = p.instance.start.differingObjects(p.instance.goal).size();
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      PlanarSpace space(p.scene);
      const Plan first = longPlan(space, p, seed);
      ImproveReport alone;
      const Plan without = improved(space, p, first, seed, alone);
      std::uint64_t drawn = 0;
      const DrawSolution draw = [&](const Arrangement& from, const Arrangement& to,
                                    const Termination&) -> std::optional<Plan> {
        return longPlan(space, {p.scene, Instance{p.instance.objectTypes, from, to}},
                        100 * seed + ++drawn);
      };
      FMRS fmrs(space);
      Rng rng(seed);
      ImproveOptions options;
      options.seconds = kUntilConverged;
      options.restartPatience = 5;
      ImproveReport report;
      const Plan with = improvePlan(space, fmrs, p.instance.start, first, rng, options,
                                    Termination::never(), report, draw);
      EXPECT_EQ(space.checkPlan(p.instance, with), std::nullopt) << "seed " << seed;
      EXPECT_LE(with.moves.size(), without.moves.size()) << "seed " << seed;
      EXPECT_EQ(report.restarts, drawn);
      if (without.moves.size() == displaced)
        EXPECT_EQ(drawn, 0u) << "seed " << seed;
      else  // each draw that gave fewer moves restarts the patience
        EXPECT_GE(drawn, options.restartPatience + report.restartsTaken) << "seed " << seed;
    }
  }
}

// The improvement stops when told to and still returns a valid plan.
TEST(PlanImprovement, AStoppedImprovementReturnsAValidPlan) {
  const PlanarProblem p = planarCorridorCycle(4);
  PlanarSpace space(p.scene);
  const Plan first = longPlan(space, p, 2);
  FMRS fmrs(space);
  Rng rng(2);
  ImproveOptions options;
  options.seconds = kUntilConverged;
  ImproveReport report;
  const Plan out = improvePlan(space, fmrs, p.instance.start, first, rng, options,
                               Termination::afterWork(0), report);
  EXPECT_EQ(out.moves.size(), first.moves.size());
  EXPECT_EQ(report.shortcutsTried, 0u);
  EXPECT_EQ(space.checkPlan(p.instance, out), std::nullopt);
}

// Every method built by the factory improves its first solution when asked, and reports both.
TEST(PlanImprovement, MethodsReportTheFirstSolutionBesideTheImprovedOne) {
  const PlanarProblem p = planarCorridorCycle(3);
  PlanarSpace space(p.scene);
  MethodOptions options;
  options.improve.seconds = kUntilConverged;
  const std::unique_ptr<TaskPlanner> planner = makeMethod("birrt-pp", space, 3, options);
  ASSERT_EQ(planner->solve(p.instance, Termination::afterSeconds(60)),
            PlannerStatus::ExactSolution);
  const PlannerData data = planner->data();
  EXPECT_GE(data.firstSolutionMoves, planner->plan().moves.size());
  EXPECT_EQ(planner->plan().moves.size(), 6u);
  EXPECT_GT(data.firstSolutionSeconds, 0.0);
  EXPECT_GE(data.improveSeconds, 0.0);
  EXPECT_EQ(space.checkPlan(p.instance, planner->plan()), std::nullopt);
}

// The reference of the corridor cycle: all k objects move, and the constraint graph of their
// first MCR moves is one cycle that one buffered object breaks.
TEST(PlanImprovement, MoveReferenceOfTheCorridorCycle) {
  for (int k : {2, 3, 5}) {
    const PlanarProblem p = planarCorridorCycle(k);
    PlanarSpace space(p.scene);
    const StartConstraints constraints = startConstraints(space, p.instance);
    ASSERT_TRUE(constraints.allFound());
    const MoveReference reference = moveReference(constraints);
    EXPECT_EQ(reference.displaced, static_cast<std::size_t>(k));
    EXPECT_TRUE(reference.buffered.exact);
    EXPECT_GE(reference.buffered.objects.size(), 1u);
    EXPECT_LE(reference.moves(), static_cast<std::size_t>(2 * k));
  }
}
