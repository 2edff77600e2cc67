// The trajectory layer without a planner: the rest-to-rest profile, the timing of a plan's pieces,
// the limits and their scales, the file format written and read back, and the refusals of the
// reader. (The round trip of a solved plan through the PlanValidator, and the limits at dense
// sampling, are tests/cli/test_export_cli.cpp.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "rearrange/core/error.hpp"
#include "rearrange/collision/arm_world.hpp"
#include "rearrange/trajectory/joint_trajectory.hpp"

namespace rearrange::trajectory {
namespace {

const std::string kData = REARRANGE_DATA_DIR;

const collision::ArmWorld& setup() {
  static const auto s = collision::ArmWorld::load(kData + "/scenes/shelf.json");
  return *s;
}

TEST(RestToRest, TrapezoidAndTriangleTakeTheirKnownTimes) {
  // Long enough to cruise: 1 s to reach 2 rad/s at 2 rad/s^2 (1 rad), 1 s of cruise (2 rad),
  // 1 s to stop (1 rad).
  const RestToRest trapezoid(4.0, 2.0, 2.0);
  EXPECT_DOUBLE_EQ(trapezoid.duration(), 3.0);
  EXPECT_DOUBLE_EQ(trapezoid.peakSpeed(), 2.0);
  EXPECT_DOUBLE_EQ(trapezoid.accelerationEnd(), 1.0);
  EXPECT_DOUBLE_EQ(trapezoid.decelerationStart(), 2.0);
  EXPECT_DOUBLE_EQ(trapezoid.at(0.5).position, 0.25);
  EXPECT_DOUBLE_EQ(trapezoid.at(0.5).speed, 1.0);
  EXPECT_DOUBLE_EQ(trapezoid.at(0.5).acceleration, 2.0);
  EXPECT_DOUBLE_EQ(trapezoid.at(1.5).position, 2.0);
  EXPECT_DOUBLE_EQ(trapezoid.at(1.5).acceleration, 0.0);
  EXPECT_DOUBLE_EQ(trapezoid.at(2.5).position, 3.75);
  EXPECT_DOUBLE_EQ(trapezoid.at(2.5).speed, 1.0);
  EXPECT_DOUBLE_EQ(trapezoid.at(2.5).acceleration, -2.0);
  // At a phase switch the next phase's acceleration; at the end (and after) rest.
  EXPECT_DOUBLE_EQ(trapezoid.at(1.0).acceleration, 0.0);
  EXPECT_DOUBLE_EQ(trapezoid.at(2.0).acceleration, -2.0);
  EXPECT_EQ(trapezoid.at(3.0).speed, 0.0);
  EXPECT_EQ(trapezoid.at(3.0).acceleration, 0.0);
  EXPECT_EQ(trapezoid.at(7.0).position, 4.0);
  for (double s : {0.0, 0.25, 1.0, 2.0, 3.75, 4.0})
    EXPECT_NEAR(trapezoid.at(trapezoid.timeAt(s)).position, s, 1e-12) << s;

  // Too short to reach the speed limit: 2 sqrt(d / a), peak sqrt(d a).
  const RestToRest triangle(1.0, 2.0, 4.0);
  EXPECT_DOUBLE_EQ(triangle.duration(), 1.0);
  EXPECT_DOUBLE_EQ(triangle.peakSpeed(), 2.0);
  EXPECT_DOUBLE_EQ(triangle.accelerationEnd(), 0.5);
  EXPECT_DOUBLE_EQ(triangle.decelerationStart(), 0.5);
  EXPECT_DOUBLE_EQ(triangle.at(0.5).position, 0.5);
  EXPECT_DOUBLE_EQ(triangle.at(0.5).acceleration, -4.0);  // the peak: braking from there on
  EXPECT_DOUBLE_EQ(triangle.at(0.75).speed, 1.0);
  // Exactly on the boundary both shapes agree: the speed limit reached at half-way.
  EXPECT_DOUBLE_EQ(RestToRest(1.0, 1.0, 1.0).duration(), 2.0);
  EXPECT_EQ(RestToRest(1.0, 1.0, 1.0).at(1.0).acceleration, -1.0);
  // No speed limit: always a triangle.
  EXPECT_DOUBLE_EQ(RestToRest(9.0, std::numeric_limits<double>::infinity(), 1.0).duration(), 6.0);
  EXPECT_EQ(RestToRest(0.0, 1.0, 1.0).duration(), 0.0);

  EXPECT_THROW(RestToRest(-1.0, 1.0, 1.0), Error);
  EXPECT_THROW(RestToRest(1.0, 0.0, 1.0), Error);
  EXPECT_THROW(RestToRest(1.0, 1.0, std::numeric_limits<double>::infinity()), Error);
}

TimingLimits uniformLimits(int dof, double velocity, double acceleration) {
  return {Eigen::VectorXd::Constant(dof, velocity), Eigen::VectorXd::Constant(dof, acceleration)};
}

TEST(PlanDuration, EveryPieceRunsRestToRestAndCollinearEdgesAreOnePiece) {
  const Eigen::VectorXd home = setup().home();
  const int dof = static_cast<int>(home.size());
  const Eigen::VectorXd e0 = Eigen::VectorXd::Unit(dof, 0), e1 = Eigen::VectorXd::Unit(dof, 1);
  const TimingLimits limits = uniformLimits(dof, 2.0, 3.0);
  const auto piece = [](double length) { return RestToRest(length, 2.0, 3.0).duration(); };
  Plan plan;
  Move move;
  // Transit in: two collinear edges (one piece of 2.0), then the grasp: a stop even though the
  // transfer goes on in the same direction.
  move.transitIn = {home, home + 0.5 * e0, home + 2.0 * e0};
  move.transfer = {home + 2.0 * e0, home + 2.0 * e0, home + 2.5 * e0, home + 2.5 * e0 + 0.3 * e1};
  move.transitOut = {home + 2.5 * e0 + 0.3 * e1, home};
  plan.moves.push_back(move);
  const double diagonal = std::hypot(2.5, 0.3);
  // The diagonal's joint 0 moves 2.5 / diagonal rad per rad of path: it sets both limits.
  const double back = RestToRest(diagonal, 2.0 * diagonal / 2.5, 3.0 * diagonal / 2.5).duration();
  EXPECT_NEAR(planDuration(plan, limits), piece(2.0) + piece(0.5) + piece(0.3) + back, 1e-12);
  // A corner stops the arm: the same transit in with a bent middle waypoint takes longer.
  plan.moves[0].transitIn[1] = home + 0.5 * e0 + 0.01 * e1;
  EXPECT_GT(planDuration(plan, limits), piece(2.0) + piece(0.5) + piece(0.3) + back + 0.1);
  EXPECT_EQ(planDuration(Plan(), limits), 0.0);

  plan.moves[0].transfer.push_back(Eigen::VectorXd::Zero(2));
  EXPECT_THROW(planDuration(plan, limits), Error);
  EXPECT_THROW(planDuration(Plan(), uniformLimits(dof, 2.0, 0.0)), Error);
}

TEST(TimingLimits, TheScalesApplyAndMustBeInZeroToOne) {
  const robot::JointLimits joints =
      robot::JointLimits::load(setup().model(), setup().planningFile());
  const robot::PlanningGroup& group = setup().group();
  TrajectoryOptions options;
  options.velocityScale = 0.5;
  options.accelerationScale = 0.25;
  const TimingLimits limits = timingLimits(group, joints, options);
  ASSERT_EQ(limits.velocity.size(), group.dof());
  EXPECT_DOUBLE_EQ(limits.velocity[0], 0.5 * group.velocity()[0]);
  EXPECT_DOUBLE_EQ(limits.acceleration[0], 0.25 * robot::kDefaultAcceleration);
  EXPECT_TRUE(timingLimits(setup(), options).velocity.isApprox(limits.velocity));
  options.accelerationScale = 0.0;
  EXPECT_THROW(timingLimits(group, joints, options), Error);
  options.accelerationScale = 1.0;
  options.velocityScale = 1.5;
  EXPECT_THROW(timingLimits(group, joints, options), Error);
}

JointTrajectory twoPoints() {
  const robot::RobotModel& model = setup().model();
  const robot::PlanningGroup& group = setup().group();
  JointTrajectory t;
  t.problemFile = "p.json";
  t.problemFingerprint = "0123456789abcdef";
  t.frameId = model.link(0).name;
  t.tcpLink = model.link(group.tipLink()).name;
  t.velocityLimits.resize(model.variableCount());
  for (int v = 0; v < model.variableCount(); ++v) {
    t.jointNames.push_back(model.joint(model.variableJoints()[v]).name);
    t.velocityLimits[v] = model.joint(model.variableJoints()[v]).velocity;
  }
  t.accelerationLimits = Eigen::VectorXd::Constant(model.variableCount(), 3.0);
  const Eigen::VectorXd home = group.fullConfiguration(setup().home());
  Eigen::VectorXd q = setup().home();
  q[1] += 0.3;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.variableCount());
  Eigen::VectorXd a = zero;
  a[2] = 0.384;  // leaving home
  t.points.push_back({home, zero, a, 0.0, 0, validate::Segment::None});
  t.points.push_back(
      {group.fullConfiguration(q), zero, zero, 1.25, 0, validate::Segment::TransitIn});
  GraspEvent e;
  e.point = 1;
  e.time = 1.25;
  e.object = 0;
  e.objectName = "c0";
  e.grasp = e.placeGrasp = 2;
  e.X_GO.translation() = Eigen::Vector3d(0.0, 0.0, 0.05);
  e.X_WO = Eigen::Translation3d(0.6, 0.1, 0.8) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
  t.events.push_back(e);
  return t;
}

TEST(TrajectoryFile, WrittenAndReadBack) {
  const JointTrajectory t = twoPoints();
  const std::string text = toJson(t);
  const JointTrajectory back = parseTrajectory(text, "t.json");
  EXPECT_EQ(back.jointNames, t.jointNames);
  EXPECT_EQ(back.frameId, t.frameId);
  ASSERT_EQ(back.points.size(), 2u);
  EXPECT_TRUE(back.points[1].positions.isApprox(t.points[1].positions, 1e-15));
  EXPECT_NEAR(back.points[1].time, 1.25, 1e-9);
  EXPECT_EQ(back.points[1].segment, validate::Segment::TransitIn);
  EXPECT_EQ(back.points[0].accelerations, t.points[0].accelerations);
  EXPECT_EQ(back.points[1].velocities, t.points[1].velocities);
  EXPECT_EQ(back.accelerationLimits, t.accelerationLimits);
  ASSERT_EQ(back.events.size(), 1u);
  EXPECT_EQ(back.events[0].objectName, "c0");
  EXPECT_TRUE(back.events[0].X_WO.isApprox(t.events[0].X_WO, 1e-12));
  EXPECT_TRUE(back.events[0].X_GO.isApprox(t.events[0].X_GO, 1e-12));
  // time_from_start as ROS writes a Duration.
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["points"][1]["time_from_start"], nlohmann::json({{"sec", 1}, {"nanosec", 250000000}}));
  EXPECT_EQ(groupPositions(back, setup().group(), back.points[1])[1], setup().home()[1] + 0.3);
}

