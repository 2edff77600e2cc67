// Tests of RobotSetup::load (robot/robot_setup.hpp): the SDA10F planning description and errors
// on bad planning files.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rearrange/core/error.hpp"
#include "rearrange/robot/robot_setup.hpp"

namespace rearrange::robot {
namespace {

namespace fs = std::filesystem;

const std::string kPlanning = std::string(REARRANGE_DATA_DIR) + "/robots/sda10f.planning.json";

TEST(RobotSetup, LoadsTheSda10fPlanningDescription) {
  const RobotSetup setup = RobotSetup::load(kPlanning);
  EXPECT_EQ(setup.source, kPlanning);
  ASSERT_TRUE(setup.group);
  EXPECT_EQ(setup.group->dof(), 7);
  EXPECT_EQ(setup.model->link(setup.group->tipLink()).name, "arm_left_tcp");
  EXPECT_EQ(setup.group->jointNames().front(), "arm_left_joint_1_s");
  EXPECT_EQ(setup.group->jointNames().back(), "arm_left_joint_7_t");
  EXPECT_TRUE(setup.group->withinLimits(setup.home));
  const Eigen::VectorXd& fixed = setup.group->fixedConfiguration();
  auto value = [&](const std::string& joint) {
    return fixed[setup.model->joint(setup.model->jointIndex(joint)).variable];
  };
  EXPECT_DOUBLE_EQ(value("torso_joint_b1"), 0.0);
  EXPECT_DOUBLE_EQ(value("arm_right_joint_2_l"), -1.2);
  EXPECT_FALSE(setup.allowedCollisions.empty());

  // The tucked right arm stays behind x = 0.25 and right of y = -0.05 (out of the left arm's
  // workspace in front and to the left); home is high and close to the body.
  const auto X_WL = setup.model->forwardKinematics(setup.group->fullConfiguration(setup.home));
  for (std::size_t l = 0; l < setup.model->links().size(); ++l) {
    const std::string& name = setup.model->links()[l].name;
    for (const geometry::PlacedShape& s : setup.model->links()[l].collision) {
      const geometry::Aabb box = geometry::computeAabb(s.shape, X_WL[l] * s.X_FS);
      if (name.rfind("arm_right_", 0) == 0) {
        EXPECT_LT(box.max.x(), 0.25) << name;
        EXPECT_LT(box.max.y(), -0.05) << name;
      }
      if (name.rfind("arm_left_", 0) == 0) {
        EXPECT_LT(box.max.x(), 0.35) << name;
        EXPECT_GT(box.min.z(), 1.0) << name;
      }
    }
  }
}

/// Planning files written into a temporary directory, pointing at the real URDF.
class PlanningFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rearrange_planning_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// A valid description with `replace` substituted for `find`.
  std::string write(const std::string& find = "", const std::string& replace = "") {
    std::string text = R"({
      "urdf": ")" + std::string(REARRANGE_DATA_DIR) +
                       R"(/robots/sda10f.urdf",
      "group": {"base_link": "base_link", "tip_link": "arm_left_tcp",
                "joints": ["arm_left_joint_1_s", "arm_left_joint_2_l"]},
      "fixed_joints": {"torso_joint_b1": 0.5},
      "home": {"arm_left_joint_1_s": 0.1, "arm_left_joint_2_l": 0.2},
      "allowed_collisions": [["arm_left_link_1_s", "torso_link_b1"]]
    })";
    if (!find.empty()) {
      const std::size_t at = text.find(find);
      EXPECT_NE(at, std::string::npos) << find;
      text.replace(at, find.size(), replace);
    }
    const fs::path path = dir_ / "planning.json";
    std::ofstream(path) << text;
    return path.string();
  }
  ErrorKind kindOf(const std::string& path) {
    try {
      RobotSetup::load(path);
    } catch (const Error& e) {
      message_ = e.what();
      return e.kind();
    }
    ADD_FAILURE() << "loaded";
    return ErrorKind::InvalidArgument;
  }
  fs::path dir_;
  std::string message_;
};

TEST_F(PlanningFiles, AValidFileLoads) {
  const RobotSetup setup = RobotSetup::load(write());
  EXPECT_EQ(setup.group->dof(), 2);
  EXPECT_DOUBLE_EQ(setup.home[1], 0.2);
  ASSERT_EQ(setup.allowedCollisions.size(), 1u);
}

