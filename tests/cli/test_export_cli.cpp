// `rearrange export` run as a process on a plan `rearrange solve` finds for the shelf swap (small
// roadmap, shared cache): the trajectory names every URDF joint, stays within the velocity and
// acceleration limits at every millisecond, blends corners, and read back
// (trajectory::parseTrajectory, toPlanFile) is a plan the PlanValidator accepts, also where
// blends too large to be clear make export time a move without them.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "rearrange/arm/arm_world.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/trajectory/joint_trajectory.hpp"
#include "rearrange/validate/plan_validator.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/problem.hpp"
#include "support/cli_run.hpp"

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

  /// The export of `planFile` (default: the swap's plan) of `problem` into file(name).
  static trajectory::JointTrajectory exported(const std::string& name,
                                              const std::string& extra = "",
                                              CliRun* run = nullptr,
                                              const std::string& problem = kProblem,
                                              const std::string& planFile = plan()) {
    const CliRun r =
        runCli("export " + problem + " " + planFile + " --out " + file(name) + " " + extra);
    EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
    if (run) *run = r;
    return trajectory::parseTrajectory(readTextFile(file(name)), file(name));
  }

  /// The PlanValidator's verdict on `t` read back as a plan of `problemFile`.
  static validate::ValidationReport replayed(const trajectory::JointTrajectory& t,
                                             const std::string& problemFile = kProblem) {
    const world::Problem problem = world::Problem::load(problemFile);
    const auto setup = arm::ArmWorld::load(problem.scene->source);
    const validate::PlanValidator validator(setup->scenePtr(), setup->exactChecker(),
                                            setup->home());
    return validator.validate(problem, trajectory::toPlanFile(t, setup->group()));
  }

  static std::string* dir_;
  static bool solved_;
};
std::string* ExportCli::dir_ = nullptr;
bool ExportCli::solved_ = false;

