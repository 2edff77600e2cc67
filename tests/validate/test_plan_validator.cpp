// Tests of PlanValidator (validate/plan_validator.hpp): it accepts a valid plan built here on the
// tabletop scene (grasp configurations by collision-free IK, segments as short joint-space paths
// checked densely with the collision checker), and rejects each corruption of it with the right
// move, segment and reason.

#include "rearrange/validate/plan_validator.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include "rearrange/collision/collision_free_ik.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/robot/robot_setup.hpp"

namespace rearrange::validate {
namespace {

using collision::CollisionChecker;
using collision::HeldObject;
using collision::PreparedShape;
using world::PlanFile;
using world::ProblemObject;

constexpr GraspId kGrasp = 10;  // the first top grasp (the 10 side grasps come first)

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The tabletop scene, the robot, the exact checker, and three objects 'a', 'b', 'c' with a plan
/// of three top-grasp moves: a A0 -> A1, b B0 -> B1, a A1 -> A2 (c never moves).
struct Fixture {
  std::shared_ptr<const world::Scene> scene;
  robot::RobotSetup robot;
  std::optional<CollisionChecker> checker;
  std::optional<PlanValidator> validator;
  std::optional<world::GraspSet> grasps;
  std::vector<ProblemObject> objects;
  Plan plan;
  std::vector<PlanFile::MoveRecord> ends;

  Fixture() {
    scene = std::make_shared<const world::Scene>(
        world::Scene::load(std::string(REARRANGE_DATA_DIR) + "/scenes/tabletop.json"));
    robot = robot::RobotSetup::load(scene->robot.planning);
    std::vector<geometry::PlacedShape> obstacles;
    for (const world::StaticObstacle& o : scene->obstacles)
      obstacles.push_back({o.shape, o.X_WS, o.name});
    checker.emplace(robot.group, obstacles, collision::AllowedCollisions(robot.allowedCollisions));
    validator.emplace(scene, *checker, robot.home);
    grasps.emplace(scene->types[0]);

    const auto place = [](double x, double y) { return world::makePlacement(x, y, 0.80); };
    // 'a' slides away from the robot, then back and sideways; 'b' sideways and back; no object is
    // in the way of another's slide.
    const Eigen::Isometry3d A0 = place(0.56, 0.25), A1 = place(0.69, 0.25), A2 = place(0.60, 0.36);
    const Eigen::Isometry3d B0 = place(0.72, 0.45), B1 = place(0.60, 0.50);
    const Eigen::Isometry3d C0 = place(0.72, 0.37);
    objects = {{"a", 0, A0, A2}, {"b", 0, B0, B1}, {"c", 0, C0, C0}};
    addMove(0, A0, A1);
    addMove(1, B0, B1);
    addMove(0, A1, A2);
  }

  /// The grasp every move uses.
  const world::Grasp& grasp() const { return grasps->grasp(kGrasp); }

  /// The valid configuration with the TCP at X_WG nearest `seed` (of several IK solutions).
  Eigen::VectorXd ik(const Eigen::Isometry3d& X_WG, const Eigen::VectorXd& seed) const {
    Rng rng(7);
    robot::IkOptions options;
    options.maxSolutions = 6;
    options.maxAttempts = 100;
    const auto solutions = collision::collisionFreeIk(*checker, X_WG, rng, options, {seed});
    EXPECT_FALSE(solutions.empty()) << "no IK solution at " << X_WG.translation().transpose();
    if (solutions.empty()) return seed;
    return *std::min_element(solutions.begin(), solutions.end(), [&](const auto& a, const auto& b) {
      return (a - seed).cwiseAbs().maxCoeff() < (b - seed).cwiseAbs().maxCoeff();
    });
  }

  /// Waypoints moving the TCP in a straight line from X_a (at q_a) to X_b (same orientation), one
  /// IK solution per 4 cm, each seeded with the previous so that consecutive ones are close.
  JointPath straightLine(const Eigen::Isometry3d& X_a, const Eigen::VectorXd& q_a,
                         const Eigen::Isometry3d& X_b) const {
    const int pieces = std::max(
        1, static_cast<int>(std::ceil((X_b.translation() - X_a.translation()).norm() / 0.04)));
    JointPath path{q_a};
    for (int i = 1; i <= pieces; ++i) {
      Eigen::Isometry3d X = X_a;
      X.translation() = X_a.translation() +
                        (X_b.translation() - X_a.translation()) * (static_cast<double>(i) / pieces);
      path.push_back(ik(X, path.back()));
      EXPECT_LT((path.back() - path[path.size() - 2]).cwiseAbs().maxCoeff(), 0.3)
          << "an IK branch jump at piece " << i << " of " << pieces << " to "
          << X.translation().transpose();
    }
    return path;
  }