TEST_F(PlanningFiles, BadFilesRaiseTheRightKind) {
  EXPECT_EQ(kindOf((dir_ / "none.json").string()), ErrorKind::Io);
  EXPECT_EQ(kindOf(write("\"urdf\":", "\"urdf\" ")), ErrorKind::Parse);
  EXPECT_EQ(kindOf(write("\"home\":", "\"homes\":")), ErrorKind::Schema);
  EXPECT_NE(message_.find("home"), std::string::npos);
  EXPECT_EQ(kindOf(write("\"arm_left_joint_2_l\": 0.2", "\"arm_left_joint_2_l\": \"up\"")),
            ErrorKind::Schema);
  EXPECT_EQ(kindOf(write(", \"arm_left_joint_2_l\": 0.2", "")), ErrorKind::Schema);
  EXPECT_NE(message_.find("arm_left_joint_2_l"), std::string::npos);
  EXPECT_EQ(kindOf(write("\"arm_left_joint_2_l\": 0.2", "\"arm_left_joint_2_l\": 2.5")),
            ErrorKind::Schema);
  EXPECT_EQ(kindOf(write("\"torso_joint_b1\": 0.5", "\"torso_joint_b9\": 0.5")),
            ErrorKind::UnknownName);
  EXPECT_EQ(
      kindOf(write("\"tip_link\": \"arm_left_tcp\"", "\"tip_link\": \"arm_right_link_tool0\"")),
      ErrorKind::Robot);
  EXPECT_EQ(kindOf(write("[\"arm_left_link_1_s\", \"torso_link_b1\"]", "[\"arm_left_link_1_s\"]")),
            ErrorKind::Schema);
  EXPECT_EQ(kindOf(write("sda10f.urdf", "missing.urdf")), ErrorKind::Io);
}

TEST_F(PlanningFiles, ErrorsOfTheUrdfAndOfNamesItLacksNameThePlanningFile) {
  // Before: "missing.urdf: cannot open the file" and "nolink: no such link in robot '...'",
  // without the planning file that named them.
  std::string path = write("sda10f.urdf", "missing.urdf");
  EXPECT_EQ(kindOf(path), ErrorKind::Io);
  EXPECT_NE(message_.find(path + ": "), std::string::npos) << message_;
  EXPECT_NE(message_.find("missing.urdf: cannot open the file"), std::string::npos) << message_;
  path = write("[\"arm_left_link_1_s\", \"torso_link_b1\"]", "[\"arm_left_link_1_s\", \"nolink\"]");
  EXPECT_EQ(kindOf(path), ErrorKind::UnknownName);
  EXPECT_NE(message_.find(path + ": nolink: no such link"), std::string::npos) << message_;
}

TEST_F(PlanningFiles, AFixedJointValueOutsideItsLimitsIsRefusedNamingTheJoint) {
  // Before: home values outside the limits were refused, fixed joint values of 100 were taken.
  const std::string path = write("\"torso_joint_b1\": 0.5", "\"torso_joint_b1\": 100");
  EXPECT_EQ(kindOf(path), ErrorKind::Schema);
  EXPECT_NE(message_.find(path), std::string::npos) << message_;
  EXPECT_NE(message_.find("fixed joint 'torso_joint_b1' = 100 is outside its limits [-2.96706, "
                          "2.96706]"),
            std::string::npos)
      << message_;
}

TEST_F(PlanningFiles, UnknownKeysAreSchemaErrorsNamingTheKey) {
  // A typo would otherwise load no pairs, and fail later as "home configuration collides".
  EXPECT_EQ(kindOf(write("\"allowed_collisions\":", "\"alowed_collisions\":")), ErrorKind::Schema);
  EXPECT_NE(message_.find("unknown field 'alowed_collisions'"), std::string::npos) << message_;
  EXPECT_NE(message_.find("planning.json"), std::string::npos) << message_;
  EXPECT_EQ(kindOf(write("\"tip_link\":", "\"tip\":")), ErrorKind::Schema);
  EXPECT_NE(message_.find("unknown field 'tip'"), std::string::npos) << message_;
  EXPECT_NE(message_.find("group"), std::string::npos) << message_;
  // The notes the shipped file carries are known keys.
  const RobotSetup setup = RobotSetup::load(write(
      "\"urdf\":", "\"description\": \"notes\", \"allowed_collisions_source\": \"x\", \"urdf\":"));
  EXPECT_EQ(setup.allowedCollisions.size(), 1u);
}

}  // namespace
}  // namespace rearrange::robot
