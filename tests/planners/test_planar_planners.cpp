#include <gtest/gtest.h>

#include <memory>

#include "rearrange/planners/arrangement_prm.hpp"
#include "rearrange/planners/birrt.hpp"
#include "rearrange/planners/direct.hpp"
#include "rearrange/planners/method_factory.hpp"
#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/move_check.hpp"
#include "rearrange/primitives/mrs.hpp"
#include "rearrange/primitives/pick_place.hpp"
#include "rearrange/space/planar_scenes.hpp"

using namespace rearrange;

namespace {

// True iff some object can move somewhere from `a` (else no plan can leave or reach `a`).
bool someMoveFeasible(PlanarSpace& space, const Instance& instance, const Arrangement& a) {
  SearchCounters counters;
  for (ObjectId o = 0; o < static_cast<ObjectId>(a.size()); ++o)
    for (PoseId q : space.reachablePoses(instance.objectTypes[o]))
      if (q != a[o] && feasibleMoveIn(space, a, o, q, Termination::never(), counters).found)
        return true;
  return false;
}

// Non-monotone planar instances: the corridor swap, and cluttered fields that mRS proves
// non-monotone (skipping those whose start or goal admits no move at all).
std::vector<PlanarProblem> nonMonotone() {
  std::vector<PlanarProblem> out{planarCorridorSwap()};
  for (std::uint64_t seed = 1; seed <= 40 && out.size() < 3; ++seed) {
    PlanarProblem p = planarClutteredField(4, seed);
    PlanarSpace space(p.scene);
    MRS mrs(space);
    Direct direct(space, mrs);
    if (direct.solve(p.instance, Termination::afterWork(200000)) == PlannerStatus::Failure &&
        someMoveFeasible(space, p.instance, p.instance.start) &&
        someMoveFeasible(space, p.instance, p.instance.goal))
      out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

TEST(PlanarPlanners, StandaloneMrsFailsOnTheCorridorSwap) {
  const PlanarProblem p = planarCorridorSwap();
  PlanarSpace space(p.scene);
  MRS mrs(space);
  Direct direct(space, mrs);
  EXPECT_EQ(direct.solve(p.instance, Termination::afterSeconds(60)), PlannerStatus::Failure);
}

TEST(PlanarPlanners, BiRRTWithEveryPrimitiveAndPrmFmrsSolveNonMonotoneInstances) {
  const std::vector<PlanarProblem> problems = nonMonotone();
  ASSERT_GE(problems.size(), 2u);
  for (const PlanarProblem& p : problems) {
    PlanarSpace space(p.scene);
    for (const std::string name : {"pp", "mrs", "fmrs", "buffer-alloc"}) {
      const std::unique_ptr<Primitive> prim = makePrimitive(name, space);
      BiRRT planner(space, *prim, 11);
      ASSERT_EQ(planner.solve(p.instance, Termination::afterWork(100000)),
                PlannerStatus::ExactSolution)
          << planner.name();
      EXPECT_EQ(space.checkPlan(p.instance, planner.plan()), std::nullopt) << planner.name();
      // Non-monotone: some object moves more than once.
      EXPECT_GT(planner.plan().moves.size(),
                p.instance.start.differingObjects(p.instance.goal).size());
    }
    FMRS fmrs(space);
    ArrangementPRM prm(space, fmrs, 11);
    ASSERT_EQ(prm.solve(p.instance, Termination::afterWork(100000)), PlannerStatus::ExactSolution);
    EXPECT_EQ(space.checkPlan(p.instance, prm.plan()), std::nullopt);
  }
}

TEST(PlanarPlanners, BiRRTWithFmrsSolvesCorridorCyclesThatStandaloneFmrsFails) {
  for (int k : {2, 3}) {
    const PlanarProblem p = planarCorridorCycle(k);
    PlanarSpace space(p.scene);
    FMRS fmrs(space);
    Direct direct(space, fmrs);
    EXPECT_EQ(direct.solve(p.instance, Termination::never()), PlannerStatus::Failure) << k;
    BiRRT planner(space, fmrs, 5);
    ASSERT_EQ(planner.solve(p.instance, Termination::afterWork(20000)),
              PlannerStatus::ExactSolution)
        << "k=" << k;
    EXPECT_EQ(space.checkPlan(p.instance, planner.plan()), std::nullopt) << "k=" << k;
    EXPECT_GT(planner.plan().moves.size(), static_cast<std::size_t>(k)) << "k=" << k;
  }
}

TEST(PlanarPlanners, SameSeedAndWorkCapGiveTheIdenticalPlan) {
  // Bi-RRT with pick-and-place on a cluttered non-monotone field needs many random samples.
  const PlanarProblem p = nonMonotone().back();
  std::vector<Plan> plans;
  for (int run = 0; run < 2; ++run) {
    PlanarSpace space(p.scene);  // a fresh label cache each time
    PickPlace pp(space);
    BiRRT planner(space, pp, 2024);
    ASSERT_EQ(planner.solve(p.instance, Termination::afterWork(100000)),
              PlannerStatus::ExactSolution);
    plans.push_back(planner.plan());
  }
  ASSERT_EQ(plans[0].moves.size(), plans[1].moves.size());
  for (std::size_t i = 0; i < plans[0].moves.size(); ++i) {
    const Move &a = plans[0].moves[i], &b = plans[1].moves[i];
    EXPECT_EQ(a.object, b.object);
    EXPECT_EQ(a.from, b.from);
    EXPECT_EQ(a.to, b.to);
    EXPECT_EQ(a.grasp, b.grasp);
    EXPECT_EQ(a.transfer, b.transfer);
    EXPECT_EQ(a.transitIn, b.transitIn);
    EXPECT_EQ(a.transitOut, b.transitOut);
  }
}

TEST(PlanarPlanners, InvalidEndpointsAreReported) {
  const PlanarProblem p = planarCorridorSwap();
  PlanarSpace space(p.scene);
  PickPlace pp(space);
  BiRRT planner(space, pp, 1);
  Instance bad = p.instance;
  bad.start[1] = bad.start[0];
  EXPECT_EQ(planner.solve(bad, Termination::never()), PlannerStatus::InvalidStart);
}