  /// a then b, whose first waypoint is a's last.
  static JointPath concat(JointPath a, const JointPath& b) {
    a.insert(a.end(), b.begin() + 1, b.end());
    return a;
  }
  /// A move of `object` from X_from to X_to with the top grasp: from home to the pre-grasp, down to
  /// the grasp; the object lifted 3 cm, slid across, set down; back up to the pre-grasp and home.
  void addMove(ObjectId object, const Eigen::Isometry3d& X_from, const Eigen::Isometry3d& X_to) {
    const world::Grasp& g = grasp();
    const Eigen::Translation3d lift(0.0, 0.0, 0.03);
    const Eigen::Isometry3d grasped = X_from * g.X_OG, pre = X_from * g.X_OP;
    const Eigen::Isometry3d placed = X_to * g.X_OG, preTo = X_to * g.X_OP;
    const JointPath in = straightLine(pre, ik(pre, robot.home), grasped);
    const JointPath up = straightLine(grasped, in.back(), lift * grasped);
    const JointPath across = straightLine(lift * grasped, up.back(), lift * placed);
    const JointPath down = straightLine(lift * placed, across.back(), placed);
    const JointPath out = straightLine(placed, down.back(), preTo);
    Move m;
    m.object = object;
    m.grasp = m.placeGrasp = kGrasp;
    m.transitIn = concat({robot.home, in.front()}, in);
    m.transfer = concat(concat(up, across), down);
    m.transitOut = concat(out, {out.back(), robot.home});
    plan.moves.push_back(m);
    PlanFile::MoveRecord record;
    record.objectName = objects[static_cast<std::size_t>(object)].name;
    record.X_WFrom = X_from;
    record.X_WTo = X_to;
    ends.push_back(record);
  }

