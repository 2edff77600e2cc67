// The trajectory layer without a planner: the speed profile, the corner blends, the timing of a
// plan's pieces and blends (sampled every millisecond against both limits), the limits and their
// scales, the file format written and read back, and the refusals of the reader. (The round trip
// of a solved plan through the PlanValidator, and the limits at dense sampling of an exported
// plan, are tests/cli/test_export_cli.cpp.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "rearrange/arm/arm_world.hpp"
#include "rearrange/core/csv.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/trajectory/joint_trajectory.hpp"

namespace rearrange::trajectory {
namespace {

const std::string kData = REARRANGE_DATA_DIR;

const arm::ArmWorld& armWorld() {
  static const auto s = arm::ArmWorld::load(kData + "/scenes/shelf.json");
  return *s;
}

TEST(Trapezoid, FromTrapezoidTrapezoidAndTriangleTakeTheirKnownTimes) {
  // Long enough to cruise: 1 s to reach 2 rad/s at 2 rad/s^2 (1 rad), 1 s of cruise (2 rad),
  // 1 s to stop (1 rad).
  const Trapezoid trapezoid(4.0, 2.0, 2.0);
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
  const Trapezoid triangle(1.0, 2.0, 4.0);
  EXPECT_DOUBLE_EQ(triangle.duration(), 1.0);
  EXPECT_DOUBLE_EQ(triangle.peakSpeed(), 2.0);
  EXPECT_DOUBLE_EQ(triangle.accelerationEnd(), 0.5);
  EXPECT_DOUBLE_EQ(triangle.decelerationStart(), 0.5);
  EXPECT_DOUBLE_EQ(triangle.at(0.5).position, 0.5);
  EXPECT_DOUBLE_EQ(triangle.at(0.5).acceleration, -4.0);  // the peak: braking from there on
  EXPECT_DOUBLE_EQ(triangle.at(0.75).speed, 1.0);
  // Exactly on the boundary both shapes agree: the speed limit reached at half-way.
  EXPECT_DOUBLE_EQ(Trapezoid(1.0, 1.0, 1.0).duration(), 2.0);
  EXPECT_EQ(Trapezoid(1.0, 1.0, 1.0).at(1.0).acceleration, -1.0);
  // No speed limit: always a triangle.
  EXPECT_DOUBLE_EQ(Trapezoid(9.0, std::numeric_limits<double>::infinity(), 1.0).duration(), 6.0);
  EXPECT_EQ(Trapezoid(0.0, 1.0, 1.0).duration(), 0.0);

  EXPECT_THROW(Trapezoid(-1.0, 1.0, 1.0), Error);
  EXPECT_THROW(Trapezoid(1.0, 0.0, 1.0), Error);
  EXPECT_THROW(Trapezoid(1.0, 1.0, std::numeric_limits<double>::infinity()), Error);
}

TEST(Trapezoid, EntryAndExitSpeedsTakeTheirKnownTimes) {
  // From 1 to 2 rad/s at 2 rad/s^2 (0.5 s, 0.75 rad), then 0.5 rad to stop (1 s, 1 rad) and
  // the 2.25 rad left at 2 rad/s.
  const Trapezoid t(4.0, 2.0, 2.0, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(t.accelerationEnd(), 0.5);
  EXPECT_DOUBLE_EQ(t.duration(), 0.5 + 1.125 + 1.0);
  EXPECT_DOUBLE_EQ(t.at(0.0).speed, 1.0);
  EXPECT_DOUBLE_EQ(t.at(0.25).position, 0.25 + 0.0625);
  EXPECT_NEAR(t.at(t.duration() - 0.5).speed, 1.0, 1e-12);
  for (double s : {0.0, 0.3, 0.75, 2.0, 3.5, 4.0})
    EXPECT_NEAR(t.at(t.timeAt(s)).position, s, 1e-12) << s;
  // At the speed limit at both ends: a cruise only.
  const Trapezoid cruise(3.0, 2.0, 1.0, 2.0, 2.0);
  EXPECT_DOUBLE_EQ(cruise.duration(), 1.5);
  EXPECT_EQ(cruise.at(0.0).acceleration, 0.0);
  // Just long enough to brake from 2 to 0 at 1 rad/s^2: a deceleration only.
  const Trapezoid brake(2.0, 3.0, 1.0, 2.0, 0.0);
  EXPECT_NEAR(brake.duration(), 2.0, 1e-12);
  EXPECT_EQ(brake.at(0.0).acceleration, -1.0);
  // Equal ends below the limit: up and down again (1 -> 2 -> 1 over 3 rad at 1 rad/s^2).
  EXPECT_NEAR(Trapezoid(3.0, 5.0, 1.0, 1.0, 1.0).peakSpeed(), 2.0, 1e-12);
  EXPECT_NEAR(Trapezoid(3.0, 5.0, 1.0, 1.0, 1.0).duration(), 2.0, 1e-12);
  // No distance: the speed cannot change.
  EXPECT_EQ(Trapezoid(0.0, 2.0, 1.0, 1.5, 1.5).duration(), 0.0);
  EXPECT_THROW(Trapezoid(1.0, 10.0, 1.0, 0.0, 3.0), Error);  // 3 rad/s needs 4.5 rad
  EXPECT_THROW(Trapezoid(1.0, 1.0, 1.0, 2.0, 0.0), Error);   // above the speed limit
}

/// The distance from p to the polyline a -> b -> c.
double distanceToCorner(const Eigen::VectorXd& p, const Eigen::VectorXd& a,
                        const Eigen::VectorXd& b, const Eigen::VectorXd& c) {
  const auto toSegment = [&](const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
    const Eigen::VectorXd d = to - from;
    const double f = std::clamp((p - from).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (from + f * d - p).norm();
  };
  return std::min(toSegment(a, b), toSegment(b, c));
}

TEST(CornerBlend, ARightAngleHasItsKnownRadiusAndTheArcIsTangentToBothPieces) {
  const double delta = 0.01;
  const Eigen::VectorXd a = Eigen::Vector3d(0.0, 0.0, 0.0), b = Eigen::Vector3d(1.0, 0.0, 0.0),
                        c = Eigen::Vector3d(1.0, 1.0, 0.0);
  const CornerBlend blend = CornerBlend::at(a, b, c, delta);
  ASSERT_FALSE(blend.empty());
  EXPECT_NEAR(blend.angle, M_PI / 2.0, 1e-15);
  // delta = r (sqrt(2) - 1) at a right angle, and the arc starts r before the corner.
  EXPECT_NEAR(blend.radius, delta * (1.0 + std::sqrt(2.0)), 1e-15);
  EXPECT_NEAR(blend.length, blend.radius, 1e-15);
  EXPECT_NEAR((blend.position(M_PI / 4.0) - b).norm(), delta, 1e-15);
  // Tangent to the first piece where it starts, to the second where it ends.
  EXPECT_TRUE(blend.position(0.0).isApprox(b - blend.length * Eigen::Vector3d::UnitX(), 1e-14));
  EXPECT_TRUE(
      blend.position(blend.angle).isApprox(b + blend.length * Eigen::Vector3d::UnitY(), 1e-14));
  EXPECT_TRUE(blend.tangent(0.0).isApprox(Eigen::Vector3d::UnitX(), 1e-14));
  EXPECT_NEAR((blend.tangent(blend.angle) - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
  EXPECT_TRUE(blend.normal(0.0).isApprox(Eigen::Vector3d::UnitY(), 1e-14));
  EXPECT_NEAR(blend.arcLength(), blend.radius * M_PI / 2.0, 1e-15);

  // No arc: no deviation, straight on, straight back.
  EXPECT_TRUE(CornerBlend::at(a, b, c, 0.0).empty());
  EXPECT_TRUE(CornerBlend::at(a, b, Eigen::Vector3d(2.0, 0.0, 0.0), delta).empty());
  EXPECT_TRUE(CornerBlend::at(a, b, Eigen::Vector3d(0.5, 0.0, 0.0), delta).empty());
}

TEST(CornerBlend, ArcsStayWithinTheDeviationAndTurnSmoothly) {
  // Corners of every angle in 7 dimensions, some blended over half their pieces.
  std::srand(7);
  const auto random = [] { return Eigen::VectorXd(Eigen::VectorXd::Random(7)); };
  int halves = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd a = random(), b = random();
    const Eigen::VectorXd c = b + (k % 3 == 0 ? 0.05 : 1.0) * random();
    const double delta = k % 2 == 0 ? 0.02 : 0.3;
    const CornerBlend blend = CornerBlend::at(a, b, c, delta);
    ASSERT_FALSE(blend.empty()) << k;
    EXPECT_LE(blend.length, 0.5 * std::min((b - a).norm(), (c - b).norm()) * (1.0 + 1e-12));
    halves += blend.length < delta / std::tan(0.25 * blend.angle) * (1.0 - 1e-9);
    EXPECT_NEAR(blend.x.norm(), 1.0, 1e-12);
    EXPECT_NEAR(blend.y.norm(), 1.0, 1e-12);
    EXPECT_NEAR(blend.x.dot(blend.y), 0.0, 1e-12);
    EXPECT_TRUE(blend.tangent(0.0).isApprox((b - a).normalized(), 1e-12)) << k;
    EXPECT_TRUE(blend.tangent(blend.angle).isApprox((c - b).normalized(), 1e-9)) << k;
    EXPECT_TRUE(blend.position(0.0).isApprox(b - blend.length * (b - a).normalized(), 1e-12));
    EXPECT_TRUE(
        blend.position(blend.angle).isApprox(b + blend.length * (c - b).normalized(), 1e-9));
    for (int i = 0; i <= 100; ++i) {
      const double theta = blend.angle * i / 100.0;
      EXPECT_LE(distanceToCorner(blend.position(theta), a, b, c), delta * (1.0 + 1e-9)) << k;
      EXPECT_NEAR((blend.position(theta) - blend.center).norm(), blend.radius, 1e-12);
      // The tangent is the derivative of the position along the arc.
      const double h = 1e-6;
      const Eigen::VectorXd derivative =
          (blend.position(theta + h) - blend.position(theta - h)) / (2.0 * h * blend.radius);
      EXPECT_LT((derivative - blend.tangent(theta)).norm(), 1e-6) << k;
    }
  }
  EXPECT_GT(halves, 0);
}

TimingLimits uniformLimits(int dof, double velocity, double acceleration) {
  return {Eigen::VectorXd::Constant(dof, velocity), Eigen::VectorXd::Constant(dof, acceleration)};
}

TEST(PlanDuration, EveryPieceRunsTrapezoidAndCollinearEdgesAreOnePiece) {
  const Eigen::VectorXd home = armWorld().home();
  const int dof = static_cast<int>(home.size());
  const Eigen::VectorXd e0 = Eigen::VectorXd::Unit(dof, 0), e1 = Eigen::VectorXd::Unit(dof, 1);
  const TimingLimits limits = uniformLimits(dof, 2.0, 3.0);
  const auto piece = [](double length) { return Trapezoid(length, 2.0, 3.0).duration(); };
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
  const double back = Trapezoid(diagonal, 2.0 * diagonal / 2.5, 3.0 * diagonal / 2.5).duration();
  EXPECT_NEAR(planDuration(plan, limits, 0.0), piece(2.0) + piece(0.5) + piece(0.3) + back, 1e-12);
  // Collinear edges take a single trapezoid's time with blends too; the transfer's corner is
  // blended and takes less.
  const double blended = planDuration(plan, limits);
  EXPECT_LT(blended, piece(2.0) + piece(0.5) + piece(0.3) + back - 0.1);
  plan.moves[0].transfer.pop_back();
  plan.moves[0].transitOut.front() = plan.moves[0].transfer.back();
  EXPECT_NEAR(planDuration(plan, limits), piece(2.0) + piece(0.5) + piece(2.5), 1e-12);
  // A corner stops the arm: the same transit in with a bent middle waypoint takes longer.
  plan.moves[0].transitIn[1] = home + 0.5 * e0 + 0.01 * e1;
  EXPECT_GT(planDuration(plan, limits, 0.0), piece(2.0) + 0.1);
  EXPECT_EQ(planDuration(Plan(), limits), 0.0);
  EXPECT_THROW(planDuration(plan, limits, -0.1), Error);

  plan.moves[0].transfer.push_back(Eigen::VectorXd::Zero(2));
  EXPECT_THROW(planDuration(plan, limits), Error);
  EXPECT_THROW(planDuration(Plan(), uniformLimits(dof, 2.0, 0.0)), Error);
}

TEST(PlanDuration, ARightAngleIsTakenAtTheArcsSpeed) {
  const Eigen::VectorXd home = armWorld().home();
  const int dof = static_cast<int>(home.size());
  const Eigen::VectorXd e0 = Eigen::VectorXd::Unit(dof, 0), e1 = Eigen::VectorXd::Unit(dof, 1);
  const TimingLimits limits = uniformLimits(dof, 2.0, 3.0);
  Plan plan;
  Move move;
  move.transitIn = {home, home + e0, home + e0 + e1};
  move.transfer = {move.transitIn.back()};
  move.transitOut = {move.transitIn.back()};
  plan.moves.push_back(move);
  const double delta = 0.02;
  const CornerBlend blend = CornerBlend::at(home, home + e0, home + e0 + e1, delta);
  // Joints 0 and 1 span the arc's plane: the acceleration limit sets the speed, sqrt(a r).
  const double speed = std::sqrt(3.0 * blend.radius);
  EXPECT_NEAR(blend.maxSpeed(limits), speed, 1e-15);
  const double straight = Trapezoid(1.0 - blend.length, 2.0, 3.0, 0.0, speed).duration();
  EXPECT_NEAR(planDuration(plan, limits, delta), 2.0 * straight + blend.arcLength() / speed, 1e-12);
  // A joint moving on both pieces at the same speed limits the arc by the velocity too.
  const TimingLimits slow = uniformLimits(dof, 0.1, 3.0);
  const double stretch = std::hypot(1.0, blend.stepAngle());
  EXPECT_NEAR(blend.maxSpeed(slow), 0.1 / stretch, 1e-15);
}

TEST(PlanDuration, BlendsSaveTimeOnAZigZagAndCollinearEdgesStillTakeOneTrapezoid) {
  const Eigen::VectorXd home = armWorld().home();
  const int dof = static_cast<int>(home.size());
  const Eigen::VectorXd e0 = Eigen::VectorXd::Unit(dof, 0), e1 = Eigen::VectorXd::Unit(dof, 1);
  const TimingLimits limits = uniformLimits(dof, 2.0, 3.0);
  Plan plan;
  Move move;
  move.transitIn = {home};
  for (int k = 1; k <= 8; ++k) move.transitIn.push_back(home + 0.3 * k * e0 + (k % 2) * 0.2 * e1);
  move.transfer = {move.transitIn.back()};
  move.transitOut = {move.transitIn.back(), home + 2.4 * e0 + 0.5 * e1, home + 2.4 * e0 + e1};
  plan.moves.push_back(move);
  const double restToRest = planDuration(plan, limits, 0.0);
  double previous = restToRest;
  for (double delta : {0.005, 0.02, 0.1}) {
    const double blended = planDuration(plan, limits, delta);
    EXPECT_LT(blended, previous) << delta;
    previous = blended;
  }
  // The transit out is straight: one trapezoid, however large the deviation.
  Plan straight;
  straight.moves.push_back(move);
  straight.moves[0].transitIn = {home + 2.4 * e0, home + 2.4 * e0 + 0.5 * e1, home + 2.4 * e0 + e1};
  straight.moves[0].transfer = {straight.moves[0].transitIn.back()};
  straight.moves[0].transitOut = {straight.moves[0].transitIn.back()};
  EXPECT_NEAR(planDuration(straight, limits, 0.5), Trapezoid(1.0, 2.0, 3.0).duration(), 1e-12);
}

/// The plan `plan` of shelf_nonmonotone_swap's first object, as a plan file makeTrajectory()
/// accepts.
world::PlanFile planFile(const world::Problem& problem, const Plan& plan) {
  world::PlanFile file;
  file.problemFingerprint = problem.fingerprint();
  file.plan = plan;
  for (std::size_t m = 0; m < plan.moves.size(); ++m) file.records.push_back({"c", {}, {}});
  return file;
}

TEST(MakeTrajectory, SampledEveryMillisecondTheBlendedMotionStaysWithinBothLimits) {
  const world::Problem problem =
      world::Problem::load(kData + "/problems/shelf_nonmonotone_swap.json");
  const Eigen::VectorXd home = armWorld().home();
  const int dof = static_cast<int>(home.size());
  // A zig-zag in the first three joints, corners of every sharpness, and a reversal.
  Plan plan;
  Move move;
  move.object = 0;
  move.grasp = move.placeGrasp = 0;
  std::srand(3);
  move.transitIn = {home};
  for (int k = 0; k < 12; ++k) {
    Eigen::VectorXd step = Eigen::VectorXd::Zero(dof);
    step.head(3) = 0.3 * Eigen::Vector3d::Random();
    move.transitIn.push_back(move.transitIn.back() + step);
  }
  move.transfer = {move.transitIn.back(),
                   move.transitIn.back() + 0.2 * Eigen::VectorXd::Unit(dof, 1),
                   move.transitIn.back()};
  move.transitOut = {move.transitIn.back(), home};
  plan.moves.push_back(move);
  const world::PlanFile file = planFile(problem, plan);
  TrajectoryOptions options, unblended;
  options.blendDeviation = 0.05;
  unblended.blendDeviation = 0.0;
  const JointTrajectory t = makeTrajectory(armWorld(), problem, file, options);
  const TimingLimits limits = timingLimits(armWorld(), options);
  const robot::PlanningGroup& group = armWorld().group();
  EXPECT_NEAR(t.duration(), planDuration(plan, limits, 0.05), 1e-9);
  EXPECT_LT(t.duration(), makeTrajectory(armWorld(), problem, file, unblended).duration());
  // The group's joints in the trajectory's order.
  std::vector<int> column;
  for (const std::string& name : group.jointNames())
    column.push_back(static_cast<int>(std::find(t.jointNames.begin(), t.jointNames.end(), name) -
                                      t.jointNames.begin()));
  int blending = 0;
  for (std::size_t i = 0; i + 1 < t.points.size(); ++i) {
    const TrajectoryPoint& p = t.points[i];
    const TrajectoryPoint& next = t.points[i + 1];
    const double dt = next.time - p.time;
    ASSERT_GT(dt, 0.0);
    ASSERT_LE(dt, kMaxPointInterval + 1e-12);
    const Eigen::VectorXd q = p.positions + p.velocities * dt + 0.5 * p.accelerations * dt * dt;
    EXPECT_LT((q - next.positions).norm(), kBlendTolerance * (1.0 + 1e-6)) << i;
    // On an arc the acceleration is across the motion.
    blending +=
        p.velocities.norm() > 0.0 && std::abs(p.velocities.dot(p.accelerations)) <
                                         1e-9 * p.velocities.norm() * p.accelerations.norm();
    for (double s = 0.0; s <= dt; s += 1e-3)
      for (int j = 0; j < dof; ++j) {
        const int c = column[j];
        EXPECT_LE(std::abs(p.velocities[c] + p.accelerations[c] * s),
                  limits.velocity[j] * (1.0 + 1e-12))
            << group.jointNames()[j] << " at point " << i;
      }
    for (int j = 0; j < dof; ++j)
      EXPECT_LE(std::abs(p.accelerations[column[j]]), limits.acceleration[j] * (1.0 + 1e-12));
  }
  EXPECT_GT(blending, 0);
  // At rest at every segment's end, which is the plan's waypoint.
  ASSERT_EQ(t.events.size(), 2u);
  for (const GraspEvent& e : t.events) EXPECT_TRUE(t.points[e.point].velocities.isZero());
  EXPECT_TRUE(
      groupPositions(t, group, t.points[t.events[0].point]).isApprox(move.transfer.front(), 1e-15));
  EXPECT_TRUE(t.points.back().velocities.isZero());
  // Every point within the deviation of the plan's path (here: of its waypoints' polyline).
  for (const TrajectoryPoint& p : t.points) {
    const Eigen::VectorXd q = groupPositions(t, group, p);
    double nearest = std::numeric_limits<double>::infinity();
    for (const JointPath* path : {&move.transitIn, &move.transfer, &move.transitOut})
      for (std::size_t k = 0; k + 1 < path->size(); ++k) {
        const Eigen::VectorXd d = (*path)[k + 1] - (*path)[k];
        const double f = std::clamp((q - (*path)[k]).dot(d) / d.squaredNorm(), 0.0, 1.0);
        nearest = std::min(nearest, ((*path)[k] + f * d - q).norm());
      }
    EXPECT_LE(nearest, 0.05 * (1.0 + 1e-9));
  }
  // Without blends the same plan comes to rest at every corner.
  const JointTrajectory stops = makeTrajectory(armWorld(), problem, file, unblended);
  std::size_t atRest = 0;
  for (const TrajectoryPoint& p : stops.points) atRest += p.velocities.isZero();
  EXPECT_EQ(atRest, 1 + 12 + 2 + 1);  // home, every waypoint of the transit in, transfer, out
}

// From one move's place to the next pick the arm does not stop, through home or along a joined
// transit; it rests at attach, detach and the ends. Read back, the segments join as they did.
TEST(MakeTrajectory, TheArmPassesBetweenMovesWithoutStopping) {
  const world::Problem problem =
      world::Problem::load(kData + "/problems/shelf_nonmonotone_swap.json");
  const Eigen::VectorXd home = armWorld().home();
  const int dof = static_cast<int>(home.size());
  const Eigen::VectorXd e0 = Eigen::VectorXd::Unit(dof, 0), e1 = Eigen::VectorXd::Unit(dof, 1);
  Move first;
  first.object = 0;
  first.grasp = first.placeGrasp = 0;
  first.transitIn = {home, home + 0.4 * e0};
  first.transfer = {home + 0.4 * e0, home + 0.4 * e0 + 0.3 * e1};
  first.transitOut = {first.transfer.back(), home + 0.1 * e1};  // joined: not home
  Move second = first;
  second.transitIn = {home + 0.1 * e1, home - 0.3 * e0};
  second.transfer = {home - 0.3 * e0, home - 0.3 * e0 + 0.2 * e1};
  second.transitOut = {second.transfer.back(), home};
  Plan plan;
  plan.moves = {first, second};
  const world::PlanFile file = planFile(problem, plan);
  const JointTrajectory t = makeTrajectory(armWorld(), problem, file, TrajectoryOptions());
  const robot::PlanningGroup& group = armWorld().group();
  // At rest: the start, the four events and the end; nowhere else.
  std::size_t atRest = 0;
  for (const TrajectoryPoint& p : t.points) atRest += p.velocities.isZero();
  EXPECT_EQ(atRest, 1u + 4u + 1u);
  ASSERT_EQ(t.events.size(), 4u);
  for (const GraspEvent& e : t.events) EXPECT_TRUE(t.points[e.point].velocities.isZero());
  // The corner between the moves is blended, so the plan is faster than its moves one by one.
  Plan one, two;
  one.moves = {first};
  one.moves[0].transitOut.back() = home;
  two.moves = {second};
  two.moves[0].transitIn.front() = home;
  const TimingLimits limits = timingLimits(armWorld(), TrajectoryOptions());
  EXPECT_LT(t.duration(), planDuration(one, limits) + planDuration(two, limits));
  // Read back: move 0's transit-out ends where move 1's transit-in starts.
  const world::PlanFile back = toPlanFile(t, group);
  ASSERT_EQ(back.plan.moves.size(), 2u);
  EXPECT_TRUE(back.plan.moves[0].transitOut.back().isApprox(
      back.plan.moves[1].transitIn.front(), 1e-12));
  EXPECT_TRUE(back.plan.moves[1].transitOut.back().isApprox(home, 1e-12));
}

TEST(TimingLimits, TheScalesApplyAndMustBeInZeroToOne) {
  const robot::JointLimits joints =
      robot::JointLimits::load(armWorld().model(), armWorld().planningFile());
  const robot::PlanningGroup& group = armWorld().group();
  TrajectoryOptions options;
  options.velocityScale = 0.5;
  options.accelerationScale = 0.25;
  const TimingLimits limits = timingLimits(group, joints, options);
  ASSERT_EQ(limits.velocity.size(), group.dof());
  EXPECT_DOUBLE_EQ(limits.velocity[0], 0.5 * group.velocity()[0]);
  EXPECT_DOUBLE_EQ(limits.acceleration[0], 0.25 * robot::kDefaultAcceleration);
  EXPECT_TRUE(timingLimits(armWorld(), options).velocity.isApprox(limits.velocity));
  options.accelerationScale = 0.0;
  EXPECT_THROW(timingLimits(group, joints, options), Error);
  options.accelerationScale = 1.0;
  options.velocityScale = 1.5;
  EXPECT_THROW(timingLimits(group, joints, options), Error);
}

JointTrajectory twoPoints() {
  const robot::RobotModel& model = armWorld().model();
  const robot::PlanningGroup& group = armWorld().group();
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
  const Eigen::VectorXd home = group.fullConfiguration(armWorld().home());
  Eigen::VectorXd q = armWorld().home();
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

// Written point by point, the file is the document a JSON writer makes of it, and a bound on
// its bytes stops the writing once passed.
TEST(TrajectoryFile, WrittenPointByPointAsOneDocumentWithinABound) {
  const JointTrajectory t = twoPoints();
  const std::string text = toJson(t);
  EXPECT_EQ(text, nlohmann::json::parse(text).dump(1) + "\n");
  EXPECT_EQ(nlohmann::json::parse(text).at("points").size(), 2u);
  const std::string cut = toJson(t, 100);
  EXPECT_GT(cut.size(), 100u);
  EXPECT_LT(cut.size(), text.size());
  const std::string csv = toCsv(t);
  EXPECT_LT(toCsv(t, 10).size(), csv.size());
  EXPECT_GT(toCsv(t, 10).size(), 10u);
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
  EXPECT_EQ(groupPositions(back, armWorld().group(), back.points[1])[1],
            armWorld().home()[1] + 0.3);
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

TEST(TrajectoryFile, CsvQuotesNamesFromFilesAndNeutralisesFormulas) {
  // Before: a held object named `=1+1,"x"<LF>forged` (a problem's name) added a column and a row,
  // and a spreadsheet ran it as a formula; a joint name (the URDF's) likewise in the header.
  JointTrajectory t = twoPoints();
  t.jointNames[0] = "j,\"0\"";
  ASSERT_FALSE(t.events.empty());
  t.events[0].kind = EventKind::Attach;
  t.events[0].objectName = "=1+1,\"x\"\nforged";
  t.points.push_back(t.points.back());  // a point after the attach: it names what is held
  t.points.back().time = 2.5;
  const std::string csv = toCsv(t);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4 + 1) << csv;  // the name's own LF, quoted
  EXPECT_NE(csv.find(",\"j,\"\"0\"\"\","), std::string::npos) << csv;
  EXPECT_NE(csv.find(",\"'=1+1,\"\"x\"\"\nforged\","), std::string::npos) << csv;
  EXPECT_EQ(csvField("-0.25"), "-0.25");  // a number is no formula
  EXPECT_EQ(csvField("@SUM(A1)"), "\"'@SUM(A1)\"");
  EXPECT_EQ(csvField("a\rb"), "\"a\rb\"");
  EXPECT_EQ(csvField("plain"), "plain");
  // Spreadsheets skip the spaces before a formula (" =1+1" was written as it was, and computed).
  EXPECT_EQ(csvField(" =1+1"), "\"' =1+1\"");
  EXPECT_EQ(csvField("  @SUM(A1)"), "\"'  @SUM(A1)\"");
  EXPECT_EQ(csvField(" -0.25"), " -0.25");  // still a number
  EXPECT_EQ(csvField("a b"), "a b");
  // Before: a no-break space, an ideographic space or a byte-order mark first, and the fullwidth
  // formula characters, were written as they were.
  EXPECT_EQ(csvField("\u00a0=1+1"), "\"'\u00a0=1+1\"");
  EXPECT_EQ(csvField("\u3000\ufeff@SUM(A1)"), "\"'\u3000\ufeff@SUM(A1)\"");
  EXPECT_EQ(csvField("\uff1d1+1"), "\"'\uff1d1+1\"");
  EXPECT_EQ(csvField("\u2009\uff0b1"), "\"'\u2009\uff0b1\"");
  EXPECT_EQ(csvField("\u00a0plain"), "\u00a0plain");
}

TEST(MakeTrajectory, RefusesAScaleOutsideZeroToOne) {
  world::PlanFile file;
  const world::Problem problem = world::Problem::load(kData + "/problems/shelf_nonmonotone_swap.json");
  TrajectoryOptions options;
  options.velocityScale = 1.5;
  EXPECT_THROW(makeTrajectory(armWorld(), problem, file, options), Error);
  options.velocityScale = 1.0;
  options.accelerationScale = 0.0;
  EXPECT_THROW(makeTrajectory(armWorld(), problem, file, options), Error);
  options.accelerationScale = 1.0;
  file.problemFingerprint = "not this problem";
  EXPECT_THROW(makeTrajectory(armWorld(), problem, file, options), Error);
}

}  // namespace
}  // namespace rearrange::trajectory
