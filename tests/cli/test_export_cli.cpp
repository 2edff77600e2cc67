// `rearrange export` run as a process on a plan `rearrange solve` finds for the shelf swap (small
// roadmap, shared cache): the trajectory names every URDF joint, never exceeds a velocity limit,
// and read back (trajectory::parseTrajectory, toPlanFile) is a plan the PlanValidator accepts.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "support/cli_run.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/collision/arm_world.hpp"
#include "rearrange/trajectory/joint_trajectory.hpp"
#include "rearrange/validate/plan_validator.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::testing {
namespace {

namespace fs = std::filesystem;
const std::string kData = REARRANGE_DATA_DIR;
const std::string kProblem = kData + "/problems/shelf_nonmonotone_swap.json";

class ExportCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(
        (fs::temp_directory_path() / ("rearrange_export_test_" + std::to_string(::getpid())))
            .string());
    fs::create_directories(*dir_);
    const CliRun r = runCli("solve " + kProblem + " --method birrt-fmrs --seed 1 --time-limit 60" +
                            " --vertices 300 --cache-dir " + sharedCliCacheDir() + " --out " +
                            plan());
    solved_ = r.exitCode == 0;
    if (!solved_) ADD_FAILURE() << "solve failed: " << r.out << r.err;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
  }
  void SetUp() override {
    if (!solved_) GTEST_FAIL() << "no plan to export";
  }
  static std::string plan() { return *dir_ + "/swap.plan.json"; }
  static std::string file(const std::string& name) { return *dir_ + "/" + name; }

  static trajectory::JointTrajectory exported(const std::string& name, const std::string& extra = "") {
    const CliRun r =
        runCli("export " + kProblem + " " + plan() + " --out " + file(name) + " " + extra);
    EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
    return trajectory::parseTrajectory(readTextFile(file(name)), file(name));
  }

  static std::string* dir_;
  static bool solved_;
};
std::string* ExportCli::dir_ = nullptr;
bool ExportCli::solved_ = false;

TEST_F(ExportCli, TheTrajectoryReadBackIsAValidPlan) {
  const trajectory::JointTrajectory t = exported("swap.trajectory.json");
  const world::Problem problem = world::Problem::load(kProblem);
  const auto setup = collision::ArmWorld::load(problem.scene->source);
  const world::PlanFile original = world::readPlan(plan());
  const world::PlanFile back = trajectory::toPlanFile(t, setup->group());
  ASSERT_EQ(back.plan.moves.size(), original.plan.moves.size());
  for (std::size_t m = 0; m < back.plan.moves.size(); ++m) {
    EXPECT_EQ(back.plan.moves[m].object, original.plan.moves[m].object);
    EXPECT_EQ(back.plan.moves[m].grasp, original.plan.moves[m].grasp);
    // Every segment ends where the plan's does.
    EXPECT_TRUE(back.plan.moves[m].transfer.back().isApprox(original.plan.moves[m].transfer.back(),
                                                            1e-12));
  }
  const validate::PlanValidator validator(setup->scenePtr(), setup->exactChecker(), setup->home());
  const validate::ValidationReport report = validator.validate(problem, back);
  EXPECT_TRUE(report.valid()) << report.violation->message();
  EXPECT_EQ(report.movesChecked, original.plan.moves.size());

  // The same trajectory with one transfer waypoint moved is not a valid plan: the round trip
  // really replays what the file says.
  trajectory::JointTrajectory bent = t;
  for (trajectory::TrajectoryPoint& p : bent.points)
    if (p.segment == validate::Segment::Transfer) {
      p.positions.array() += 0.5;
      break;
    }
  const validate::ValidationReport broken =
      validator.validate(problem, trajectory::toPlanFile(bent, setup->group()));
  EXPECT_FALSE(broken.valid());
}

