// Tests of CollisionChecker, PlacementSet, HeldObject and collisionFreeIk
// (collision/collision_checker.hpp, collision/collision_free_ik.hpp) on the SDA10F planning group.

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "rearrange/collision/collision_free_ik.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/geometry/shape_collision.hpp"
#include "rearrange/robot/planning_group.hpp"
#include "rearrange/robot/robot_model.hpp"
#include "rearrange/robot/robot_setup.hpp"
#include "support/sda10f_setup.hpp"

namespace rearrange::collision {
namespace {

const robot::RobotSetup& setup() { return testing::sda10fSetup(); }

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

geometry::PlacedShape box(const std::string& name, const Eigen::Vector3d& size,
                          const Eigen::Vector3d& centre) {
  geometry::PlacedShape p;
  p.shape = geometry::Shape::box(size);
  p.X_FS = translation(centre.x(), centre.y(), centre.z());
  p.name = name;
  return p;
}

/// A table in front of the left arm, top at z = 0.75.
std::vector<geometry::PlacedShape> table() {
  return {box("table", {0.6, 1.0, 0.05}, {0.75, 0.35, 0.725})};
}

CollisionChecker checker(std::vector<geometry::PlacedShape> obstacles = {}) {
  return CollisionChecker(setup().group, std::move(obstacles),
                          AllowedCollisions(setup().allowedCollisions));
}

GroupConfiguration config(std::initializer_list<double> values) {
  GroupConfiguration q(values.size());
  int i = 0;
  for (double v : values) q[i++] = v;
  return q;
}

/// Side grasp X_OG at yaw theta and height h (the shared convention: z_G = -(cos, sin, 0),
/// x_G = +z_O, y_G = z_G x x_G), written out here independently of the world layer.
Eigen::Isometry3d sideGrasp(double theta, double h) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d z(-std::cos(theta), -std::sin(theta), 0), x(0, 0, 1);
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = Eigen::Vector3d(0, 0, h);
  return X;
}

const geometry::Shape kCan = geometry::Shape::cylinder(0.033, 0.12);

/// The object frame's origin is its bottom face: the cylinder shape's frame sits h/2 above it.
PreparedShape canShape() { return PreparedShape(kCan); }
Eigen::Isometry3d canPose(double x, double y, double z) { return translation(x, y, z + 0.06); }

TEST(CollisionChecker, HomeAndZeroAreValid) {
  const CollisionChecker c = checker(table());
  EXPECT_TRUE(c.isValid(setup().home));
  EXPECT_TRUE(c.isValid(GroupConfiguration::Zero(7)));
  EXPECT_FALSE(c.isValid(config({0, 2.5, 0, 0, 0, 0, 0})));  // outside the joint limits
  EXPECT_THROW(c.isValid(GroupConfiguration::Zero(3)), Error);
}

TEST(CollisionChecker, AllowedCollisionsHoldTheAdjacentPairs) {
  const CollisionChecker c = checker();
  const AllowedCollisions& acm = c.allowedCollisions();
  EXPECT_TRUE(acm.allowed("torso_link_b1", "arm_left_link_1_s"));
  EXPECT_TRUE(acm.allowed("arm_left_link_2_l", "arm_left_link_1_s"));
  EXPECT_TRUE(acm.allowed("arm_left_link_6_b", "arm_left_link_7_t"));
  EXPECT_TRUE(acm.allowed("torso_base_link", "torso_link_b1"));
  // Adjacent through tool0, which has no geometry.
  EXPECT_TRUE(acm.allowed("arm_left_link_7_t", "arm_left_gripper_body"));
  // Adjacency is added even with an empty list.
  const CollisionChecker bare(setup().group);
  EXPECT_TRUE(bare.allowedCollisions().allowed("arm_left_link_3_e", "arm_left_link_4_u"));
  EXPECT_FALSE(bare.allowedCollisions().allowed("arm_left_link_3_e", "torso_link_b1"));
  EXPECT_THROW(
      CollisionChecker(
          setup().group, {},
          AllowedCollisions({AllowedCollisions::Pair("arm_left_link_3_e", "no_such_link")})),
      Error);
}

// Links that keep their relative pose while the group moves (fingers held by joints outside the
// group, neither the other's parent) are one rigid body: whether they touch never changes. A
// pair apart is listed among the tested pairs (a sampled matrix calls it Never) and never checked
// again; a pair in contact stays checked, so every configuration is in self-collision as before.
// A mimic of a group joint moves with the group, so its link is checked.
TEST(CollisionChecker, PairsOfOneRigidBodyAreCheckedOnce) {
  const auto box = [](const std::string& at) {
    return "<collision><origin xyz=\"" + at +
           "\"/><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision>";
  };
  const auto joint = [](const std::string& name, const std::string& type,
                        const std::string& parent, const std::string& child,
                        const std::string& extra = "") {
    return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
           "\"/><child link=\"" + child +
           "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
           "velocity=\"1\"/>" + extra + "</joint>";
  };
  const std::string urdf =
      "<robot name=\"r\"><link name=\"base\"/><link name=\"arm\"/><link name=\"finger\">" +
      box("0 0 0") + "</link><link name=\"pad\">" + box("0 0 0") + "</link><link name=\"far\">" +
      box("0.5 0 0") + "</link><link name=\"follower\">" + box("0 0 0") +
      "</link><link name=\"tip\"/>" + joint("j", "revolute", "base", "arm") +
      joint("finger_joint", "prismatic", "arm", "finger") +
      joint("pad_joint", "revolute", "arm", "pad") + joint("far_joint", "revolute", "arm", "far") +
      joint("tip_joint", "fixed", "arm", "tip") +
      joint("follower_joint", "revolute", "base", "follower", "<mimic joint=\"j\" multiplier=\"-1\"/>") +
      "</robot>";
  const auto model = std::make_shared<const robot::RobotModel>(
      robot::RobotModel::parseUrdf(urdf, "rigid.urdf", "."));
  const auto group = std::make_shared<const robot::PlanningGroup>(
      model, "base", "tip", std::vector<std::string>{"j"}, model->configuration());
  const CollisionChecker c(group);
  const auto has = [](const std::vector<AllowedCollisions::Pair>& pairs, const std::string& a,
                      const std::string& b) {
    return std::find(pairs.begin(), pairs.end(), AllowedCollisions::Pair(a, b)) != pairs.end() ||
           std::find(pairs.begin(), pairs.end(), AllowedCollisions::Pair(b, a)) != pairs.end();
  };
  EXPECT_TRUE(has(c.testedLinkPairs(), "finger", "far"));
  EXPECT_TRUE(has(c.testedLinkPairs(), "finger", "pad"));
  for (const double q : {0.0, 0.5}) {
    const std::vector<AllowedCollisions::Pair> hits = c.selfCollisions(config({q}));
    EXPECT_TRUE(has(hits, "finger", "pad")) << q;
    EXPECT_FALSE(has(hits, "finger", "far")) << q;
    EXPECT_TRUE(c.inSelfCollision(config({q})));
  }
  // The follower turns against the arm: at 0.5 each box is turned 1 rad from the other, still
  // overlapping, and it is reported with the finger.
  EXPECT_TRUE(has(c.selfCollisions(config({0.5})), "finger", "follower"));
}

TEST(CollisionChecker, ForearmFoldedIntoTheTorsoIsSelfCollision) {
  const CollisionChecker c = checker();
  const GroupConfiguration folded = config({1.0, 1.0, 0.0, -2.0, 0.0, 0.0, 0.0});
  EXPECT_TRUE(c.inSelfCollision(folded));
  EXPECT_FALSE(c.isValid(folded));
  const auto pairs = c.selfCollisions(folded);
  ASSERT_FALSE(pairs.empty());
  bool torso = false;
  for (const auto& [a, b] : pairs) torso |= a == "torso_link_b1" || b == "torso_link_b1";
  EXPECT_TRUE(torso);
  EXPECT_FALSE(c.inSelfCollision(setup().home));
  EXPECT_TRUE(c.selfCollisions(setup().home).empty());
}

TEST(CollisionChecker, ArmThroughATableCollidesAndAboveItIsFree) {
  const CollisionChecker free = checker(), withTable = checker(table());
  Rng rng(4);
  // Gripper pointing down, TCP 3 cm inside the table top.
  Eigen::Isometry3d X_WG = translation(0.65, 0.35, 0.72);
  X_WG.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto inside = collisionFreeIk(free, X_WG, rng);
  ASSERT_FALSE(inside.empty());
  EXPECT_TRUE(withTable.collidesWithObstacles(inside[0]));
  EXPECT_FALSE(withTable.isValid(inside[0]));
  EXPECT_TRUE(collisionFreeIk(withTable, X_WG, rng, {}, inside).empty());
  // 20 cm above the table the same orientation has valid solutions.
  X_WG.translation().z() = 0.95;
  const auto above = collisionFreeIk(withTable, X_WG, rng);
  ASSERT_FALSE(above.empty());
  EXPECT_TRUE(withTable.isValid(above[0]));
  EXPECT_LT(robot::poseError(setup().group->tipPose(above[0]), X_WG).position, 1e-5);
}

/// A can at a side grasp in front of the robot, and collision-free grasp configurations for it.
struct GraspScene {
  Eigen::Isometry3d X_WO = translation(0.65, 0.45, 0.75);
  Eigen::Isometry3d X_OG = sideGrasp(M_PI, 0.06);  // the gripper comes from -x, i.e. from the robot
  std::vector<GroupConfiguration> grasps;
  GraspScene(const CollisionChecker& c) {
    Rng rng(6);
    robot::IkOptions options;
    options.maxSolutions = 3;
    grasps = collisionFreeIk(c, X_WO * X_OG, rng, options);
  }
};

TEST(CollisionChecker, OpenGripperClearsTheObjectItGraspsButNotAShiftedOne) {
  const CollisionChecker c = checker(table());
  const GraspScene scene(c);
  ASSERT_FALSE(scene.grasps.empty());
  const PreparedShape can = canShape();
  const Eigen::Isometry3d X_WS = scene.X_WO * translation(0, 0, 0.06);
  for (const GroupConfiguration& q : scene.grasps) {
    EXPECT_FALSE(c.collidesWithObject(q, can, X_WS));
    // 2 cm along the closing direction y_G the can touches a pad.
    const Eigen::Vector3d y_G = (scene.X_WO * scene.X_OG).linear().col(1);
    Eigen::Isometry3d shifted = X_WS;
    shifted.translation() += 0.02 * y_G;
    EXPECT_TRUE(c.collidesWithObject(q, can, shifted));
    // A can wider than the open gripper collides where it stands.
    EXPECT_TRUE(
        c.collidesWithObject(q, PreparedShape(geometry::Shape::cylinder(0.046, 0.12)), X_WS));
  }
}

TEST(CollisionChecker, HeldObjectMayTouchTheGripperButNotObstacles) {
  const CollisionChecker c = checker(table());
  const GraspScene scene(c);
  ASSERT_FALSE(scene.grasps.empty());
  const GroupConfiguration& q = scene.grasps[0];
  // A held can wide enough to press into both pads: that contact is allowed.
  HeldObject held{PreparedShape(geometry::Shape::cylinder(0.046, 0.12)),
                  scene.X_OG.inverse() * translation(0, 0, 0.06)};
  EXPECT_TRUE(c.isValid(q, &held));
  // The can as grasped stands on the table: resting on it is no collision, even 0.5 mm deep (IK
  // and placement round-off), but 2 mm deep is.
  const Eigen::Isometry3d X_GO = scene.X_OG.inverse() * translation(0, 0, 0.06);
  const HeldObject resting{canShape(), X_GO};
  EXPECT_FALSE(c.collidesWithObstacles(q, &resting));
  const HeldObject sunk{canShape(), X_GO * translation(0, 0, -0.0005)};
  EXPECT_FALSE(c.collidesWithObstacles(q, &sunk));
  const HeldObject deep{canShape(), X_GO * translation(0, 0, -0.002)};
  EXPECT_TRUE(c.collidesWithObstacles(q, &deep));
  // A held object reaching down into the table collides; without it the arm is free.
  HeldObject tall{PreparedShape(geometry::Shape::cylinder(0.03, 0.3)),
                  scene.X_OG.inverse() * translation(0, 0, 0.0)};
  EXPECT_TRUE(c.collidesWithObstacles(q, &tall));
  EXPECT_FALSE(c.isValid(q, &tall));
  EXPECT_FALSE(c.collidesWithObstacles(q));
  // A held object placed inside the torso hits a non-gripper robot link; in free space it does not.
  const Eigen::Isometry3d X_WG = setup().group->tipPose(setup().home);
  const HeldObject inTorso{canShape(), X_WG.inverse() * translation(0.05, 0.0, 1.1)};
  const HeldObject inFront{canShape(), X_WG.inverse() * translation(0.6, 0.3, 1.5)};
  const CollisionChecker noScene = checker();
  EXPECT_TRUE(noScene.collidesWithObstacles(setup().home, &inTorso));
  EXPECT_FALSE(noScene.collidesWithObstacles(setup().home, &inFront));
  EXPECT_TRUE(noScene.isValid(setup().home, &inFront));
}

TEST(CollisionChecker, HoldLeavesOutOnlyWhatTheHeldObjectCannotReach) {
  const CollisionChecker c = checker(table());
  // A can in a side grasp stays clear of the link the gripper turns on whatever the joint angle;
  // a rod along the approach axis, reaching back past the flange, does not.
  const HeldObject can =
      c.hold(canShape(), sideGrasp(M_PI, 0.06).inverse() * translation(0, 0, 0.06));
  const HeldObject rod = c.hold(PreparedShape(geometry::Shape::cylinder(0.03, 0.7)),
                                Eigen::Isometry3d::Identity());
  ASSERT_TRUE(can.targets && rod.targets);
  EXPECT_LT(can.targets->size(), rod.targets->size());
  // Left out or not, the answers are those of testing every shape, hits included.
  Rng rng(12);
  int hits = 0;
  std::vector<char> prepared, full;
  for (const HeldObject* held : {&can, &rod}) {
    HeldObject everyShape = *held;
    everyShape.targets = nullptr;
    for (int trial = 0; trial < 3000; ++trial) {
      const GroupConfiguration q = setup().group->sample(rng);
      c.heldObjectsCollide(q, {held}, prepared);
      c.heldObjectsCollide(q, {&everyShape}, full);
      ASSERT_EQ(prepared, full) << "trial " << trial;
      hits += full[0];
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(CollisionChecker, AHeldRegionClearOfEverythingMeansNoHeldCollision) {
  const CollisionChecker c = checker(table());
  const HeldObject can =
      c.hold(canShape(), sideGrasp(M_PI, 0.06).inverse() * translation(0, 0, 0.06));
  Rng rng(13);
  std::vector<geometry::Aabb> boxes;
  std::vector<char> collides;
  int clear = 0, collisions = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const GroupConfiguration q = setup().group->sample(rng);
    c.bodyAabbs(q, {nullptr, &can}, boxes);
    const geometry::Aabb heldBox = boxes.back();
    boxes.pop_back();
    c.heldObjectsCollide(q, {&can}, collides);
    if (!c.heldRegionMayCollide(can, heldBox, boxes)) {
      EXPECT_FALSE(collides[0]) << "trial " << trial;
      ++clear;
    }
    collisions += collides[0];
  }
  EXPECT_GT(clear, 300);
  EXPECT_GT(collisions, 100);
  EXPECT_THROW(c.heldRegionMayCollide(can, geometry::Aabb(), {}), Error);
}

/// A grid of cans on the table, as a pose pool would hold them.
std::vector<Eigen::Isometry3d> canGrid() {
  std::vector<Eigen::Isometry3d> poses;
  for (double x = 0.45; x <= 1.05; x += 0.05)
    for (double y = -0.1; y <= 0.9; y += 0.05) poses.push_back(canPose(x, y, 0.75));
  return poses;
}

TEST(CollisionChecker, BatchPlacementsMatchOneByOneChecks) {
  const CollisionChecker c = checker(table());
  const PreparedShape can = canShape();
  const std::vector<Eigen::Isometry3d> poses = canGrid();
  const PlacementSet set(can, poses);
  ASSERT_EQ(set.size(), poses.size());
  HeldObject held{can, sideGrasp(M_PI, 0.06).inverse() * translation(0, 0, 0.06)};
  Rng rng(10);
  std::vector<int> hits;
  int configurationsWithHits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const GroupConfiguration q = setup().group->sample(rng);
    const HeldObject* h = trial % 2 ? &held : nullptr;
    c.collidingPlacements(q, set, hits, h);
    std::vector<int> expected;
    for (std::size_t i = 0; i < poses.size(); ++i)
      if (c.collidesWithObject(q, can, poses[i], h)) expected.push_back(static_cast<int>(i));
    EXPECT_EQ(hits, expected) << "trial " << trial;
    configurationsWithHits += !hits.empty();
    // Skipped placements are left out, the others still found.
    std::vector<char> skip(poses.size(), 0);
    std::vector<int> unskipped;
    for (std::size_t i = 0; i < poses.size(); ++i) skip[i] = rng.bernoulli(0.5);
    for (int i : expected)
      if (!skip[i]) unskipped.push_back(i);
    c.collidingPlacements(q, set, hits, h, &skip);
    EXPECT_EQ(hits, unskipped) << "trial " << trial;
  }
  EXPECT_GT(configurationsWithHits, 20);  // the test sees real collisions
}

TEST(CollisionChecker, SeveralBodiesAtOnceSplitTheArmAndHeldObjectHits) {
  const CollisionChecker c = checker(table());
  const PreparedShape can = canShape();
  const std::vector<Eigen::Isometry3d> poses = canGrid();
  const PlacementSet set(can, poses);
  const HeldObject side{can, sideGrasp(M_PI, 0.06).inverse() * translation(0, 0, 0.06)};
  const HeldObject top{can, translation(0, 0, 0.12)};
  const std::vector<const HeldObject*> bodies{nullptr, &side, &top};
  std::vector<char> skip(poses.size(), 0);
  // The batch tests the candidates it is given: those not skipped, or every placement; the arm
  // against every link, against the links whose boxes reach the placement, or against none.
  std::vector<PlacementCandidate> unskipped, every, reached, unlinked;
  for (std::size_t i = 0; i < poses.size(); ++i) every.push_back({static_cast<int>(i)});
  Rng rng(11);
  std::vector<std::vector<int>> hits;
  std::vector<int> alone;
  std::vector<geometry::Aabb> boxes, linkBoxes;
  int heldOnlyHits = 0, armHits = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const GroupConfiguration q = setup().group->sample(rng);
    unskipped.clear();
    for (std::size_t i = 0; i < skip.size(); ++i) {
      skip[i] = rng.bernoulli(0.2);
      if (!skip[i]) unskipped.push_back({static_cast<int>(i)});
    }
    c.bodyAabbs(q, {nullptr}, linkBoxes);
    reached.clear();
    unlinked.clear();
    for (const PlacementCandidate& u : unskipped) {
      std::uint32_t links = 0;
      for (std::size_t k = 0; k < linkBoxes.size(); ++k)
        if (linkBoxes[k].overlaps(set.aabb(static_cast<std::size_t>(u.placement)))) links |= 1u << k;
      reached.push_back({u.placement, links});
      unlinked.push_back({u.placement, 0});
    }
    c.collidingPlacements(q, set, {nullptr, nullptr}, {&reached, &unlinked}, hits);
    const std::vector<int> reachedHits = hits[0];
    EXPECT_TRUE(hits[1].empty()) << "trial " << trial;
    c.collidingPlacements(q, set, bodies, {&unskipped, &unskipped, &every}, hits);
    ASSERT_EQ(hits.size(), 3u);
    // A held object ignores the links a candidate names.
    std::vector<std::vector<int>> heldHits;
    c.collidingPlacements(q, set, {&side}, {&unlinked}, heldHits);
    EXPECT_EQ(heldHits[0], hits[1]) << "trial " << trial;
    c.collidingPlacements(q, set, alone, nullptr, &skip);
    EXPECT_EQ(hits[0], alone) << "trial " << trial;
    EXPECT_EQ(reachedHits, alone) << "trial " << trial;
    armHits += static_cast<int>(alone.size());
    // Arm and held object together: the union of the two bodies' hits.
    for (std::size_t b = 1; b < 3; ++b) {
      c.collidingPlacements(q, set, alone, bodies[b], b == 1 ? &skip : nullptr);
      std::vector<int> both = b == 1 ? hits[0] : std::vector<int>{};
      if (b == 2) c.collidingPlacements(q, set, both, nullptr);
      both.insert(both.end(), hits[b].begin(), hits[b].end());
      std::sort(both.begin(), both.end());
      both.erase(std::unique(both.begin(), both.end()), both.end());
      EXPECT_EQ(both, alone) << "trial " << trial << " body " << b;
      for (int p : hits[b]) heldOnlyHits += !std::binary_search(hits[0].begin(), hits[0].end(), p);
    }
    // bodyAabbs(): the arm's link boxes, then each held object's.
    c.bodyAabbs(q, bodies, boxes);
    const std::size_t links = c.armAabbLinks().size();
    ASSERT_EQ(boxes.size(), links + 2);
    for (std::size_t b = 1; b < 3; ++b) {
      c.armAabbs(q, linkBoxes, bodies[b]);
      ASSERT_EQ(linkBoxes.size(), links + 1);
      for (std::size_t k = 0; k < links; ++k) {
        EXPECT_EQ(boxes[k].min, linkBoxes[k].min);
        EXPECT_EQ(boxes[k].max, linkBoxes[k].max);
      }
      EXPECT_EQ(boxes[links + b - 1].min, linkBoxes.back().min);
      EXPECT_EQ(boxes[links + b - 1].max, linkBoxes.back().max);
    }
  }
  EXPECT_GT(heldOnlyHits, 10);  // held objects hit placements the arm misses
  EXPECT_GT(armHits, 10);
  EXPECT_THROW(c.collidingPlacements(setup().group->sample(rng), set, bodies, {nullptr}, hits),
               Error);
}

TEST(CollisionChecker, CollidesWithObjectAgreesWithThePlainShapeTest) {
  const CollisionChecker c = checker();
  const robot::PlanningGroup& group = *setup().group;
  const robot::RobotModel& model = group.model();
  Rng rng(12);
  const std::vector<Eigen::Isometry3d> poses = canGrid();
  int collisions = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const GroupConfiguration q = group.sample(rng);
    const auto X_WL = model.forwardKinematics(group.fullConfiguration(q));
    const Eigen::Isometry3d& X_WO = poses[rng.index(poses.size())];
    bool expected = false;
    for (int l : group.movingLinks())
      for (const geometry::PlacedShape& s : model.link(l).collision)
        expected |= geometry::shapesCollide(s.shape, X_WL[l] * s.X_FS, kCan, X_WO);
    EXPECT_EQ(c.collidesWithObject(q, canShape(), X_WO), expected);
    collisions += expected;
  }
  EXPECT_GT(collisions, 0);
}

