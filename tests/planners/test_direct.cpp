#include <gtest/gtest.h>

#include "rearrange/planners/direct.hpp"
#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/mrs.hpp"
#include "support/fake_scenes.hpp"

using namespace rearrange;
using namespace rearrange::testing;

TEST(Direct, SolvesFig2WithEitherMonotoneSolver) {
  FakeScene s = fig2();
  MRS mrs(s.space);
  FMRS fmrs(s.space);
  for (Primitive* p : std::vector<Primitive*>{&mrs, &fmrs}) {
    Direct direct(s.space, *p);
    EXPECT_EQ(direct.name(), p->name());
    ASSERT_EQ(direct.solve(s.instance, Termination::never()), PlannerStatus::ExactSolution);
    EXPECT_TRUE(s.space.checkPlan(s.instance, direct.plan()));
    EXPECT_EQ(direct.plan().moves.size(), 4u);
    EXPECT_EQ(direct.data().primitiveCalls, 1u);
    EXPECT_GE(direct.data().queries, 4u);
    direct.clear();
    EXPECT_TRUE(direct.plan().moves.empty());
    EXPECT_EQ(direct.data().primitiveCalls, 0u);
  }
}

TEST(Direct, MrsFailsOnTheCorridorSwapRatherThanTimingOut) {
  FakeScene s = corridorSwap();
  MRS mrs(s.space);
  Direct direct(s.space, mrs);
  EXPECT_EQ(direct.solve(s.instance, Termination::afterSeconds(60)), PlannerStatus::Failure);
  EXPECT_TRUE(direct.plan().moves.empty());
}

TEST(Direct, ReportsTimeoutWhenCut) {
  FakeScene s = fig2();
  MRS mrs(s.space);
  Direct direct(s.space, mrs);
  EXPECT_EQ(direct.solve(s.instance, Termination::afterWork(2)), PlannerStatus::Timeout);
}

TEST(Direct, ChecksStartAndGoal) {
  FakeScene s = fig2();
  MRS mrs(s.space);
  Direct direct(s.space, mrs);
  Instance bad = s.instance;
  bad.start[B] = bad.start[A];
  EXPECT_EQ(direct.solve(bad, Termination::never()), PlannerStatus::InvalidStart);
  bad = s.instance;
  bad.goal[C] = 99;
  EXPECT_EQ(direct.solve(bad, Termination::never()), PlannerStatus::InvalidGoal);
  bad = s.instance;
  bad.goal = Arrangement({4, 5});
  EXPECT_THROW(direct.solve(bad, Termination::never()), Error);
}