TEST_F(ExportCli, TheTrajectoryReadBackIsAValidPlan) {
  const trajectory::JointTrajectory t = exported("swap.trajectory.json");
  const world::Problem problem = world::Problem::load(kProblem);
  const auto setup = arm::ArmWorld::load(problem.scene->source);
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

TEST_F(ExportCli, EveryJointIsNamedAndTheMotionStaysWithinBothLimits) {
  const trajectory::JointTrajectory t = exported("limits.trajectory.json");
  const world::Problem problem = world::Problem::load(kProblem);
  const auto setup = arm::ArmWorld::load(problem.scene->source);
  const robot::RobotModel& model = setup->model();
  std::set<std::string> named(t.jointNames.begin(), t.jointNames.end());
  named.insert(t.fixedJoints.begin(), t.fixedJoints.end());
  EXPECT_EQ(named.size(), model.joints().size());
  for (const robot::Joint& j : model.joints()) EXPECT_EQ(named.count(j.name), 1u) << j.name;
  EXPECT_EQ(t.frameId, model.link(0).name);
  ASSERT_GT(t.points.size(), 2u);
  EXPECT_EQ(t.points.front().time, 0.0);
  const std::size_t n = t.jointNames.size();
  ASSERT_EQ(t.accelerationLimits.size(), static_cast<Eigen::Index>(n));
  const Eigen::VectorXd vMax = t.velocityLimits * t.velocityScale;
  const Eigen::VectorXd aMax = t.accelerationLimits * t.accelerationScale;
  EXPECT_TRUE(t.points.front().velocities.isZero());
  EXPECT_TRUE(t.points.back().velocities.isZero());
  EXPECT_TRUE(t.points.back().accelerations.isZero());
  int accelerating = 0, cruising = 0, blending = 0;
  for (std::size_t i = 0; i + 1 < t.points.size(); ++i) {
    const trajectory::TrajectoryPoint& p = t.points[i];
    const trajectory::TrajectoryPoint& next = t.points[i + 1];
    const double dt = next.time - p.time;
    ASSERT_GT(dt, 0.0) << "point " << i;
    ASSERT_LE(dt, trajectory::kMaxPointInterval + 1e-9) << "point " << i;
    // Between two points the motion is q + v s + a s^2 / 2: it arrives at the next point, on an
    // arc within kBlendTolerance (times are written in whole nanoseconds, hence the slack) ...
    const Eigen::VectorXd q = p.positions + p.velocities * dt + 0.5 * p.accelerations * dt * dt;
    EXPECT_LT((q - next.positions).cwiseAbs().maxCoeff(), trajectory::kBlendTolerance + 1e-7)
        << "point " << i;
    // (at a waypoint between collinear edges the direction may turn by kCollinearTolerance, and
    // on an arc of phi between points the parabola's velocity by phi^2 / 2 of its size)
    const double turn = 0.5 * trajectory::kBlendStepAngle * trajectory::kBlendStepAngle;
    EXPECT_LT((p.velocities + p.accelerations * dt - next.velocities).cwiseAbs().maxCoeff(),
              turn * p.velocities.norm() + 1e-5)
        << "point " << i;
    // ... and, sampled every millisecond, stays within both limits.
    for (double s = 0.0; s < dt; s += 1e-3)
      for (std::size_t j = 0; j < n; ++j) {
        const double v = p.velocities[j] + p.accelerations[j] * s;
        EXPECT_LE(std::abs(v), vMax[j] * (1.0 + 1e-9) + 1e-9)
            << t.jointNames[j] << " at point " << i;
      }
    for (std::size_t j = 0; j < n; ++j)
      EXPECT_LE(std::abs(p.accelerations[j]), aMax[j] * (1.0 + 1e-9))
          << t.jointNames[j] << " at point " << i;
    // As fast as the limits allow on a straight part: accelerating, some joint at its
    // acceleration limit; cruising, some joint at its velocity limit. On an arc (the
    // acceleration across the motion) the speed is constant, within both limits.
    const double aShare = (p.accelerations.cwiseAbs().array() / aMax.array()).maxCoeff();
    const double vShare = (p.velocities.cwiseAbs().array() / vMax.array()).maxCoeff();
    const double along = std::abs(p.velocities.dot(p.accelerations));
    if (aShare > 0.0 && along < 1e-9 * p.velocities.norm() * p.accelerations.norm()) {
      ++blending;
    } else if (aShare > 0.0) {
      EXPECT_NEAR(aShare, 1.0, 1e-5) << "point " << i;
      ++accelerating;
    } else if (vShare > 0.0) {
      EXPECT_NEAR(vShare, 1.0, 1e-5) << "point " << i;
      ++cruising;
    }
  }
  EXPECT_GT(accelerating, 0);
  EXPECT_GT(blending, 0);
  // The duration is the plan's, as the benchmark computes it without a trajectory (the default
  // blends are clear on this plan).
  EXPECT_EQ(t.blendDeviation, trajectory::kDefaultBlendDeviation);
  ASSERT_TRUE(t.unblendedMoves.empty());
  const world::PlanFile plan = world::readPlan(this->plan());
  const trajectory::TimingLimits limits = trajectory::timingLimits(*setup);
  EXPECT_NEAR(t.duration(), trajectory::planDuration(plan.plan, limits), 2e-9);
  // Attach then detach per move, at the transfer's ends, at rest.
  ASSERT_EQ(t.events.size() % 2, 0u);
  for (std::size_t e = 0; e < t.events.size(); e += 2) {
    EXPECT_EQ(t.events[e].kind, trajectory::EventKind::Attach);
    EXPECT_EQ(t.events[e + 1].kind, trajectory::EventKind::Detach);
    EXPECT_EQ(t.points[t.events[e].point + 1].segment, validate::Segment::Transfer);
    EXPECT_EQ(t.points[t.events[e + 1].point].segment, validate::Segment::Transfer);
    for (std::size_t k : {e, e + 1})
      EXPECT_TRUE(t.points[t.events[k].point].velocities.isZero()) << "event " << k;
  }

  // Half the speed and a quarter of the acceleration: the same motion, twice as slow.
  const trajectory::JointTrajectory slow =
      exported("slow.trajectory.json", "--velocity-scale 0.5 --acceleration-scale 0.25");
  EXPECT_EQ(slow.velocityScale, 0.5);
  EXPECT_EQ(slow.accelerationScale, 0.25);
  EXPECT_NEAR(slow.duration(), 2.0 * t.duration(), 1e-6);

  // Without blends: at rest at every corner, slower, and the benchmark's time without blends.
  const trajectory::JointTrajectory stops =
      exported("stops.trajectory.json", "--blend-deviation 0");
  EXPECT_EQ(stops.blendDeviation, 0.0);
  EXPECT_NEAR(stops.duration(), trajectory::planDuration(plan.plan, limits, 0.0), 2e-9);
  EXPECT_GT(stops.duration(), t.duration());
  for (const trajectory::TrajectoryPoint& p : stops.points) {
    const double size = p.velocities.norm() * p.accelerations.norm();
    EXPECT_NEAR(std::abs(p.velocities.dot(p.accelerations)), size, 1e-9 * size) << "an arc";
  }
}

TEST_F(ExportCli, AMoveWhoseBlendsCollideIsExportedWithoutThem) {
  // Blends over half of every piece cut the shelf's corners: on the eight cups of the grid some
  // move collides (the swap's three moves are clear even so).
  const std::string shelf = kData + "/problems/grid_shelf_8.json";
  const CliRun solved = runCli("solve " + shelf + " --method birrt-fmrs --seed 1 --vertices 300" +
                               " --cache-dir " + sharedCliCacheDir() + " --out " +
                               file("shelf8.plan.json"));
  ASSERT_EQ(solved.exitCode, 0) << solved.out << solved.err;
  CliRun r;
  const trajectory::JointTrajectory t = exported("wide.trajectory.json", "--blend-deviation 1", &r,
                                                 shelf, file("shelf8.plan.json"));
  const std::string out = r.out.substr(0, r.out.find_last_not_of('\n') + 1);
  const nlohmann::json line = nlohmann::json::parse(out.substr(out.rfind('\n') + 1));
  ASSERT_FALSE(t.unblendedMoves.empty()) << r.out;
  EXPECT_EQ(line["unblended_moves"].get<std::vector<int>>(), t.unblendedMoves);
  EXPECT_EQ(line["blend_violations"].size(), t.unblendedMoves.size());
  EXPECT_NE(r.err.find("exporting it without blends"), std::string::npos) << r.err;
  EXPECT_EQ(t.blendDeviation, 1.0);
  const validate::ValidationReport report = replayed(t, shelf);
  EXPECT_TRUE(report.valid()) << report.violation->message();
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
  for (const char* suffix : {"", "_velocity", "_acceleration"})
    for (const std::string& name : t.jointNames) expected += "," + name + suffix;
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