TEST(CollisionChecker, ArmAabbsBoundEveryLinkShapeAndTheHeldObject) {
  const CollisionChecker c = checker();
  const robot::PlanningGroup& group = *setup().group;
  const robot::RobotModel& model = group.model();
  HeldObject held{canShape(), translation(0, 0, 0.05)};
  Rng rng(13);
  std::vector<geometry::Aabb> boxes;
  for (int trial = 0; trial < 50; ++trial) {
    const GroupConfiguration q = group.sample(rng);
    c.armAabbs(q, boxes, &held);
    ASSERT_EQ(boxes.size(), c.armAabbLinks().size() + 1);
    const auto X_WL = model.forwardKinematics(group.fullConfiguration(q));
    for (std::size_t k = 0; k < c.armAabbLinks().size(); ++k) {
      const int l = c.armAabbLinks()[k];
      geometry::Aabb expected;
      for (const geometry::PlacedShape& s : model.link(l).collision)
        expected.extend(geometry::computeAabb(s.shape, X_WL[l] * s.X_FS));
      // Absolute tolerance: a cylinder's extent goes as sqrt(1 - a_i^2) for an axis a near a world
      // axis, so rounding in the link pose shows up around 1e-9 m.
      EXPECT_LT((expected.min - boxes[k].min).cwiseAbs().maxCoeff(), 1e-7) << model.link(l).name;
      EXPECT_LT((expected.max - boxes[k].max).cwiseAbs().maxCoeff(), 1e-7) << model.link(l).name;
    }
    const geometry::Aabb heldBox = geometry::computeAabb(kCan, X_WL[group.tipLink()] * held.X_GO);
    EXPECT_LT((heldBox.min - boxes.back().min).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((heldBox.max - boxes.back().max).cwiseAbs().maxCoeff(), 1e-7);
  }
  // Links with geometry only: the TCP and tool0 frames have none.
  for (int l : c.armAabbLinks()) EXPECT_FALSE(model.link(l).collision.empty());
  EXPECT_EQ(c.armAabbLinks().size(), 10u);
}

TEST(CollisionChecker, ConcurrentQueriesGiveTheSequentialAnswers) {
  const CollisionChecker c = checker(table());
  const PlacementSet set(canShape(), canGrid());
  Rng rng(14);
  std::vector<GroupConfiguration> qs;
  for (int i = 0; i < 400; ++i) qs.push_back(setup().group->sample(rng));
  std::vector<std::vector<int>> expected(qs.size());
  std::vector<char> valid(qs.size());
  for (std::size_t i = 0; i < qs.size(); ++i) {
    c.collidingPlacements(qs[i], set, expected[i]);
    valid[i] = c.isValid(qs[i]);
  }
  std::vector<std::vector<int>> got(qs.size());
  std::vector<char> gotValid(qs.size());
  auto work = [&](std::size_t start) {
    for (std::size_t i = start; i < qs.size(); i += 2) {
      c.collidingPlacements(qs[i], set, got[i]);
      gotValid[i] = c.isValid(qs[i]);
    }
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  EXPECT_EQ(got, expected);
  EXPECT_EQ(gotValid, valid);
}

TEST(AllowedCollisions, SampledMatrixIsDeterministicAndMatchesThePlanningFile) {
  Rng a(1), b(1);
  const AllowedCollisions first = computeAllowedCollisions(setup().group, 2000, a);
  const AllowedCollisions second = computeAllowedCollisions(setup().group, 2000, b);
  EXPECT_EQ(first.pairs(), second.pairs());
  EXPECT_TRUE(first.allowed("arm_left_link_1_s", "arm_left_link_2_l"));
  // Pairs that do collide somewhere in the limits are not allowed.
  EXPECT_FALSE(first.allowed("arm_left_link_5_r", "torso_link_b1"));
  EXPECT_FALSE(first.allowed("arm_left_link_2_l", "arm_left_link_4_u"));
  // The planning file holds the matrix its note says it was computed with.
  Rng recorded(1);
  const AllowedCollisions stored(setup().allowedCollisions);
  EXPECT_EQ(computeAllowedCollisions(setup().group, 100000, recorded).pairs(), stored.pairs());
}

TEST(PreparedShape, MeshAabbIsConservative) {
  auto mesh = std::make_shared<geometry::TriangleMesh>();
  mesh->vertices = {{0, 0, 0}, {0.2, 0, 0}, {0, 0.1, 0.05}};
  mesh->triangles = {{0, 1, 2}};
  const PreparedShape shape(geometry::Shape::fromMesh(mesh));
  Rng rng(2);
  for (int i = 0; i < 20; ++i) {
    Eigen::Isometry3d X = translation(rng.uniform(-1, 1), 0, 0);
    X.linear() = Eigen::AngleAxisd(rng.uniform(0, 6), Eigen::Vector3d(1, 2, 3).normalized())
                     .toRotationMatrix();
    const geometry::Aabb exact = geometry::computeAabb(shape.shape(), X), box = shape.worldAabb(X);
    EXPECT_TRUE((box.min.array() <= exact.min.array() + 1e-12).all());
    EXPECT_TRUE((box.max.array() >= exact.max.array() - 1e-12).all());
  }
  EXPECT_THROW(PreparedShape(geometry::Shape::sphere(-1)), Error);
}

}  // namespace
}  // namespace rearrange::collision
