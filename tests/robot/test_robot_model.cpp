// Tests of RobotModel (robot/robot_model.hpp): the SDA10F URDF's kinematics against docs/robot.md,
// URDF features (mesh paths, capsules, mimic joints) and errors on bad input.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "rearrange/core/error.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/robot/robot_model.hpp"
#include "support/error_of.hpp"

namespace rearrange::robot {
namespace {

namespace fs = std::filesystem;

const std::string kUrdf = std::string(REARRANGE_DATA_DIR) + "/robots/sda10f.urdf";

const RobotModel& sda10f() {
  static const RobotModel model = RobotModel::loadUrdf(kUrdf);
  return model;
}

Eigen::Vector3d position(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL,
                         const std::string& link) {
  return X_WL[model.linkIndex(link)].translation();
}

TEST(Sda10f, AtZeroBothArmsPointSidewaysAsRobotMdSays) {
  const RobotModel& model = sda10f();
  EXPECT_EQ(model.variableCount(), 15);
  const auto X_WL = model.forwardKinematics(model.configuration());
  const struct {
    const char* link;
    double y;
  } expected[] = {{"link_1_s", 0.265}, {"link_2_l", 0.265},  {"link_3_e", 0.625},
                  {"link_4_u", 0.625}, {"link_5_r", 0.985},  {"link_6_b", 0.985},
                  {"link_7_t", 1.140}, {"link_tool0", 1.140}};
  for (const char* side : {"left", "right"}) {
    const double sign = std::string(side) == "left" ? 1.0 : -1.0;
    for (const auto& e : expected) {
      const std::string name = std::string("arm_") + side + "_" + e.link;
      const Eigen::Vector3d p = position(model, X_WL, name);
      EXPECT_NEAR(p.x(), 0.100, 1e-6) << name;
      EXPECT_NEAR(p.y(), sign * e.y, 1e-6) << name;
      EXPECT_NEAR(p.z(), 1.200, 1e-6) << name;
    }
    // tool0 z points outward along the arm.
    const Eigen::Isometry3d& X_WF =
        X_WL[model.linkIndex(std::string("arm_") + side + "_link_tool0")];
    EXPECT_NEAR(X_WF.linear().col(2).y(), sign, 1e-9) << side;
  }
  // The TCP sits 0.135 m along tool0 +z.
  EXPECT_NEAR(position(model, X_WL, "arm_left_tcp").y(), 1.140 + 0.135, 1e-6);
}

TEST(Sda10f, RightArmMirrorsTheLeftForEqualJointValues) {
  const RobotModel& model = sda10f();
  Rng rng(3);
  const char* joints[] = {"joint_1_s", "joint_2_l", "joint_3_e", "joint_4_u",
                          "joint_5_r", "joint_6_b", "joint_7_t"};
  for (int trial = 0; trial < 50; ++trial) {
    std::map<std::string, double> values;
    for (const char* j : joints) {
      const double v = rng.uniform(-1.5, 1.5);
      values[std::string("arm_left_") + j] = v;
      values[std::string("arm_right_") + j] = v;
    }
    const auto X_WL = model.forwardKinematics(model.configuration(values));
    for (const char* link : {"link_3_e", "link_5_r", "link_tool0"}) {
      const Eigen::Vector3d l = position(model, X_WL, std::string("arm_left_") + link);
      const Eigen::Vector3d r = position(model, X_WL, std::string("arm_right_") + link);
      EXPECT_NEAR(l.x(), r.x(), 1e-9);
      EXPECT_NEAR(l.y(), -r.y(), 1e-9);
      EXPECT_NEAR(l.z(), r.z(), 1e-9);
    }
  }
}

/// The left arm's joint table of docs/robot.md, multiplied out directly.
struct TableJoint {
  double xyz[3];
  double roll, yaw;
  double axisSign;  // axis is (0, 0, axisSign)
};
const TableJoint kLeftArm[7] = {{{0.100, 0.265, 0}, M_PI / 2, 0, -1}, {{0, 0, 0}, -M_PI / 2, 0, -1},
                                {{0, 0.360, 0}, M_PI / 2, 0, -1},     {{0, 0, 0}, -M_PI / 2, 0, +1},
                                {{0, 0.360, 0}, M_PI / 2, 0, +1},     {{0, 0, 0}, -M_PI / 2, 0, +1},
                                {{0, 0.155, 0}, -M_PI / 2, 0, -1}};

Eigen::Isometry3d origin(const double xyz[3], double roll, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return X;
}

TEST(Sda10f, ForwardKinematicsMatchesTheJointTableProduct) {
  const RobotModel& model = sda10f();
  Rng rng(11);
  const char* links[] = {"arm_left_link_1_s", "arm_left_link_2_l", "arm_left_link_3_e",
                         "arm_left_link_4_u", "arm_left_link_5_r", "arm_left_link_6_b",
                         "arm_left_link_7_t"};
  const char* joints[] = {"arm_left_joint_1_s", "arm_left_joint_2_l", "arm_left_joint_3_e",
                          "arm_left_joint_4_u", "arm_left_joint_5_r", "arm_left_joint_6_b",
                          "arm_left_joint_7_t"};
  for (int trial = 0; trial < 200; ++trial) {
    const double torso = rng.uniform(-2.9, 2.9);
    std::map<std::string, double> values{{"torso_joint_b1", torso}};
    double q[7];
    for (int i = 0; i < 7; ++i) values[joints[i]] = q[i] = rng.uniform(-1.9, 1.9);
    const auto X_WL = model.forwardKinematics(model.configuration(values));

    const double base[3] = {0, 0, 1.2};
    Eigen::Isometry3d X = origin(base, 0, 0) * Eigen::AngleAxisd(torso, Eigen::Vector3d::UnitZ());
    for (int i = 0; i < 7; ++i) {
      X = X * origin(kLeftArm[i].xyz, kLeftArm[i].roll, kLeftArm[i].yaw) *
          Eigen::AngleAxisd(kLeftArm[i].axisSign * q[i], Eigen::Vector3d::UnitZ());
      EXPECT_TRUE(X.isApprox(X_WL[model.linkIndex(links[i])], 1e-9)) << links[i];
    }
    const double zero[3] = {0, 0, 0}, tcp[3] = {0, 0, 0.135};
    X = X * origin(zero, 0, M_PI);
    EXPECT_TRUE(X.isApprox(X_WL[model.linkIndex("arm_left_link_tool0")], 1e-9));
    X = X * origin(tcp, 0, 0);
    EXPECT_LT((X.matrix() - X_WL[model.linkIndex("arm_left_tcp")].matrix()).cwiseAbs().maxCoeff(),
              1e-9);
  }
}

TEST(Sda10f, LimitsAndCollisionShapesComeFromTheUrdf) {
  const RobotModel& model = sda10f();
  const Joint& elbow = model.joint(model.jointIndex("arm_left_joint_3_e"));
  EXPECT_EQ(elbow.type, JointType::Revolute);
  EXPECT_DOUBLE_EQ(elbow.upper, 2.96706);
  EXPECT_DOUBLE_EQ(elbow.velocity, 2.96706);
  // Every capsule triple was merged: link_2_l holds one capsule of radius 0.099, length 0.165.
  const Link& upper = model.link(model.linkIndex("arm_left_link_2_l"));
  ASSERT_EQ(upper.collision.size(), 1u);
  EXPECT_EQ(upper.collision[0].shape.kind, geometry::ShapeKind::Capsule);
  EXPECT_DOUBLE_EQ(upper.collision[0].shape.radius, 0.099);
  EXPECT_NEAR(upper.collision[0].shape.length, 0.165, 1e-9);
  EXPECT_TRUE(upper.collision[0].X_FS.translation().isApprox(Eigen::Vector3d(0, 0.0825, 0.033)));
  EXPECT_EQ(model.link(model.linkIndex("arm_left_link_7_t")).collision[0].shape.kind,
            geometry::ShapeKind::Cylinder);
  EXPECT_EQ(model.link(model.linkIndex("arm_left_gripper_finger_pos_y")).collision.size(), 2u);
  // Links come after their parents.
  for (const Joint& joint : model.joints()) EXPECT_LT(joint.parentLink, joint.childLink);
}

TEST(Sda10f, ChainAndNameLookups) {
  const RobotModel& model = sda10f();
  const auto chain = model.chain(model.linkIndex("base_link"), model.linkIndex("arm_left_tcp"));
  ASSERT_EQ(chain.size(), 11u);  // base_link_torso, torso, 7 arm joints, tool0, tcp
  EXPECT_EQ(model.joint(chain[1]).name, "torso_joint_b1");
  EXPECT_EQ(model.joint(chain[2]).name, "arm_left_joint_1_s");
  try {
    model.chain(model.linkIndex("arm_left_link_3_e"), model.linkIndex("arm_right_link_7_t"));
    FAIL() << "a chain across arms was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Robot);
    EXPECT_EQ(e.source(), "arm_right_link_7_t");
  }
  EXPECT_EQ(model.findLink("no_such_link"), -1);
  try {
    model.configuration({{"arm_left_joint_8", 0.1}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::UnknownName);
    EXPECT_EQ(e.source(), "arm_left_joint_8");
  }
  EXPECT_THROW(model.configuration({{"arm_left_joint_tool0", 0.1}}), Error);
  EXPECT_THROW(model.forwardKinematics(Eigen::VectorXd::Zero(3)), Error);
}

/// URDF files written into a temporary directory.
class UrdfFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rearrange_urdf_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }
  static std::string robot(const std::string& body) {
    return "<robot name=\"r\">" + body + "</robot>";
  }
  ErrorKind kindOf(const std::string& path, const std::vector<std::string>& packages = {}) {
    try {
      RobotModel::loadUrdf(path, packages);
    } catch (const Error& e) {
      lastSource_ = e.source();
      lastMessage_ = e.what();
      return e.kind();
    }
    ADD_FAILURE() << path << " loaded";
    return ErrorKind::InvalidArgument;
  }
  fs::path dir_;
  std::string lastSource_, lastMessage_;
};

const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

TEST_F(UrdfFiles, ResolvesRelativeAndPackageMeshPaths) {
  write("meshes/tri.obj", kTriangleObj);
  write("pkgs/my_robot/meshes/tri.obj", kTriangleObj);
  const std::string path = write(
      "r.urdf", robot("<link name=\"a\"><collision><geometry><mesh filename=\"meshes/tri.obj\" "
                      "scale=\"2 2 2\"/>"
                      "</geometry></collision></link>"
                      "<link name=\"b\"><collision><geometry><mesh "
                      "filename=\"package://my_robot/meshes/tri.obj\"/>"
                      "</geometry></collision></link>"
                      "<joint name=\"j\" type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/>"
                      "<axis xyz=\"0 0 2\"/><limit lower=\"0\" upper=\"0.5\" effort=\"1\" "
                      "velocity=\"1\"/></joint>"));
  const RobotModel model = RobotModel::loadUrdf(path, {(dir_ / "pkgs").string()});
  const auto& a = model.link(model.linkIndex("a")).collision.at(0).shape;
  ASSERT_EQ(a.kind, geometry::ShapeKind::Mesh);
  EXPECT_DOUBLE_EQ(a.mesh->vertices[1].x(), 2.0);
  EXPECT_EQ(model.link(model.linkIndex("b")).collision.at(0).shape.kind, geometry::ShapeKind::Mesh);
  // The prismatic axis is normalised and moves the child link along it.
  const auto X_WL = model.forwardKinematics(model.configuration({{"j", 0.3}}));
  EXPECT_TRUE(X_WL[model.linkIndex("b")].translation().isApprox(Eigen::Vector3d(0, 0, 0.3)));

  // The package directory itself may be given too.
  EXPECT_NO_THROW(RobotModel::loadUrdf(path, {(dir_ / "pkgs" / "my_robot").string()}));
  // Without it the package is reported missing, naming the URDF, the link and the URI.
  EXPECT_EQ(kindOf(path), ErrorKind::MissingMesh);
  EXPECT_EQ(lastSource_, path);
  EXPECT_NE(lastMessage_.find("link 'b' collision mesh 'package://my_robot/meshes/tri.obj'"),
            std::string::npos)
      << lastMessage_;
}

TEST_F(UrdfFiles, APackageIsFoundByTheNameItsManifestGives) {
  // The folder is not named like the package, and lies two levels below the search directory.
  write("ws/src/robot_description_folder/package.xml",
        "<?xml version=\"1.0\"?>\n<package format=\"3\">\n  <name> my_robot </name>\n</package>\n");
  write("ws/src/robot_description_folder/meshes/tri.obj", kTriangleObj);
  write("ws/src/other/package.xml", "<package><name>other</name></package>");
  const std::string path = write(
      "r.urdf", robot("<link name=\"a\"><collision><geometry><mesh "
                      "filename=\"package://my_robot/meshes/tri.obj\"/></geometry></collision>"
                      "</link>"));
  const RobotModel model = RobotModel::loadUrdf(path, {(dir_ / "ws").string()});
  EXPECT_EQ(model.link(0).collision.at(0).shape.mesh->source,
            (dir_ / "ws/src/robot_description_folder/meshes/tri.obj").string());
  // ROS_PACKAGE_PATH is searched after the given directories.
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + (dir_ / "ws" / "src").string()).c_str(), 1);
  EXPECT_NO_THROW(RobotModel::loadUrdf(path));
  ::unsetenv("ROS_PACKAGE_PATH");
  // A file the package does not have names the package and its folder.
  const std::string missing = write(
      "m.urdf", robot("<link name=\"a\"><collision><geometry><mesh "
                      "filename=\"package://my_robot/meshes/none.obj\"/></geometry></collision>"
                      "</link>"));
  EXPECT_EQ(kindOf(missing, {(dir_ / "ws").string()}), ErrorKind::MissingMesh);
  EXPECT_NE(lastMessage_.find("package 'my_robot' (" +
                              (dir_ / "ws/src/robot_description_folder").string() +
                              ") has no file 'meshes/none.obj'"),
            std::string::npos)
      << lastMessage_;
}

