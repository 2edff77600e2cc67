#include <gtest/gtest.h>

#include "rearrange/planners/arrangement_prm.hpp"
#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/mrs.hpp"
#include "support/fake_scenes.hpp"

using namespace rearrange;
using namespace rearrange::testing;

TEST(ArrangementPRM, SolvesTheCorridorSwap) {
  FakeScene s = corridorSwap();
  FMRS fmrs(s.space);
  MRS mrs(s.space);
  for (Primitive* p : std::vector<Primitive*>{&fmrs, &mrs}) {
    ArrangementPRM prm(s.space, *p, 5);
    EXPECT_EQ(prm.name(), "prm-" + p->name());
    ASSERT_EQ(prm.solve(s.instance, Termination::afterWork(20000)), PlannerStatus::ExactSolution);
    EXPECT_TRUE(s.space.checkPlan(s.instance, prm.plan()));
    EXPECT_EQ(prm.plan().moves.size(), 4u);
    EXPECT_GE(prm.data().startTreeSize, 3u);
    EXPECT_GT(prm.data().iterations, 0u);
  }
}

TEST(ArrangementPRM, ConnectsStartAndGoalDirectlyWhenMonotone) {
  FakeScene s = fig2();
  FMRS fmrs(s.space);
  ArrangementPRM prm(s.space, fmrs, 5);
  ASSERT_EQ(prm.solve(s.instance, Termination::never()), PlannerStatus::ExactSolution);
  EXPECT_EQ(prm.data().iterations, 0u);
  EXPECT_TRUE(s.space.checkPlan(s.instance, prm.plan()));
}

TEST(ArrangementPRM, SameSeedSamePlan) {
  FakeScene s = corridorSwap();
  FMRS fmrs(s.space);
  ArrangementPRMOptions o;
  o.neighbors = 2;
  o.postProcess = false;
  ArrangementPRM a(s.space, fmrs, 8, o), b(s.space, fmrs, 8, o);
  ASSERT_EQ(a.solve(s.instance, Termination::afterWork(20000)), PlannerStatus::ExactSolution);
  ASSERT_EQ(b.solve(s.instance, Termination::afterWork(20000)), PlannerStatus::ExactSolution);
  ASSERT_EQ(a.plan().moves.size(), b.plan().moves.size());
  for (std::size_t i = 0; i < a.plan().moves.size(); ++i) {
    EXPECT_EQ(a.plan().moves[i].object, b.plan().moves[i].object);
    EXPECT_EQ(a.plan().moves[i].to, b.plan().moves[i].to);
  }
  EXPECT_EQ(a.data().iterations, b.data().iterations);
}

TEST(ArrangementPRM, RejectsZeroNeighbours) {
  FakeScene s = fig2();
  FMRS fmrs(s.space);
  ArrangementPRMOptions o;
  o.neighbors = 0;
  EXPECT_THROW(ArrangementPRM(s.space, fmrs, 1, o), Error);
}
