// The trajectory layer without a planner: the velocity-limit timing of one edge, the file format
// written and read back, and the refusals of the reader. (The round trip of a solved plan through
// the PlanValidator is tests/cli/test_export_cli.cpp.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

TEST(EdgeDuration, TheSlowestJointRunsAtItsLimit) {
  const robot::PlanningGroup& group = setup().group();
  const Eigen::VectorXd a = setup().home();
  Eigen::VectorXd b = a;
  b[0] += 1.0;  // one radian of the first group joint
  EXPECT_NEAR(edgeDuration(group, a, b), 1.0 / group.velocity()[0], 1e-12);
  EXPECT_NEAR(edgeDuration(group, a, b, 0.5), 2.0 / group.velocity()[0], 1e-12);
  // Two joints: the one that needs longer sets the time; the other moves slower than its limit.
  const int last = group.dof() - 1;
  b[last] += 1.0;
  EXPECT_NEAR(edgeDuration(group, a, b),
              std::max(1.0 / group.velocity()[0], 1.0 / group.velocity()[last]), 1e-12);
  EXPECT_EQ(edgeDuration(group, a, a), 0.0);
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
  const Eigen::VectorXd home = group.fullConfiguration(setup().home());
  Eigen::VectorXd q = setup().home();
  q[1] += 0.3;
  t.points.push_back({home, 0.0, 0, validate::Segment::None});
  t.points.push_back({group.fullConfiguration(q), 1.25, 0, validate::Segment::TransitIn});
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
  rejected(shorter.dump(), "positions for");
  nlohmann::json other = j;
  other["format"] = "rearrange-plan";
  rejected(other.dump(), "not a rearrange-trajectory");
  nlohmann::json dangling = j;
  dangling["events"][0]["point"] = 7;
  rejected(dangling.dump(), "does not exist");
}

TEST(TrajectoryFile, CsvHasAHeaderAndOneLinePerPoint) {
  const std::string csv = toCsv(twoPoints());
  EXPECT_EQ(csv.rfind("time_from_start,move,segment,held_object,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(csv.find("1.250000000,0,transit_in,,"), std::string::npos) << csv;
}

TEST(MakeTrajectory, RefusesAScaleOutsideZeroToOne) {
  world::PlanFile file;
  const world::Problem problem = world::Problem::load(kData + "/problems/shelf_nonmonotone_swap.json");
  TrajectoryOptions options;
  options.velocityScale = 1.5;
  EXPECT_THROW(makeTrajectory(setup(), problem, file, options), Error);
  options.velocityScale = 1.0;
  file.problemFingerprint = "not this problem";
  EXPECT_THROW(makeTrajectory(setup(), problem, file, options), Error);
}

}  // namespace
}  // namespace rearrange::trajectory
