// The PlanValidator on plans the planners made: plan files written by `rearrange solve` (mRS and
// fmRS on the 4-object tabletop example, BiRRT(fmRS) on the 4-object shelf and the non-monotone
// shelf swap) are replayed against their problem files with the validator built from the scene
// alone (arm::ArmWorld: robot, exact checker, home), and corrupted copies are rejected where
// the corruption is.
//
// The plans in tests/validate/data were made with
//   rearrange solve data/problems/<problem>.json --method <method> --seed 1 --vertices 300
//       --out tests/validate/data/<problem>.<method>.plan.json
// and must be remade when a problem file changes (their fingerprint would no longer match).

#include <gtest/gtest.h>

#include <string>

#include "rearrange/arm/arm_world.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/validate/plan_validator.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::validate {
namespace {

struct Solved {
  world::Problem problem;
  world::PlanFile file;
  std::shared_ptr<const arm::ArmWorld> armWorld;
  std::optional<PlanValidator> validator;

  Solved(const std::string& problemName, const std::string& method)
      : problem(world::Problem::load(std::string(REARRANGE_DATA_DIR) + "/problems/" + problemName +
                                     ".json")),
        file(world::readPlan(std::string(REARRANGE_TEST_DIR) + "/validate/data/" + problemName +
                             "." + method + ".plan.json")),
        armWorld(arm::ArmWorld::load(problem.scene->source)) {
    validator.emplace(armWorld->scenePtr(), armWorld->exactChecker(), armWorld->home());
  }

  ValidationReport validate(const world::PlanFile& f) const {
    return validator->validate(problem, f);
  }
};

const Solved& solved(const std::string& problem, const std::string& method) {
  static std::map<std::string, std::unique_ptr<Solved>> loaded;
  auto& s = loaded[problem + " " + method];
  if (!s) s = std::make_unique<Solved>(problem, method);
  return *s;
}

Violation violationOf(const ValidationReport& report) {
  EXPECT_FALSE(report.valid()) << "the corrupted plan was accepted";
  return report.violation.value_or(Violation());
}

TEST(SolvedPlans, PlansOfTheMonotoneAndTaskPlannersAreValid) {
  for (const auto& [problem, method] :
       std::vector<std::pair<std::string, std::string>>{{"grid_tabletop_4", "mrs"},
                                                        {"grid_tabletop_4", "fmrs"},
                                                        {"grid_shelf_deep_4", "birrt-fmrs"},
                                                        {"shelf_nonmonotone_swap", "birrt-fmrs"}}) {
    const Solved& s = solved(problem, method);
    const ValidationReport report = s.validate(s.file);
    EXPECT_TRUE(report.valid()) << problem << " " << method << ": " << report.violation->message();
    EXPECT_EQ(report.movesChecked, s.file.plan.moves.size());
    EXPECT_GE(s.file.plan.moves.size(), s.problem.objects.size());
    EXPECT_GT(report.statesChecked, 1000 * s.file.plan.moves.size());
  }
}

TEST(SolvedPlans, TheDefaultStepChecksFinerThanThePlanner) {
  // Between two states the validator checks, no point of the arm or of a held object moves more
  // than sum_i R_i * maxJointStep (R_i: joint i's reach, ArmWorld::jointReach()); the planner
  // checks states `resolution` apart. The default must be well below.
  const Solved& s = solved("grid_shelf_deep_4", "birrt-fmrs");
  const double bound = s.armWorld->jointReach().sum() * ValidatorOptions().maxJointStep;
  EXPECT_LT(bound, 0.75 * s.armWorld->options().resolution) << bound << " m";
}

TEST(SolvedPlans, TheSwapMovesAnObjectThroughABufferPose) {
  // Non-monotone: some object is moved twice (to a buffer pose, then to its goal).
  const Solved& s = solved("shelf_nonmonotone_swap", "birrt-fmrs");
  std::map<ObjectId, int> moves;
  for (const Move& m : s.file.plan.moves) ++moves[m.object];
  EXPECT_TRUE(moves[0] >= 2 || moves[1] >= 2);
}

TEST(SolvedPlans, DroppingTheFirstMoveIsCaught) {
  const Solved& s = solved("grid_tabletop_4", "fmrs");
  world::PlanFile f = s.file;
  f.plan.moves.erase(f.plan.moves.begin());
  f.records.erase(f.records.begin());
  // Every later move picks its object at its start, so the first move's object stays at its
  // start: the replay ends with it away from its goal, or a later move runs into it or is placed
  // onto it. Either way the violation names it.
  const Violation v = violationOf(s.validate(f));
  EXPECT_NE(v.message().find("object '" + s.file.records[0].objectName + "'"), std::string::npos)
      << v.message();
}

TEST(SolvedPlans, ATransferWaypointPushedIntoTheTableIsCaught) {
  const Solved& s = solved("grid_tabletop_4", "mrs");
  world::PlanFile f = s.file;
  // The middle transfer waypoint of move 1 with the shoulder pitched by -0.6 rad: the arm swings
  // down into the table, itself or an object on the way there.
  JointPath& transfer = f.plan.moves[1].transfer;
  ASSERT_GE(transfer.size(), 3u);
  transfer[transfer.size() / 2][1] -= 0.6;
  const Violation v = violationOf(s.validate(f));
  EXPECT_EQ(v.move, 1) << v.message();
  EXPECT_EQ(v.segment, Segment::Transfer) << v.message();
  EXPECT_GE(v.step, 0) << v.message();
  // A collision (with the table, an object or the robot itself), not some other violation.
  EXPECT_TRUE(v.reason.find("collides") != std::string::npos ||
              v.reason.find("collision") != std::string::npos)
      << v.message();
}

TEST(SolvedPlans, AnotherGraspIdThanTheConfigurationsIsCaught) {
  const Solved& s = solved("grid_shelf_deep_4", "birrt-fmrs");
  world::PlanFile f = s.file;
  Move& m = f.plan.moves[2];
  m.grasp = (m.grasp + 4) % 8;  // the side grasp opposite the one solved for
  const Violation v = violationOf(s.validate(f));
  EXPECT_EQ(v.move, 2) << v.message();
  EXPECT_EQ(v.segment, Segment::Transfer) << v.message();
  EXPECT_EQ(v.waypoint, 0) << v.message();
  EXPECT_NE(v.reason.find("pick configuration puts the TCP"), std::string::npos) << v.message();
}

TEST(SolvedPlans, APlanReplayedAgainstAnotherProblemIsAMismatch) {
  const Solved& tabletop = solved("grid_tabletop_4", "mrs");
  const Solved& shelf = solved("grid_shelf_deep_4", "birrt-fmrs");
  try {
    shelf.validator->validate(shelf.problem, tabletop.file);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Mismatch);
    EXPECT_NE(e.reason().find("the plan is for another problem"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rearrange::validate