  ValidationReport validate(const Plan& p, const std::vector<PlanFile::MoveRecord>& e,
                            const std::vector<ProblemObject>& o) const {
    return validator->validate(o, p, e);
  }
  ValidationReport validate(const Plan& p) const { return validate(p, ends, objects); }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

/// The violation of `report`, failing the test if there is none.
Violation violationOf(const ValidationReport& report) {
  EXPECT_FALSE(report.valid()) << "the corrupted plan was accepted";
  return report.violation.value_or(Violation());
}

TEST(PlanValidator, AcceptsTheValidPlan) {
  const Fixture& f = fixture();
  const ValidationReport report = f.validate(f.plan);
  EXPECT_TRUE(report.valid()) << report.violation->message();
  EXPECT_EQ(report.movesChecked, 3u);
  EXPECT_GT(report.statesChecked, 1000u);
}

TEST(PlanValidator, TheValidPlanIsCollisionFreeWhenCheckedIndependently) {
  // The fixture's paths checked densely with the collision checker directly: 300 states per
  // straight piece, every object (the held one attached in transfer).
  const Fixture& f = fixture();
  const PreparedShape shape(f.scene->types[0].shape);
  const Eigen::Isometry3d X_OS = f.scene->types[0].X_OS;
  std::vector<Eigen::Isometry3d> at;
  for (const ProblemObject& o : f.objects) at.push_back(o.start);
  for (std::size_t i = 0; i < f.plan.moves.size(); ++i) {
    const Move& m = f.plan.moves[i];
    const HeldObject held{shape, f.grasp().X_OG.inverse() * X_OS};
    const auto check = [&](const JointPath& path, bool holding, const char* segment) {
      for (std::size_t w = 0; w < path.size(); ++w)
        for (int s = 0; s < (w + 1 < path.size() ? 300 : 1); ++s) {
          const Eigen::VectorXd q =
              w + 1 < path.size()
                  ? f.robot.group->clamp(path[w] + (path[w + 1] - path[w]) * (s / 300.0))
                  : path[w];
          ASSERT_TRUE(f.checker->isValid(q, holding ? &held : nullptr))
              << "move " << i << " " << segment << " waypoint " << w << " state " << s;
          for (std::size_t o = 0; o < at.size(); ++o) {
            if (holding && static_cast<ObjectId>(o) == m.object) continue;
            ASSERT_FALSE(
                f.checker->collidesWithObject(q, shape, at[o] * X_OS, holding ? &held : nullptr))
                << "move " << i << " " << segment << " waypoint " << w << " object " << o;
          }
        }
    };
    check(m.transitIn, false, "transit_in");
    check(m.transfer, true, "transfer");
    at[static_cast<std::size_t>(m.object)] = f.ends[i].X_WTo;
    check(m.transitOut, false, "transit_out");
  }
}

TEST(PlanValidator, RejectsAWaypointMovedIntoAnObstacle) {
  const Fixture& f = fixture();
  Plan p = f.plan;
  // The TCP 5 cm inside the table top, pointing down, 20 cm from any object.
  Eigen::Isometry3d X_WG = f.objects[0].start * f.grasp().X_OG;
  X_WG.translation() = Eigen::Vector3d(0.50, 0.0, 0.75);
  CollisionChecker free(f.robot.group, {}, collision::AllowedCollisions(f.robot.allowedCollisions));
  Rng rng(3);
  const auto inTable = collision::collisionFreeIk(free, X_WG, rng, {}, {p.moves[0].transitIn[1]});
  ASSERT_FALSE(inTable.empty());
  p.moves[0].transitIn[1] = inTable.front();
  const Violation v = violationOf(f.validate(p));
  EXPECT_EQ(v.move, 0);
  EXPECT_EQ(v.segment, Segment::TransitIn);
  EXPECT_TRUE(contains(v.reason, "static obstacle 'table'")) << v.message();
  EXPECT_GE(v.step, 1);
  EXPECT_TRUE(contains(v.message(), "move 0 transit_in step " + std::to_string(v.step) + ": "))
      << v.message();
}

TEST(PlanValidator, RejectsADroppedMove) {
  const Fixture& f = fixture();
  // Without the first move, the third picks 'a' up where it never was.
  Plan p = f.plan;
  std::vector<PlanFile::MoveRecord> e = f.ends;
  p.moves.erase(p.moves.begin());
  e.erase(e.begin());
  Violation v = violationOf(f.validate(p, e, f.objects));
  EXPECT_EQ(v.move, 1);
  EXPECT_EQ(v.segment, Segment::None);
  EXPECT_TRUE(contains(v.reason, "object 'a' rests at (0.560, 0.250, 0.800)")) << v.message();
  EXPECT_TRUE(contains(v.reason, "picks it up at (0.690, 0.250, 0.800)")) << v.message();
  // Without the second, 'b' never reaches its goal.
  p = f.plan;
  e = f.ends;
  p.moves.erase(p.moves.begin() + 1);
  e.erase(e.begin() + 1);
  v = violationOf(f.validate(p, e, f.objects));
  EXPECT_EQ(v.move, -1);
  EXPECT_TRUE(contains(v.message(), "after the last move: object 'b' is at (0.720, 0.450, 0.800)"))
      << v.message();
}

TEST(PlanValidator, RejectsAWrongFinalArrangement) {
  const Fixture& f = fixture();
  std::vector<ProblemObject> objects = f.objects;
  objects[2].goal = world::makePlacement(0.66, 0.40, 0.80);  // 'c' is never moved there
  const Violation v = violationOf(f.validate(f.plan, f.ends, objects));
  EXPECT_EQ(v.move, -1);
  EXPECT_TRUE(contains(
      v.reason, "object 'c' is at (0.720, 0.370, 0.800) yaw 0.000, its goal is (0.660, 0.400"))
      << v.message();
}

TEST(PlanValidator, RejectsAnObjectThatChangesPoseWithoutBeingCarried) {
  const Fixture& f = fixture();
  // The plan says 'b' starts 5 cm from where it rests (its motions unchanged).
  std::vector<PlanFile::MoveRecord> e = f.ends;
  e[1].X_WFrom = world::makePlacement(0.72, 0.40, 0.80);
  const Violation v = violationOf(f.validate(f.plan, e, f.objects));
  EXPECT_EQ(v.move, 1);
  EXPECT_TRUE(
      contains(v.reason,
               "object 'b' rests at (0.720, 0.450, 0.800) yaw 0.000, but the move picks it up at "
               "(0.720, 0.400, 0.800)"))
      << v.message();
}

TEST(PlanValidator, RejectsAGraspConfigurationThatDoesNotMatchItsPose) {
  const Fixture& f = fixture();
  Plan p = f.plan;
  // The wrist turned by 0.05 rad at the pick, consistently at the end of transit_in and the start
  // of the transfer, so the segments still join.
  p.moves[1].transitIn.back()[6] += 0.05;
  p.moves[1].transfer.front()[6] += 0.05;
  Violation v = violationOf(f.validate(p));
  EXPECT_EQ(v.move, 1);
  EXPECT_EQ(v.segment, Segment::Transfer);
  EXPECT_EQ(v.waypoint, 0);
  EXPECT_TRUE(contains(v.reason, "pick configuration puts the TCP")) << v.message();
  EXPECT_TRUE(
      contains(v.reason, "0.0500 rad away from grasp " + std::to_string(kGrasp) + " of object 'b'"))
      << v.message();
  // Another grasp id than the configuration was solved for.
  p = f.plan;
  p.moves[2].grasp = kGrasp + 1;
  v = violationOf(f.validate(p));
  EXPECT_EQ(v.move, 2);
  EXPECT_TRUE(contains(v.reason, "grasp " + std::to_string(kGrasp + 1) + " of object 'a'"))
      << v.message();
}

TEST(PlanValidator, AcceptsARegraspWithinAGraspClassOfAnAxisymmetricType) {
  const Fixture& f = fixture();
  // Top grasp 11 is grasp 10 turned by pi/4 about the object's axis, so the first move's motion
  // places 'a' with grasp 11 at A1 turned back by pi/4: the same cylinder at the same place.
  const world::Grasp& g11 = f.grasps->grasp(kGrasp + 1);
  const Eigen::Isometry3d turn = f.grasp().X_OG * g11.X_OG.inverse();
  Plan p = f.plan;
  std::vector<PlanFile::MoveRecord> ends = f.ends;
  p.moves[0].placeGrasp = kGrasp + 1;
  ends[0].X_WTo = ends[0].X_WTo * turn;
  const ValidationReport report = f.validate(p, ends, f.objects);
  EXPECT_TRUE(report.valid()) << report.violation->message();
  EXPECT_EQ(report.movesChecked, 3u);

  // Not for a type without symmetry, nor across grasp classes.
  auto scene = std::make_shared<world::Scene>(*f.scene);
  scene->types[0].axisymmetric = false;
  const PlanValidator asymmetric(scene, *f.checker, f.robot.home);
  Violation v = violationOf(asymmetric.validate(f.objects, p, ends));
  EXPECT_EQ(v.move, 0);
  EXPECT_TRUE(contains(v.reason, "placed with grasp 11; type 'cylinder' is not axisymmetric"))
      << v.message();
  p.moves[0].placeGrasp = 0;  // a side grasp
  v = violationOf(f.validate(p, ends, f.objects));
  EXPECT_TRUE(contains(v.reason, "placed with grasp 0, of another grasp class")) << v.message();
}

TEST(PlanValidator, RejectsAJointLimitViolation) {
  const Fixture& f = fixture();
  Plan p = f.plan;
  p.moves[2].transitOut[1][3] = 2.5;  // joint 4 (u) is limited to ±2.35619
  const Violation v = violationOf(f.validate(p));
  EXPECT_EQ(v.move, 2);
  EXPECT_EQ(v.segment, Segment::TransitOut);
  EXPECT_EQ(v.waypoint, 1);
  EXPECT_TRUE(contains(v.message(),
                       "move 2 transit_out waypoint 1: joint 'arm_left_joint_4_u' is 2.5000 rad, "
                       "outside its limits [-2.3562, 2.3562]"))
      << v.message();
}

TEST(PlanValidator, RejectsAGapBetweenSegments) {
  const Fixture& f = fixture();
  Plan p = f.plan;
  p.moves[0].transfer.front()[0] -= 0.01;
  Violation v = violationOf(f.validate(p));
  EXPECT_EQ(v.move, 0);
  EXPECT_EQ(v.segment, Segment::Transfer);
  EXPECT_EQ(v.waypoint, 0);
  EXPECT_TRUE(contains(
      v.reason, "starts 0.010000 rad (joint 'arm_left_joint_1_s') away from the end of transit_in"))
      << v.message();
  // Not starting at home, not ending at home.
  p = f.plan;
  p.moves[1].transitIn.front()[0] += 0.001;
  v = violationOf(f.validate(p));
  EXPECT_EQ(v.move, 1);
  EXPECT_TRUE(
      contains(v.message(), "move 1 transit_in waypoint 0: the segment starts 0.001000 rad"))
      << v.message();
  p = f.plan;
  p.moves[2].transitOut.pop_back();
  v = violationOf(f.validate(p));
  EXPECT_EQ(v.move, 2);
  EXPECT_EQ(v.segment, Segment::TransitOut);
  EXPECT_TRUE(contains(v.reason, "ends") && contains(v.reason, "away from home")) << v.message();
}

// A transit-out may end, and the next transit-in start, away from home (core/plan.hpp): the
// arm's way from one place to the next pick is checked as one path; a gap in it is not allowed.
TEST(PlanValidator, AcceptsTheTransitBetweenMovesAwayFromHomeButNotAGap) {
  const Fixture& f = fixture();
  Plan p = f.plan;
  // Home becomes the first waypoint of move 1's transit-in instead of move 0's last.
  p.moves[0].transitOut.pop_back();
  p.moves[1].transitIn.insert(p.moves[1].transitIn.begin(), p.moves[0].transitOut.back());
  EXPECT_TRUE(f.validate(p).valid()) << f.validate(p).violation->message();
  p.moves[1].transitIn.front()[0] += 0.001;
  const Violation v = violationOf(f.validate(p));
  EXPECT_EQ(v.move, 1);
  EXPECT_EQ(v.segment, Segment::TransitIn);
  EXPECT_TRUE(contains(v.reason, "starts 0.001000 rad (joint 'arm_left_joint_1_s') away from the "
                                 "end of the previous transit_out"))
      << v.message();
}

TEST(PlanValidator, RejectsAHeldObjectThroughARestingOne) {
  const Fixture& f = fixture();
  // A fourth object 'd' between A0 and A1, in the way of 'a' slid away from the robot in move 0
  // (1.5 cm of clearance at both ends, so the pick and the place are fine).
  std::vector<ProblemObject> objects = f.objects;
  const Eigen::Isometry3d D = world::makePlacement(0.625, 0.25, 0.80);
  objects.push_back({"d", 0, D, D});
  const Violation v = violationOf(f.validate(f.plan, f.ends, objects));
  EXPECT_EQ(v.move, 0);
  EXPECT_EQ(v.segment, Segment::Transfer);
  EXPECT_TRUE(
      contains(v.reason, "held object 'a' collides with object 'd' at (0.625, 0.250, 0.800)"))
      << v.message();
}

TEST(PlanValidator, RejectsAPlaceOverlappingAnotherObject) {
  const Fixture& f = fixture();
  std::vector<PlanFile::MoveRecord> e = f.ends;
  e[0].X_WTo = world::makePlacement(0.72, 0.33, 0.80);  // 4 cm from 'c' (radii 3 cm)
  const Violation v = violationOf(f.validate(f.plan, e, f.objects));
  EXPECT_EQ(v.move, 0);
  EXPECT_TRUE(contains(v.reason,
                       "object 'a' placed at (0.720, 0.330, 0.800) yaw 0.000 overlaps object 'c'"))
      << v.message();
}

TEST(PlanValidator, RejectsATopGraspOnARegionWithoutOverhandGrasps) {
  const Fixture& f = fixture();
  // The same scene with the table's top grasps forbidden.
  world::Scene scene = *f.scene;
  scene.regions[0].topGraspsAllowed = false;
  const PlanValidator strict(std::make_shared<const world::Scene>(scene), *f.checker, f.robot.home);
  const Violation v = violationOf(strict.validate(f.objects, f.plan, f.ends));
  EXPECT_EQ(v.move, 0);
  EXPECT_TRUE(contains(
      v.reason, "grasp " + std::to_string(kGrasp) + " of object 'a' is not allowed on 'table_top'"))
      << v.message();
}

TEST(PlanValidator, InMemoryPlansResolvePoseIdsThroughThePool) {
  const Fixture& f = fixture();
  world::PosePool pool(f.scene);
  Instance instance;
  for (const ProblemObject& o : f.objects) {
    instance.objectTypes.push_back(o.type);
    const PoseId start = pool.addPose(o.type, o.start);
    const PoseId goal = pool.addPose(o.type, o.goal);
    std::vector<PoseId> s = instance.start.poses(), g = instance.goal.poses();
    s.push_back(start);
    g.push_back(goal);
    instance.start = Arrangement(s);
    instance.goal = Arrangement(g);
  }
  Plan p = f.plan;
  for (std::size_t i = 0; i < p.moves.size(); ++i) {
    p.moves[i].from = pool.addPose(0, f.ends[i].X_WFrom);
    p.moves[i].to = pool.addPose(0, f.ends[i].X_WTo);
  }
  const ValidationReport ok = f.validator->validate(instance, p, pool, {"a", "b", "c"});
  EXPECT_TRUE(ok.valid()) << ok.violation->message();

  // An id out of the pool in move 2 is reported after moves 0 and 1 replay cleanly.
  Plan bad = p;
  bad.moves[2].to = static_cast<PoseId>(pool.size()) + 5;
  Violation v = violationOf(f.validator->validate(instance, bad, pool));
  EXPECT_EQ(v.move, 2);
  EXPECT_TRUE(contains(v.reason, "is not in the pose pool")) << v.message();
  // ... unless an earlier move is wrong: the first violation wins.
  bad.moves[0].transfer.front()[0] -= 0.01;
  v = violationOf(f.validator->validate(instance, bad, pool));
  EXPECT_EQ(v.move, 0);
  // Names default to "object i"; an object out of range is a violation.
  bad = p;
  bad.moves[1].object = 7;
  v = violationOf(f.validator->validate(instance, bad, pool));
  EXPECT_EQ(v.move, 1);
  EXPECT_TRUE(contains(v.reason, "object 7 is not in the problem (3 objects)")) << v.message();
  bad = p;
  bad.moves.pop_back();
  v = violationOf(f.validator->validate(instance, bad, pool));
  EXPECT_TRUE(contains(v.message(), "after the last move: object 'object 0' is at")) << v.message();
}

TEST(PlanValidator, PlanFilesReplayAgainstTheirProblemAndMismatchesAreErrors) {
  const Fixture& f = fixture();
  world::Problem problem;
  problem.source = "three.json";
  problem.scene = f.scene;
  problem.objects = f.objects;
  PlanFile file;
  file.source = "three.plan.json";
  file.problemFingerprint = problem.fingerprint();
  file.plan = f.plan;
  file.records = f.ends;
  EXPECT_TRUE(f.validator->validate(problem, file).valid());

  world::Problem other = problem;
  other.objects[2].goal = world::makePlacement(0.80, 0.35, 0.80);
  try {
    f.validator->validate(other, file);
    ADD_FAILURE() << "no error for a plan of another problem";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Mismatch);
    EXPECT_EQ(e.source(), "three.plan.json");
    EXPECT_TRUE(contains(e.reason(), "the plan is for another problem")) << e.what();
  }
  PlanFile renamed = file;
  renamed.records[1].objectName = "z";
  try {
    f.validator->validate(problem, renamed);
    ADD_FAILURE() << "no error for a move naming another object";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Mismatch);
    EXPECT_TRUE(contains(e.reason(), "moves[1]: object 1 is 'b' in the problem, 'z' in the plan"))
        << e.what();
  }
}

TEST(PlanValidator, RejectsBadOptionsAndHome) {
  const Fixture& f = fixture();
  ValidatorOptions options;
  for (double step : {0.0, 1e-12, ValidatorOptions::kMinJointStep / 2,
                      ValidatorOptions::kMaxJointStep * 2, std::nan("")}) {
    options.maxJointStep = step;
    EXPECT_THROW(PlanValidator(f.scene, *f.checker, f.robot.home, options), Error) << step;
  }
  EXPECT_THROW(PlanValidator(f.scene, *f.checker, Eigen::VectorXd::Zero(3)), Error);
  EXPECT_THROW(PlanValidator(nullptr, *f.checker, f.robot.home), Error);
}

TEST(PlanValidator, AFinerStepChecksMoreStates) {
  const Fixture& f = fixture();
  ValidatorOptions coarse;
  coarse.maxJointStep = 0.004;
  const PlanValidator v(f.scene, *f.checker, f.robot.home, coarse);
  const ValidationReport fine = f.validate(f.plan), rough = v.validate(f.objects, f.plan, f.ends);
  EXPECT_TRUE(rough.valid());
  EXPECT_GT(fine.statesChecked, 3 * rough.statesChecked);
}

}  // namespace
}  // namespace rearrange::validate
