// The viewer's data document and page, without a browser: the camera projection three.js uses,
// shapes, the robot's link poses per frame by forward kinematics, and the page's embedding.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "rearrange/arm/arm_world.hpp"
#include "rearrange/viz/viewer_page.hpp"
#include "support/page_data.hpp"

namespace rearrange::viz {
namespace {

const std::string kData = REARRANGE_DATA_DIR;

TEST(Camera, ProjectsLikeAThreeJsPerspectiveCamera) {
  Camera c;
  c.position = Eigen::Vector3d(0, -2, 0);
  c.target = Eigen::Vector3d::Zero();
  c.fovDegrees = 90.0;  // tan(45 deg) = 1: a point at depth d and height d is at the top edge
  const auto centre = c.project(Eigen::Vector3d::Zero(), 800, 400);
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x(), 400, 1e-9);
  EXPECT_NEAR(centre->y(), 200, 1e-9);
  const auto top = c.project(Eigen::Vector3d(0, 0, 2), 800, 400);  // up is +z: top edge
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->y(), 0, 1e-9);
  EXPECT_NEAR(top->x(), 400, 1e-9);
  // Looking along +y with z up, +x is to the right; the horizontal extent is aspect times wider.
  const auto right = c.project(Eigen::Vector3d(2, 0, 0), 800, 400);
  ASSERT_TRUE(right);
  EXPECT_NEAR(right->x(), 400 + 200, 1e-9);
  EXPECT_FALSE(c.project(Eigen::Vector3d(0, -3, 0), 800, 400));  // behind the camera
}

TEST(Camera, FramingLooksAtTheWorkFromTheFrontRight) {
  geometry::Aabb work;
  work.extend(Eigen::Vector3d(0.5, 0.0, 0.8));
  work.extend(Eigen::Vector3d(0.8, 0.6, 1.0));
  const Camera c = Camera::framing(work, work);
  EXPECT_TRUE(c.target.isApprox(Eigen::Vector3d(0.65, 0.3, 0.9)));
  EXPECT_GT(c.position.x(), c.target.x());
  EXPECT_LT(c.position.y(), c.target.y());
  EXPECT_GT(c.position.z(), c.target.z());
  for (const Eigen::Vector3d& corner : {work.min, work.max}) {
    const auto p = c.project(corner, 1366, 768);
    ASSERT_TRUE(p);
    EXPECT_GT(p->x(), 0);
    EXPECT_LT(p->x(), 1366);
    EXPECT_GT(p->y(), 0);
    EXPECT_LT(p->y(), 768);
  }
}

TEST(ShapeJson, PrimitivesAndMeshes) {
  EXPECT_EQ(shapeJson(geometry::Shape::box({1, 2, 3})).dump(),
            R"({"size":[1.0,2.0,3.0],"type":"box"})");
  EXPECT_EQ(shapeJson(geometry::Shape::cylinder(0.02, 0.14)).at("type"), "cylinder");
  auto mesh = std::make_shared<geometry::TriangleMesh>();
  mesh->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh->triangles = {{0, 1, 2}};
  const nlohmann::json m = shapeJson(geometry::Shape::fromMesh(mesh));
  EXPECT_EQ(m.at("vertices").size(), 9u);
  EXPECT_EQ(m.at("triangles"), nlohmann::json({0, 1, 2}));
}

TEST(ObjectColour, DistinctAndSaturated) {
  for (std::size_t i = 0; i < 16; ++i) {
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(objectColour(i), objectColour(j));
    const std::string c = objectColour(i);
    const int r = std::stoi(c.substr(1, 2), nullptr, 16),
              g = std::stoi(c.substr(3, 2), nullptr, 16),
              b = std::stoi(c.substr(5, 2), nullptr, 16);
    EXPECT_GT(std::max({r, g, b}) - std::min({r, g, b}), 90) << c;  // not grey
  }
}

TEST(ViewerData, ProblemModeDrawsTheRobotAtHomeByForwardKinematics) {
  const world::Problem problem =
      world::Problem::load(kData + "/problems/shelf_nonmonotone_swap.json");
  const auto armWorld = arm::ArmWorld::load(problem.scene->source);
  ViewerInput input;
  input.title = "swap";
  input.armWorld = armWorld.get();
  input.problem = &problem;
  const nlohmann::json data = viewerData(input);
  EXPECT_EQ(data.at("mode"), "problem");
  EXPECT_EQ(data.at("frames").at("count"), 1);
  EXPECT_EQ(data.at("objects").size(), problem.objects.size());
  EXPECT_EQ(data.at("obstacles").size(), problem.scene->obstacles.size());
  // The tip link's pose in frame 0 is the planning group's tip pose at home.
  const robot::RobotModel& model = armWorld->model();
  const std::string tip = model.link(armWorld->group().tipLink()).name;
  const nlohmann::json& links = data.at("links");
  bool found = false;
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].at("name") != tip) continue;
    found = true;
    const Eigen::Isometry3d X = rearrange::testing::poseAt(data.at("static_link_poses"), 7 * i);
    EXPECT_TRUE(X.isApprox(armWorld->group().tipPose(armWorld->home()), 1e-4));
  }
  // The tip has no collision shape of its own; its fingers do, and move with the group.
  if (!found) {
    const auto& moving = data.at("frames").at("moving_links");
    EXPECT_FALSE(moving.empty());
  }
  const std::string page = viewerPage(data);
  EXPECT_EQ(pageData(page), data);
  // Our five scripts, each closed once: no embedded text ends one early.
  std::size_t closes = 0;
  for (std::size_t at = page.find("</script"); at != std::string::npos;
       at = page.find("</script", at + 1))
    ++closes;
  EXPECT_EQ(closes, 5u);
  EXPECT_NE(page.find("MIT License"), std::string::npos);
  EXPECT_EQ(page.find("<script src"), std::string::npos);  // nothing is fetched
  EXPECT_EQ(page.find("<link"), std::string::npos);
}

TEST(ViewerData, NamesThatLookLikeMarkupStayInsideTheDataScript) {
  const world::Problem problem =
      world::Problem::load(kData + "/problems/shelf_nonmonotone_swap.json");
  const auto armWorld = arm::ArmWorld::load(problem.scene->source);
  ViewerInput input;
  input.title = "</script><script>alert(1)</script>";
  input.armWorld = armWorld.get();
  const nlohmann::json data = viewerData(input);
  const std::string page = viewerPage(data);
  EXPECT_EQ(page.find("<script>alert"), std::string::npos);
  EXPECT_EQ(pageData(page).at("title"), input.title);
}

}  // namespace
}  // namespace rearrange::viz
