// Tests of JointLimits::load (robot/joint_limits.hpp): which source each joint's limits come from
// (joint_limits.yaml, the planning JSON file, the default) and the errors on bad YAML.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/robot/joint_limits.hpp"
#include "support/error_of.hpp"
#include "support/temp_dir.hpp"

namespace rearrange::robot {
namespace {

using testing::contains;
using testing::errorOf;

const std::string kRobots = std::string(REARRANGE_DATA_DIR) + "/robots";

const RobotModel& model() {
  static const RobotModel m = RobotModel::loadUrdf(kRobots + "/sda10f.urdf");
  return m;
}

double velocity(const JointLimits& l, const char* joint) {
  return l.velocity[model().jointIndex(joint)];
}
double acceleration(const JointLimits& l, const char* joint) {
  return l.acceleration[model().jointIndex(joint)];
}

/// The shipped planning file in a scratch directory (its URDF by absolute path), with
/// `acceleration_limits` when given.
std::string planningFile(const testing::TempDir& dir,
                         const nlohmann::json& accelerations = nullptr) {
  nlohmann::json planning = nlohmann::json::parse(readTextFile(kRobots + "/sda10f.planning.json"));
  planning["urdf"] = kRobots + "/sda10f.urdf";
  if (!accelerations.is_null()) planning["acceleration_limits"] = accelerations;
  return dir.write("sda10f.planning.json", planning.dump());
}

TEST(JointLimits, WithoutOtherSourcesTheUrdfVelocitiesAndTheDefaultAcceleration) {
  const testing::TempDir dir;
  const JointLimits limits = JointLimits::load(model(), planningFile(dir));
  EXPECT_EQ(limits.yamlFile, "");
  ASSERT_EQ(limits.velocity.size(), static_cast<Eigen::Index>(model().joints().size()));
  for (std::size_t j = 0; j < model().joints().size(); ++j) {
    const Joint& joint = model().joints()[j];
    EXPECT_EQ(limits.velocity[j], joint.movable() ? joint.velocity : 0.0) << joint.name;
    EXPECT_EQ(limits.acceleration[j], joint.movable() ? kDefaultAcceleration : 0.0) << joint.name;
  }
  EXPECT_EQ(jointLimitsYamlPath(dir.file("sda10f.planning.json")), dir.file("joint_limits.yaml"));
}

TEST(JointLimits, TheYamlComesFirstThenThePlanningFileThenTheDefault) {
  const testing::TempDir dir;
  const std::string planning = planningFile(
      dir, {{"arm_left_joint_1_s", 1.5}, {"arm_left_joint_2_l", 2.5}, {"arm_left_joint_3_e", 3.5}});
  EXPECT_EQ(acceleration(JointLimits::load(model(), planning), "arm_left_joint_1_s"), 1.5);
  dir.write("joint_limits.yaml", R"(# as MoveIt's setup assistant writes it
default_velocity_scaling_factor: 0.1
default_acceleration_scaling_factor: 0.1
joint_limits:
  arm_left_joint_1_s:
    has_velocity_limits: true
    max_velocity: 1.0
    has_acceleration_limits: true
    max_acceleration: 5.0
  arm_left_joint_2_l:
    has_velocity_limits: true
    max_velocity: 10.0
    has_acceleration_limits: false
    max_acceleration: 0
  arm_left_joint_4_u:
    has_position_limits: false
    has_velocity_limits: false
    max_velocity: 0.5
    has_acceleration_limits: true
    max_acceleration: 7
)");
  const JointLimits limits = JointLimits::load(model(), planning);
  EXPECT_EQ(limits.yamlFile, dir.file("joint_limits.yaml"));
  // joint 1: the YAML's acceleration over the planning file's, its lower velocity over the URDF's.
  EXPECT_EQ(acceleration(limits, "arm_left_joint_1_s"), 5.0);
  EXPECT_EQ(velocity(limits, "arm_left_joint_1_s"), 1.0);
  // joint 2: no acceleration in the YAML, so the planning file's; a higher velocity is not used.
  EXPECT_EQ(acceleration(limits, "arm_left_joint_2_l"), 2.5);
  EXPECT_EQ(velocity(limits, "arm_left_joint_2_l"), 2.96706);
  // joint 3: not in the YAML.
  EXPECT_EQ(acceleration(limits, "arm_left_joint_3_e"), 3.5);
  // joint 4: the YAML's acceleration; its velocity without has_velocity_limits is not used.
  EXPECT_EQ(acceleration(limits, "arm_left_joint_4_u"), 7.0);
  EXPECT_EQ(velocity(limits, "arm_left_joint_4_u"), 2.96706);
  // joint 5: in neither.
  EXPECT_EQ(acceleration(limits, "arm_left_joint_5_r"), kDefaultAcceleration);

  // Beside an SRDF (which has no acceleration limits of its own) the same YAML applies.
  const JointLimits srdf = JointLimits::load(model(), dir.file("sda10f.srdf"));
  EXPECT_EQ(acceleration(srdf, "arm_left_joint_1_s"), 5.0);
  EXPECT_EQ(acceleration(srdf, "arm_left_joint_2_l"), kDefaultAcceleration);
}

TEST(JointLimits, BadYamlIsAnErrorNamingTheFileAndTheLine) {
  const testing::TempDir dir;
  const std::string planning = planningFile(dir);
  const std::string yaml = dir.file("joint_limits.yaml");
  const auto rejected = [&](const std::string& text, ErrorKind kind, const std::string& words) {
    dir.write("joint_limits.yaml", text);
    const Error e = errorOf([&] { JointLimits::load(model(), planning); });
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_TRUE(contains(e.what(), yaml)) << e.what();
    EXPECT_TRUE(contains(e.what(), words)) << e.what();
  };
  rejected("joint_limits:\n  arm_left_joint_1_s: {has_velocity_limits: true\n", ErrorKind::Parse,
           "line ");
  rejected("joint_limits: [1, 2]\n", ErrorKind::Schema, "expected a map of joint names");
  rejected("limits: {}\n", ErrorKind::Schema, "'joint_limits'");
  rejected("", ErrorKind::Schema, "'joint_limits'");
  rejected("joint_limits:\n  no_such_joint: {has_acceleration_limits: true, max_acceleration: 2}\n",
           ErrorKind::UnknownName, "line 2: joint_limits: 'no_such_joint'");
  rejected(
      "joint_limits:\n  arm_left_joint_1_s:\n    has_acceleration_limits: true\n"
      "    max_acceleration: fast\n",
      ErrorKind::Schema, "line 4: joint_limits.arm_left_joint_1_s.max_acceleration");
  rejected(
      "joint_limits:\n  arm_left_joint_1_s:\n    has_acceleration_limits: true\n"
      "    max_acceleration: -2\n",
      ErrorKind::Schema, "must be positive");
  rejected(
      "joint_limits:\n  arm_left_joint_1_s:\n    has_acceleration_limits: true\n"
      "    max_acceleration: .inf\n",
      ErrorKind::NonFinite, "not finite");
  rejected("joint_limits:\n  arm_left_joint_1_s: {has_acceleration_limits: true}\n",
           ErrorKind::Schema, "there is no max_acceleration");
  rejected("joint_limits:\n  arm_left_joint_1_s: {has_velocity_limits: maybe, max_velocity: 1}\n",
           ErrorKind::Schema, "has_velocity_limits: expected true or false");
  rejected("joint_limits:\n  arm_left_joint_1_s: {max_acceleraton: 1}\n", ErrorKind::Schema,
           "unknown key 'max_acceleraton'");
  // Before: a key given twice was taken without a word (one of the two values used), a rate so
  // small that a move lasted forever was taken (export wrote infinite times, exit 0), and too
  // deep a nesting said "bad file".
  rejected("joint_limits:\n  arm_left_joint_1_s: {has_velocity_limits: true, max_velocity: 0.1}\n"
           "  arm_left_joint_1_s: {has_velocity_limits: true, max_velocity: 100}\n",
           ErrorKind::Schema, "line 3: joint_limits: duplicate key 'arm_left_joint_1_s'");
  rejected("joint_limits:\n  arm_left_joint_1_s: {has_velocity_limits: true, max_velocity: 0.1, "
           "max_velocity: 100}\n",
           ErrorKind::Schema, "joint_limits.arm_left_joint_1_s: duplicate key 'max_velocity'");
  rejected("joint_limits: {}\njoint_limits: {}\n", ErrorKind::Schema,
           "line 2: duplicate key 'joint_limits'");
  for (const char* tiny : {"4.9e-324", "1e-7", "1e7"})
    rejected(std::string("joint_limits:\n  arm_left_joint_1_s: {has_velocity_limits: true, "
                         "max_velocity: ") +
                 tiny + "}\n",
             ErrorKind::Schema, "max_velocity: " + std::string(tiny[0] == '4' ? "4.94066e-324"
                                                            : tiny[2] == '-' ? "1e-07"
                                                                             : "1e+07") +
                                    " is out of range [1e-06, 1e+06]");
  rejected("joint_limits:\n  arm_left_joint_1_s: {has_acceleration_limits: true, "
           "max_acceleration: 1e-300}\n",
           ErrorKind::Schema, "is out of range [1e-06, 1e+06]");
  rejected("joint_limits: " + std::string(100000, '[') + std::string(100000, ']') + "\n",
           ErrorKind::Parse, "the YAML nests too deep");
  // Before: a NUL byte was "line 3: unknown escape character".
  rejected(std::string("joint_limits:\n  arm_left_joint_1_s:\n    \0max_velocity: 1\n", 57),
           ErrorKind::Parse, "line 3: a NUL byte (a YAML file holds text only)");
  // Before: a second document was ignored, and the scaling factors were never read.
  rejected("joint_limits: {}\n---\njoint_limits:\n  arm_left_joint_1_s: {has_velocity_limits: "
           "true, max_velocity: 0.000001}\n",
           ErrorKind::Schema, "holds 2 YAML documents; a joint_limits.yaml is one");
  rejected("default_velocity_scaling_factor: .nan\njoint_limits: {}\n", ErrorKind::Schema,
           "line 1: default_velocity_scaling_factor: expected a number in (0, 1]");
  rejected("default_acceleration_scaling_factor: [1, {a: b}]\njoint_limits: {}\n",
           ErrorKind::Schema, "default_acceleration_scaling_factor: expected a number in (0, 1]");
  // Before: a refused value was printed in 6 digits, as the bound it lies beyond.
  rejected("joint_limits:\n  arm_left_joint_1_s: {has_velocity_limits: true, "
           "max_velocity: 1000000.0000001}\n",
           ErrorKind::Schema, "max_velocity: 1000000.0000001 is out of range [1e-06, 1e+06]");
  // Before: a string was read as a number, and MoveIt's position and jerk limits, read by
  // MoveIt, were taken and ignored: plans moved the joint past a narrower position limit.
  for (const char* text : {"!!str 2.0", "\"2.0\""})
    rejected(std::string("joint_limits:\n  arm_left_joint_1_s: {has_velocity_limits: true, "
                         "max_velocity: ") +
                 text + "}\n",
             ErrorKind::Schema, "line 2: joint_limits.arm_left_joint_1_s.max_velocity: expected a "
                                "number");
  // A value tagged !!int is an integer (`!!int 2.5` was read as 2.5).
  rejected("joint_limits:\n  arm_left_joint_1_s: {has_velocity_limits: true, "
           "max_velocity: !!int 2.5}\n",
           ErrorKind::Schema,
           "line 2: joint_limits.arm_left_joint_1_s.max_velocity: '2.5' is tagged !!int but is not "
           "an integer");
  rejected("joint_limits:\n  arm_left_joint_1_s: {has_velocity_limits: !!str true, "
           "max_velocity: 2}\n",
           ErrorKind::Schema, "has_velocity_limits: expected true or false");
  rejected("joint_limits:\n  arm_left_joint_1_s: {has_position_limits: true, min_position: 0, "
           "max_position: 0.1}\n",
           ErrorKind::Schema,
           "joint_limits.arm_left_joint_1_s: the position limits [0, 0.1] are narrower than the "
           "URDF's [-3.14159, 3.14159], which plans keep within; give them in the URDF");
  rejected("joint_limits:\n  arm_left_joint_1_s: {has_position_limits: true, min_position: -4}\n",
           ErrorKind::Schema, "has_position_limits is true but there is no max_position");
  rejected("joint_limits:\n  arm_left_joint_1_s: {has_jerk_limits: true, max_jerk: -1}\n",
           ErrorKind::Schema, "joint_limits.arm_left_joint_1_s.max_jerk: must be positive");
  rejected("joint_limits:\n  arm_left_joint_1_s: {max_snap: 1}\n", ErrorKind::Schema,
           "unknown key 'max_snap' (MoveIt's keys: has_velocity_limits, max_velocity");
  // Before: MoveIt's wraparound on a joint with stops, and a negative limit whose flag is false,
  // were taken (MoveIt's setup assistant writes 0 there, which is).
  rejected("joint_limits:\n  arm_left_joint_1_s: {angle_wraparound: true}\n", ErrorKind::Schema,
           "line 2: joint_limits.arm_left_joint_1_s.angle_wraparound: true on a revolute joint; "
           "MoveIt wraps continuous joints alone (the URDF bounds this one to [-3.14159, "
           "3.14159])");
  rejected(
      "joint_limits:\n  arm_left_joint_1_s: {has_acceleration_limits: false, "
      "max_acceleration: -4}\n",
      ErrorKind::Schema,
      "line 2: joint_limits.arm_left_joint_1_s.max_acceleration: must not be negative, even "
      "with has_acceleration_limits false");
}

TEST(JointLimits, AMimicJointsLimitsBoundItsMaster) {
  // A mimic joint is timed through its master, which moves it at |multiplier| times its own
  // speed: its limits (1e-6 rad/s in the probe, taken and never applied) bound the master's.
  const testing::TempDir dir;
  const RobotModel arm6 =
      RobotModel::loadUrdf(kRobots + "/rearrange_arm6/urdf/rearrange_arm6.urdf", {kRobots});
  const std::string yaml = dir.write(
      "limits.yaml",
      "joint_limits:\n  finger_right_joint: {has_velocity_limits: true, max_velocity: 1e-6, "
      "has_acceleration_limits: true, max_acceleration: 0.5}\n");
  const JointLimits limits = JointLimits::load(arm6, dir.file("arm6.srdf"), yaml);
  EXPECT_EQ(limits.velocity[arm6.jointIndex("finger_left_joint")], 1e-6);
  EXPECT_EQ(limits.acceleration[arm6.jointIndex("finger_left_joint")], 0.5);
}

TEST(JointLimits, MoveItsOtherKeysAreCheckedAndLeaveTheTimingAsItIs) {
  const testing::TempDir dir;
  const std::string planning = planningFile(dir);
  dir.write("joint_limits.yaml",
            "joint_limits:\n  arm_left_joint_1_s:\n    has_velocity_limits: true\n"
            "    max_velocity: !!float 2\n    has_position_limits: true\n"
            "    min_position: -3.2\n    max_position: 3.2\n    has_jerk_limits: true\n"
            "    max_jerk: 100\n    has_effort_limits: false\n    max_effort: 0\n"
            "    angle_wraparound: false\n");
  const JointLimits limits = JointLimits::load(model(), planning);
  EXPECT_EQ(velocity(limits, "arm_left_joint_1_s"), 2.0);
}

TEST(JointLimits, AJointLimitsFileThatIsALinkToNothingIsAnError) {
  // Before: a joint_limits.yaml that is a link to nothing was taken for no file, silently.
  const testing::TempDir dir;
  const std::string planning = planningFile(dir);
  std::filesystem::create_symlink(dir.file("gone.yaml"), dir.file("joint_limits.yaml"));
  const Error e = errorOf([&] { JointLimits::load(model(), planning); });
  EXPECT_EQ(e.kind(), ErrorKind::Io) << e.what();
  EXPECT_TRUE(contains(e.what(), "joint_limits.yaml: cannot open the file: it does not exist"))
      << e.what();
}

TEST(JointLimits, ThePlanningFilesAccelerationsAreChecked) {
  const testing::TempDir dir;
  const Error unknown = errorOf([&] {
    JointLimits::load(model(), planningFile(dir, {{"elbow", 2.0}}));
  });
  EXPECT_EQ(unknown.kind(), ErrorKind::UnknownName);
  EXPECT_TRUE(contains(unknown.what(), "'elbow'")) << unknown.what();
  EXPECT_EQ(errorOf([&] {
              JointLimits::load(model(), planningFile(dir, {{"arm_left_joint_1_s", 0.0}}));
            }).kind(),
            ErrorKind::Schema);
  EXPECT_EQ(errorOf([&] {
              JointLimits::load(model(), planningFile(dir, {{"arm_left_joint_1_s", 1e-320}}));
            }).kind(),
            ErrorKind::Schema);
}

}  // namespace
}  // namespace rearrange::robot
