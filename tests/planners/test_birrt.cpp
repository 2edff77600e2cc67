#include <gtest/gtest.h>

#include "rearrange/planners/birrt.hpp"
#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/mrs.hpp"
#include "rearrange/primitives/pick_place.hpp"
#include "support/fake_scenes.hpp"

using namespace rearrange;
using namespace rearrange::testing;

namespace {

std::vector<std::tuple<ObjectId, PoseId, PoseId, GraspId>> summary(const Plan& plan) {
  std::vector<std::tuple<ObjectId, PoseId, PoseId, GraspId>> out;
  for (const Move& m : plan.moves) out.emplace_back(m.object, m.from, m.to, m.grasp);
  return out;
}

}  // namespace

TEST(BiRRT, SolvesTheCorridorSwapWithEveryPrimitive) {
  FakeScene s = corridorSwap();
  PickPlace pp(s.space);
  MRS mrs(s.space);
  FMRS fmrs(s.space);
  for (Primitive* p : std::vector<Primitive*>{&pp, &mrs, &fmrs}) {
    BiRRT planner(s.space, *p, 7);
    EXPECT_EQ(planner.name(), "birrt-" + p->name());
    ASSERT_EQ(planner.solve(s.instance, Termination::afterWork(20000)),
              PlannerStatus::ExactSolution)
        << p->name();
    EXPECT_TRUE(s.space.checkPlan(s.instance, planner.plan())) << p->name();
    EXPECT_EQ(planner.plan().moves.size(), 4u) << p->name();  // the shortest solution
    const PlannerData d = planner.data();
    EXPECT_GE(d.startTreeSize, 1u);
    EXPECT_GE(d.goalTreeSize, 1u);
    EXPECT_GE(d.primitiveCalls, 1u);
    EXPECT_GT(d.queries, 0u);
    EXPECT_GT(d.primitiveSeconds, 0.0);
  }
}

TEST(BiRRT, MonotoneInstanceIsSolvedByTheFirstDirectTry) {
  FakeScene s = fig2();
  FMRS fmrs(s.space);
  BiRRT planner(s.space, fmrs, 1);
  ASSERT_EQ(planner.solve(s.instance, Termination::never()), PlannerStatus::ExactSolution);
  EXPECT_EQ(planner.data().iterations, 0u);
  EXPECT_EQ(planner.data().primitiveCalls, 1u);
  EXPECT_TRUE(s.space.checkPlan(s.instance, planner.plan()));
}

TEST(BiRRT, SameSeedAndWorkCapGiveTheSamePlan) {
  FakeScene s = corridorSwap();
  PickPlace pp(s.space);
  BiRRTOptions options;
  options.postProcess = false;  // compare the raw tree paths
  BiRRT a(s.space, pp, 42, options), b(s.space, pp, 42, options);
  ASSERT_EQ(a.solve(s.instance, Termination::afterWork(5000)), PlannerStatus::ExactSolution);
  ASSERT_EQ(b.solve(s.instance, Termination::afterWork(5000)), PlannerStatus::ExactSolution);
  EXPECT_EQ(summary(a.plan()), summary(b.plan()));
  EXPECT_EQ(a.data().iterations, b.data().iterations);
  // Solving again after clear() repeats the run.
  const auto first = summary(a.plan());
  a.clear();
  EXPECT_TRUE(a.plan().moves.empty());
  EXPECT_EQ(a.data().startTreeSize, 0u);
  ASSERT_EQ(a.solve(s.instance, Termination::afterWork(5000)), PlannerStatus::ExactSolution);
  EXPECT_EQ(summary(a.plan()), first);
}

TEST(BiRRT, TimesOutOnAnUnsolvableInstance) {
  FakeScene s = corridorSwap();
  s.space.setRule([](ObjectId, PoseId, PoseId) {
    // Nothing may move at all.
    return std::vector<FakeSpace::Path>{{{0, 1, 2, 3}, 1.0}};
  });
  PickPlace pp(s.space);
  BiRRT planner(s.space, pp, 3);
  const Termination t = Termination::afterWork(300);
  EXPECT_EQ(planner.solve(s.instance, t), PlannerStatus::Timeout);
  EXPECT_TRUE(planner.plan().moves.empty());
  EXPECT_GT(planner.data().iterations, 0u);
  EXPECT_GE(t.work(), 300u);
}

TEST(BiRRT, ChecksStartAndGoal) {
  FakeScene s = corridorSwap();
  PickPlace pp(s.space);
  BiRRT planner(s.space, pp, 3);
  Instance bad = s.instance;
  bad.goal = Arrangement({2, 2});
  EXPECT_EQ(planner.solve(bad, Termination::never()), PlannerStatus::InvalidGoal);
  bad.start = Arrangement({3, 3});
  EXPECT_EQ(planner.solve(bad, Termination::never()), PlannerStatus::InvalidStart);
}