TEST_F(ExportCli, EveryJointIsNamedAndNoneExceedsItsVelocityLimit) {
  const trajectory::JointTrajectory t = exported("limits.trajectory.json");
  const world::Problem problem = world::Problem::load(kProblem);
  const auto setup = collision::ArmWorld::load(problem.scene->source);
  const robot::RobotModel& model = setup->model();
  std::set<std::string> named(t.jointNames.begin(), t.jointNames.end());
  named.insert(t.fixedJoints.begin(), t.fixedJoints.end());
  EXPECT_EQ(named.size(), model.joints().size());
  for (const robot::Joint& j : model.joints()) EXPECT_EQ(named.count(j.name), 1u) << j.name;
  EXPECT_EQ(t.frameId, model.link(0).name);
  ASSERT_GT(t.points.size(), 2u);
  EXPECT_EQ(t.points.front().time, 0.0);
  int atLimit = 0;
  for (std::size_t i = 1; i < t.points.size(); ++i) {
    const double dt = t.points[i].time - t.points[i - 1].time;
    ASSERT_GT(dt, 0.0) << "point " << i;
    double fastest = 0.0;  // the largest fraction of a limit on this edge
    for (std::size_t j = 0; j < t.jointNames.size(); ++j) {
      const double v = std::abs(t.points[i].positions[j] - t.points[i - 1].positions[j]) / dt;
      const double limit = t.velocityLimits[j];
      if (limit > 0.0) {
        // Times are written in whole nanoseconds: the slack covers that rounding.
        EXPECT_LE(v, limit * (1.0 + 1e-6 + 1e-9 / dt)) << t.jointNames[j] << " at point " << i;
        fastest = std::max(fastest, v / limit);
      } else {
        EXPECT_EQ(v, 0.0) << t.jointNames[j] << " has no limit but moves";
      }
    }
    atLimit += fastest > 1.0 - 1e-6 - 1e-9 / dt ? 1 : 0;
  }
  // Each edge is as fast as the limits allow: its slowest joint at its limit.
  EXPECT_EQ(atLimit, static_cast<int>(t.points.size()) - 1);
  // Attach then detach per move, at the transfer's ends.
  ASSERT_EQ(t.events.size() % 2, 0u);
  for (std::size_t e = 0; e < t.events.size(); e += 2) {
    EXPECT_EQ(t.events[e].kind, trajectory::EventKind::Attach);
    EXPECT_EQ(t.events[e + 1].kind, trajectory::EventKind::Detach);
    EXPECT_EQ(t.points[t.events[e].point + 1].segment, validate::Segment::Transfer);
    EXPECT_EQ(t.points[t.events[e + 1].point].segment, validate::Segment::Transfer);
  }

  // Half the speed: twice the duration.
  const trajectory::JointTrajectory slow = exported("slow.trajectory.json", "--velocity-scale 0.5");
  EXPECT_NEAR(slow.duration(), 2.0 * t.duration(), 1e-6 * t.points.size());
}

TEST_F(ExportCli, CsvHasOneLinePerPointAndTheJointNamesAsColumns) {
  const trajectory::JointTrajectory t = exported("swap.trajectory.json");
  const CliRun r = runCli("export " + kProblem + " " + plan() + " --format csv --out " +
                          file("swap.csv"));
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  std::istringstream in(readTextFile(file("swap.csv")));
  std::string header, line;
  std::getline(in, header);
  std::string expected = "time_from_start,move,segment,held_object";
  for (const std::string& name : t.jointNames) expected += "," + name;
  EXPECT_EQ(header, expected);
  std::size_t lines = 0, held = 0;
  while (std::getline(in, line)) {
    ++lines;
    held += line.find(",transfer,") != std::string::npos &&
            line.find(",transfer,,") == std::string::npos;
  }
  EXPECT_EQ(lines, t.points.size());
  EXPECT_GT(held, 0u);  // transfer lines name the held object
}

TEST_F(ExportCli, APlanOfAnotherProblemIsBadInputAndNothingIsWritten) {
  const std::string out = file("other.trajectory.json");
  const CliRun r = runCli("export " + kData + "/problems/grid_shelf_8.json " + plan() +
                          " --out " + out);
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("swap.plan.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ExportCli, AnInvalidPlanIsNotExported) {
  nlohmann::json plan = nlohmann::json::parse(readTextFile(this->plan()));
  // Swap the first move's transfer end for its start: the place is then not where FK says.
  auto& transfer = plan["moves"][0]["transfer"];
  transfer[transfer.size() - 1] = transfer[0];
  const std::string bad = file("bad.plan.json");
  std::ofstream(bad) << plan.dump();
  const std::string out = file("bad.trajectory.json");
  const CliRun r = runCli("export " + kProblem + " " + bad + " --out " + out);
  EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("not a valid plan"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace rearrange::testing