TEST_F(UrdfFiles, APackageUriThatLeavesItsPackageIsRefused) {
  write("pkgs/my_robot/meshes/tri.obj", kTriangleObj);
  write("secret.obj", kTriangleObj);
  // The last: an absolute path after the package, which the path join would take as it is.
  for (const std::string& uri : std::vector<std::string>{
           "package://../secret.obj", "package://my_robot/../../secret.obj",
           "package:///secret.obj", "package://my_robot/" + (dir_ / "secret.obj").string()}) {
    const std::string path = write(
        "r.urdf", robot("<link name=\"a\"><collision><geometry><mesh filename=\"" + uri +
                        "\"/></geometry></collision></link>"));
    ASSERT_EQ(kindOf(path, {(dir_ / "pkgs").string(), (dir_ / "pkgs" / "my_robot").string()}),
              ErrorKind::Schema)
        << uri;
    EXPECT_EQ(lastSource_, path);
    EXPECT_NE(lastMessage_.find("would leave the package"), std::string::npos) << lastMessage_;
  }
}

TEST_F(UrdfFiles, MimicAndContinuousJoints) {
  const std::string path = write(
      "r.urdf",
      robot("<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>"
            "<joint name=\"spin\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>"
            "<axis xyz=\"0 0 1\"/></joint>"
            "<joint name=\"follow\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/>"
            "<origin xyz=\"1 0 0\"/><axis xyz=\"0 0 1\"/><mimic joint=\"spin\" multiplier=\"-1\"/>"
            "<limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>"));
  const RobotModel model = RobotModel::loadUrdf(path);
  EXPECT_EQ(model.variableCount(), 1);
  EXPECT_TRUE(std::isinf(model.joint(model.jointIndex("spin")).upper));
  const auto X_WL = model.forwardKinematics(model.configuration({{"spin", 0.7}}));
  // c turns back by the same angle: its orientation is the identity.
  EXPECT_TRUE(X_WL[model.linkIndex("c")].linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(X_WL[model.linkIndex("c")].translation().y(), std::sin(0.7), 1e-12);
  // A mimic joint's value sets its master's; given both, they must agree.
  const Eigen::VectorXd q = model.configuration({{"follow", 0.1}});
  EXPECT_DOUBLE_EQ(q[0], -0.1);
  EXPECT_EQ(model.configuration({{"spin", 0.4}, {"follow", -0.4}}),
            model.configuration({{"spin", 0.4}}));
  const Error e = rearrange::testing::errorOf([&] {
    model.configuration({{"spin", 0.4}, {"follow", 0.4}});
  });
  EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
  EXPECT_NE(std::string(e.what()).find("is not the one joint 'spin' gives it (-0.4)"),
            std::string::npos)
      << e.what();
}

TEST_F(UrdfFiles, AMimicOfAMimicIsRefusedWhateverItsName) {
  // Before: a mimic of the mimic `follow` named before it (`e_joint`, a sibling) was accepted and
  // never moved; named after it (`g_joint`), it was refused.
  for (const std::string name : {"e_joint", "g_joint"}) {
    const std::string path = write(
        name + ".urdf",
        robot("<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/><link name=\"d\"/>"
              "<joint name=\"spin\" type=\"continuous\"><parent link=\"a\"/><child "
              "link=\"b\"/><axis xyz=\"0 0 1\"/></joint>"
              "<joint name=\"follow\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/>"
              "<axis xyz=\"0 0 1\"/><mimic joint=\"spin\"/>"
              "<limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>"
              "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"b\"/><child "
              "link=\"d\"/><axis xyz=\"0 0 1\"/><mimic joint=\"follow\"/>"
              "<limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>"));
    const Error e = rearrange::testing::errorOf([&] { RobotModel::loadUrdf(path); });
    EXPECT_EQ(e.kind(), ErrorKind::Robot) << name;
    EXPECT_NE(std::string(e.what()).find("joint '" + name +
                                         "' mimics 'follow', which is not a movable, non-mimic "
                                         "joint"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(UrdfFiles, AJointVelocityLimitOfZeroOrBelowIsRefusedNamingTheJoint) {
  // Before: velocity="0" (or below) was read as no limit, and export shortened the trajectory;
  // a positive 1e-320 timed a move as infinitely long (the limits' range, kMinJointRate).
  for (const std::string velocity : {"0", "-1", "1e-320", "1e7"}) {
    const std::string path =
        write("v.urdf", robot("<link name=\"a\"/><link name=\"b\"/>"
                              "<joint name=\"elbow\" type=\"revolute\"><parent link=\"a\"/>"
                              "<child link=\"b\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" "
                              "upper=\"1\" effort=\"1\" velocity=\"" +
                              velocity + "\"/></joint>"));
    try {
      RobotModel::loadUrdf(path);
      ADD_FAILURE() << "velocity " << velocity << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Robot);
      EXPECT_EQ(e.source(), path);
      EXPECT_NE(e.reason().find("joint 'elbow': velocity limit"), std::string::npos)
          << e.reason();
    }
  }
}

TEST_F(UrdfFiles, ACollisionShapeOfABadSizeIsRefusedNamingTheLinkAndTheValue) {
  // Before: urdfdom dropped a shape whose size did not parse (the link had no collision shape),
  // and a radius of 1e300 or 1e-320 was taken.
  const std::vector<std::pair<std::string, std::string>> shapes = {
      {"<sphere radius=\"nan\"/>", "radius [nan]"},
      {"<sphere radius=\"inf\"/>", "radius [inf]"},
      {"<sphere radius=\"abc\"/>", "radius [abc]"},
      {"<box size=\"nan 1 1\"/>", "[nan]"},
      {"<cylinder radius=\"nan\" length=\"1\"/>", "radius [nan]"},
      {"<sphere radius=\"1e300\"/>", "sphere radius 1e+300 is out of range [0.0001, 1000] m"},
      {"<sphere radius=\"1e-320\"/>", "sphere radius 9.99989e-321 is out of range"},
      {"<box size=\"1 2000 1\"/>", "box size y 2000 is out of range"},
      {"<cylinder radius=\"0.1\" length=\"-1\"/>", "cylinder length -1 is out of range"}};
  for (const auto& [shape, why] : shapes) {
    const std::string path = write("s.urdf", robot("<link name=\"forearm\"><collision><geometry>" +
                                                   shape + "</geometry></collision></link>"));
    kindOf(path);
    EXPECT_EQ(lastSource_, path) << shape;
    EXPECT_NE(lastMessage_.find(why), std::string::npos) << shape << ": " << lastMessage_;
    EXPECT_NE(lastMessage_.find("forearm"), std::string::npos) << shape << ": " << lastMessage_;
  }
}

TEST_F(UrdfFiles, AJointLimitBeyondTheMagnitudeBoundIsRefused) {
  // Before: limits of -1e308 and 1e308 were taken, an interval of infinite width.
  const std::string path =
      write("l.urdf", robot("<link name=\"a\"/><link name=\"b\"/>"
                            "<joint name=\"elbow\" type=\"revolute\"><parent link=\"a\"/>"
                            "<child link=\"b\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1e308\" "
                            "upper=\"1e308\" effort=\"1\" velocity=\"1\"/></joint>"));
  EXPECT_EQ(kindOf(path), ErrorKind::Robot);
  EXPECT_EQ(lastSource_, path);
  EXPECT_NE(lastMessage_.find("joint 'elbow' has limit -1e+308"), std::string::npos)
      << lastMessage_;
}

TEST_F(UrdfFiles, MoreLinksThanTheBoundAreRefused) {
  // Before: links without geometry were never counted, and every check walks them: 5 000 took
  // `scene` 16 s, 20 000 past 60 s.
  const auto chain = [&](std::size_t links) {
    std::string body = "<link name=\"l0\"/>";
    for (std::size_t i = 1; i < links; ++i)
      body += "<link name=\"l" + std::to_string(i) + "\"/><joint name=\"j" + std::to_string(i) +
              "\" type=\"fixed\"><parent link=\"l" + std::to_string(i - 1) + "\"/><child link=\"l" +
              std::to_string(i) + "\"/></joint>";
    return write("chain" + std::to_string(links) + ".urdf", robot(body));
  };
  EXPECT_EQ(RobotModel::loadUrdf(chain(kMaxRobotLinks)).links().size(), kMaxRobotLinks);
  const std::string beyond = chain(kMaxRobotLinks + 1);
  EXPECT_EQ(kindOf(beyond), ErrorKind::Robot);
  EXPECT_EQ(lastSource_, beyond);
  EXPECT_NE(lastMessage_.find("the robot has 501 links, more than the 500 a robot may have"),
            std::string::npos)
      << lastMessage_;
}

TEST_F(UrdfFiles, BadFilesRaiseTheRightKindNamingTheFile) {
  const std::string missing = (dir_ / "missing.urdf").string();
  EXPECT_EQ(kindOf(missing), ErrorKind::Io);
  EXPECT_EQ(lastSource_, missing);

  const std::string xml = write("bad_xml.urdf", "<robot name=\"r\"><link name=\"a\"></robot");
  EXPECT_EQ(kindOf(xml), ErrorKind::Parse);
  EXPECT_EQ(lastSource_, xml);

  const std::string dangling =
      write("dangling.urdf",
            robot("<link name=\"a\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/>"
                  "<child link=\"nowhere\"/></joint>"));
  EXPECT_EQ(kindOf(dangling), ErrorKind::Parse);

  const std::string floating =
      write("floating.urdf",
            robot("<link name=\"a\"/><link name=\"b\"/><joint name=\"free\" type=\"floating\">"
                  "<parent link=\"a\"/><child link=\"b\"/></joint>"));
  EXPECT_EQ(kindOf(floating), ErrorKind::Robot);
  EXPECT_NE(lastMessage_.find("free"), std::string::npos);
  EXPECT_NE(lastMessage_.find("floating"), std::string::npos);

  const std::string planar = write(
      "planar.urdf", robot("<link name=\"a\"/><link name=\"b\"/><joint name=\"p\" type=\"planar\">"
                           "<parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/></joint>"));
  EXPECT_EQ(kindOf(planar), ErrorKind::Robot);

  const std::string noMesh =
      write("no_mesh.urdf",
            robot("<link name=\"a\"><collision><geometry><mesh filename=\"gone.stl\"/></geometry>"
                  "</collision></link>"));
  EXPECT_EQ(kindOf(noMesh), ErrorKind::MissingMesh);
  EXPECT_EQ(lastSource_, noMesh);
  EXPECT_NE(lastMessage_.find("link 'a' collision mesh '" + (dir_ / "gone.stl").string() + "'"),
            std::string::npos)
      << lastMessage_;
}

}  // namespace
}  // namespace rearrange::robot
