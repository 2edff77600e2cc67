#include <gtest/gtest.h>

#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/mrs.hpp"
#include "rearrange/primitives/pick_place.hpp"
#include "rearrange/space/planar_scenes.hpp"

using namespace rearrange;

namespace {

Plan planOf(const ExtendResult& r) {
  Plan p;
  p.append(r.moves);
  return p;
}

// The first open-field instance with `k` objects, from seed 1 on, that mRS solves.
PlanarProblem monotoneOpenField(int k) {
  for (std::uint64_t seed = 1;; ++seed) {
    PlanarProblem p = planarOpenField(k, seed);
    PlanarSpace space(p.scene);
    MRS mrs(space);
    if (mrs.extend(p.instance.start, p.instance.goal, false, Termination::afterWork(20000))
            .complete)
      return p;
  }
}

}  // namespace

TEST(PlanarPrimitives, MrsProvesTheCorridorSwapNonMonotone) {
  const PlanarProblem p = planarCorridorSwap();
  PlanarSpace space(p.scene);
  MRS mrs(space);
  const ExtendResult r = mrs.extend(p.instance.start, p.instance.goal, false, Termination::never());
  EXPECT_FALSE(r.complete);
  EXPECT_FALSE(r.stopped);
  EXPECT_TRUE(r.moves.empty());
  FMRS fmrs(space);
  EXPECT_FALSE(
      fmrs.extend(p.instance.start, p.instance.goal, false, Termination::never()).complete);
}

TEST(PlanarPrimitives, PartialFmrsMakesProgressOnOneCycleWhereStandaloneFails) {
  for (int k : {2, 3}) {
    const PlanarProblem p = planarCorridorCycle(k);
    PlanarSpace space(p.scene);
    FMRS fmrs(space);
    const ExtendResult standalone =
        fmrs.extend(p.instance.start, p.instance.goal, false, Termination::never());
    EXPECT_FALSE(standalone.complete) << "k=" << k;
    EXPECT_FALSE(standalone.stopped) << "k=" << k;
    EXPECT_TRUE(standalone.moves.empty()) << "k=" << k;
    // The whole problem is one coupled component, where Alg. 4 alone moves nothing.
    ASSERT_EQ(fmrs.lastReport().coupledComponents.size(), 1u) << "k=" << k;
    EXPECT_EQ(fmrs.lastReport().coupledComponents[0].size(), static_cast<std::size_t>(k));

    // Partial calls from where the last one stopped: each moves something, and they finish.
    Plan plan;
    Arrangement at = p.instance.start;
    for (int call = 0; call < k && at != p.instance.goal; ++call) {
      const ExtendResult r = fmrs.extend(at, p.instance.goal, true, Termination::never());
      ASSERT_FALSE(r.moves.empty()) << "k=" << k << " call " << call;
      // Every target is occupied at the start: the first move parks an object.
      if (call == 0) {
        EXPECT_FALSE(fmrs.lastReport().parked.empty()) << "k=" << k;
      }
      EXPECT_EQ(r.complete, r.reached == p.instance.goal);
      Instance part{p.instance.objectTypes, at, r.reached};
      EXPECT_EQ(space.checkPlan(part, planOf(r)), std::nullopt) << "k=" << k << " call " << call;
      plan.append(r.moves);
      at = r.reached;
    }
    EXPECT_EQ(at, p.instance.goal) << "k=" << k;
    EXPECT_EQ(space.checkPlan(p.instance, plan), std::nullopt) << "k=" << k;
    // Non-monotone: every object leaves the corridor before the deep end is filled.
    EXPECT_GE(plan.moves.size(), static_cast<std::size_t>(2 * k)) << "k=" << k;
  }
}

TEST(PlanarPrimitives, MrsAndFmrsAgreeOnMonotoneOpenFields) {
  for (int k : {3, 5}) {
    const PlanarProblem p = monotoneOpenField(k);
    PlanarSpace space(p.scene);
    MRS mrs(space);
    FMRS fmrs(space);
    const ExtendResult m =
        mrs.extend(p.instance.start, p.instance.goal, false, Termination::never());
    ASSERT_TRUE(m.complete);
    EXPECT_EQ(space.checkPlan(p.instance, planOf(m)), std::nullopt);
    EXPECT_EQ(m.moves.size(), p.instance.start.differingObjects(p.instance.goal).size());
    const ExtendResult f =
        fmrs.extend(p.instance.start, p.instance.goal, true, Termination::never());
    // fmRS is incomplete; when it solves, its plan is valid and monotone too.
    if (f.complete) {
      EXPECT_EQ(space.checkPlan(p.instance, planOf(f)), std::nullopt);
      EXPECT_EQ(f.moves.size(), m.moves.size());
    }
    // Partial moves are executable either way.
    Instance reached = p.instance;
    reached.goal = f.reached;
    EXPECT_EQ(space.checkPlan(reached, planOf(f)), std::nullopt);
  }
}

TEST(PlanarPrimitives, PartialPrimitivesReturnExecutableMoves) {
  const PlanarProblem p = planarClutteredField(6, 3);
  PlanarSpace space(p.scene);
  MRS mrs(space);
  FMRS fmrs(space);
  PickPlace pp(space);
  for (Primitive* prim : std::vector<Primitive*>{&pp, &mrs, &fmrs}) {
    const ExtendResult r =
        prim->extend(p.instance.start, p.instance.goal, true, Termination::afterWork(5000));
    Instance reached = p.instance;
    reached.goal = r.reached;
    EXPECT_EQ(space.checkPlan(reached, planOf(r)), std::nullopt) << prim->name();
    EXPECT_EQ(r.complete, r.reached == p.instance.goal);
  }
}