TEST(TrajectoryFile, TheReaderRefusesWhatItCannotTrust) {
  const auto rejected = [](const std::string& text, const std::string& words) {
    try {
      parseTrajectory(text, "t.json");
      ADD_FAILURE() << "accepted: " << words;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("t.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  rejected("{\"format\": ", "parse");
  nlohmann::json j = nlohmann::json::parse(toJson(twoPoints()));
  nlohmann::json later = j;
  later["points"][1]["time_from_start"] = {{"sec", 0}, {"nanosec", 0}};
  rejected(later.dump(), "does not increase");
  nlohmann::json shorter = j;
  shorter["points"][1]["positions"].erase(0);
  rejected(shorter.dump(), "positions has");
  nlohmann::json slower = j;
  slower["points"][0].erase("velocities");
  rejected(slower.dump(), "velocities");
  nlohmann::json newer = j;
  newer["version"] = 3;
  rejected(newer.dump(), "version 1 or 2");
  nlohmann::json other = j;
  other["format"] = "rearrange-plan";
  rejected(other.dump(), "not a rearrange-trajectory");
  nlohmann::json dangling = j;
  dangling["events"][0]["point"] = 7;
  rejected(dangling.dump(), "does not exist");
}

TEST(TrajectoryFile, AVersionOneFileIsReadWithoutVelocities) {
  nlohmann::json j = nlohmann::json::parse(toJson(twoPoints()));
  j["version"] = 1;
  j.erase("acceleration_limits");
  j.erase("acceleration_scale");
  for (nlohmann::json& p : j["points"]) {
    p.erase("velocities");
    p.erase("accelerations");
  }
  const JointTrajectory back = parseTrajectory(j.dump(), "old.json");
  ASSERT_EQ(back.points.size(), 2u);
  EXPECT_EQ(back.points[1].velocities.size(), 0);
  EXPECT_EQ(back.accelerationLimits.size(), 0);
  EXPECT_TRUE(back.points[1].positions.isApprox(twoPoints().points[1].positions, 1e-15));
  // Its CSV leaves the velocity and acceleration cells empty.
  const std::string csv = toCsv(back);
  const std::string line = csv.substr(csv.find("\n1.250000000,") + 1);
  EXPECT_EQ(std::count(line.begin(), line.end(), ','),
            3 + 3 * static_cast<long>(back.jointNames.size()));
}

TEST(TrajectoryFile, CsvHasAHeaderAndOneLinePerPoint) {
  const JointTrajectory t = twoPoints();
  const std::string csv = toCsv(t);
  std::string header = "time_from_start,move,segment,held_object";
  for (const char* suffix : {"", "_velocity", "_acceleration"})
    for (const std::string& name : t.jointNames) header += "," + name + suffix;
  EXPECT_EQ(csv.substr(0, csv.find('\n')), header);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(csv.find("1.250000000,0,transit_in,,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",0.384,"), std::string::npos) << csv;  // the first point's acceleration
}

TEST(MakeTrajectory, RefusesAScaleOutsideZeroToOne) {
  world::PlanFile file;
  const world::Problem problem = world::Problem::load(kData + "/problems/shelf_nonmonotone_swap.json");
  TrajectoryOptions options;
  options.velocityScale = 1.5;
  EXPECT_THROW(makeTrajectory(setup(), problem, file, options), Error);
  options.velocityScale = 1.0;
  options.accelerationScale = 0.0;
  EXPECT_THROW(makeTrajectory(setup(), problem, file, options), Error);
  options.accelerationScale = 1.0;
  file.problemFingerprint = "not this problem";
  EXPECT_THROW(makeTrajectory(setup(), problem, file, options), Error);
}

}  // namespace
}  // namespace rearrange::trajectory
