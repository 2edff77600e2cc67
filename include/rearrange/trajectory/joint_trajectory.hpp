#pragma once
/// @file
/// A plan as a timed joint trajectory of the whole robot, for use outside this library (a ROS
/// controller, a simulator, a spreadsheet). Every URDF joint is named: the movable ones carry a
/// position at every point (the planning group's from the plan, every other joint, a tucked arm
/// or the torso, at the value the planning file fixes), the fixed ones are listed apart. Attach
/// and detach events say when the gripper takes and releases which object, with the grasp
/// transform X_GO and the object's pose at that end.
///
/// @par Path
/// The plan's path is the piecewise-linear joint-space path the PlanValidator replays. The
/// trajectory follows the path model of Kunz and Stilman, "Time-optimal trajectory generation
/// for path following with bounded acceleration and velocity" (RSS 2012):
/// - the path is cut into stretches at every attach and detach and at its two ends: the arm is
///   at rest there (from a place to the next pick, through home or along the joined transits of
///   core/plan.hpp, it does not stop);
/// - within a stretch, consecutive edges whose directions differ by less than
///   kCollinearTolerance form one straight piece (its interior waypoints are passed exactly,
///   except those an arc cuts off);
/// - each interior corner between two pieces is replaced by a circular arc tangent to both
///   (CornerBlend): it starts and ends l = min(half of each piece, delta sin(a/2) / (1 -
///   cos(a/2))) from the corner along the pieces, a the angle between their directions, and has
///   radius l / tan(a/2), so it passes at most delta (TrajectoryOptions::blendDeviation, rad,
///   joint-space Euclidean) from the corner and no point of it is further from the validated
///   path. With delta = 0 (or at an exact reversal) there is no arc: the arm stops at the
///   corner.
///
/// @par Time parameterisation
/// Not the exact phase-plane integration of Kunz and Stilman (TOTG), but a simpler scheme that
/// keeps both limits by construction, v_i and a_i the joint's limits times the scales:
/// - through each arc the speed along the path is constant, at most min_i v_i / (sqrt(1 +
///   phi^2) w_i) and min_i sqrt(a_i r / w_i), w_i = sqrt(x_i^2 + y_i^2) with x, y the
///   orthonormal basis of the arc's plane: the unit tangent and the unit normal each have
///   components at most w_i, the acceleration is speed^2 / r along the normal, and phi
///   (kBlendStepAngle at most) is the angle between points, which keeps the parabola between
///   points (below) within the velocity limits too;
/// - along the straight part of each piece, every joint synchronised, the speed follows a
///   Trapezoid from its entry to its exit speed under ds/dt <= min_i v_i / |u_i| and |d2s/dt2| <=
///   min_i a_i / |u_i| (u the piece's direction): accelerate at the limit, cruise at the speed
///   limit if the piece is long enough, decelerate at the limit;
/// - the arc speeds are set by one forward and one backward pass over the stretch (each arc at
///   most its limit above and at most sqrt(v^2 + 2 A L) from its neighbours' v, A and L those of
///   the straight between them), so every straight can reach its exit speed.
///
/// The arcs are at constant speed even where a faster, varying speed would be allowed, so the
/// timing is near the optimum for this path, not at it. With delta = 0 it is the exact optimum for
/// the validated path itself: every piece from rest to rest. The limits are robot::JointLimits
/// (robot/joint_limits.hpp): the URDF's velocities, a joint_limits.yaml beside the planning file,
/// the planning file's `acceleration_limits`, robot::kDefaultAcceleration. The PlanValidator
/// checked the plan's straight edges, not the arcs: `rearrange export` validates the trajectory it
/// writes (read back with toPlanFile()) and times a move whose blends collide with delta = 0
/// (TrajectoryOptions::unblendedMoves).
///
/// @par Points
/// A point at the start and end of every straight part and arc, at every waypoint passed, at
/// every switch between phases (end of acceleration, end of cruise), and samples between them so
/// that consecutive points are at most kMaxPointInterval apart and, on an arc, at most
/// min(kBlendStepAngle, (6 kBlendTolerance / r)^(1/3)) apart in angle. A point's accelerations
/// are those of the motion leaving it (they change step-wise at a phase switch; the last point's
/// are 0), and between consecutive points k and k + 1 the motion is
/// q(t) = q_k + v_k (t - t_k) + a_k (t - t_k)^2 / 2: exactly on a straight part; on an arc this
/// parabola stays within kBlendTolerance (rad) of the arc and its velocity within
/// |v| phi^2 / 2 of the arc's, and both the parabola's velocity and its acceleration stay within
/// the limits. The chords between points, which the PlanValidator replays from a file, lie within
/// r (1 - cos(phi / 2)) of the arc. A waypoint within 1e-9 rad of the previous point is the same
/// point, written once, so times increase strictly.
///
/// @par Trajectory file format (JSON), close to ROS trajectory_msgs/JointTrajectory
/// @code{.json}
/// {
///   "format": "rearrange-trajectory", "version": 2,
///   "problem": {"file": "grid_shelf_8.json", "fingerprint": "3f2a9c0d81b7e644"},
///   "header": {"frame_id": "base_link"},             // the URDF root: every pose is in it
///   "joint_names": ["torso_joint_b1", "arm_left_joint_1_s", ...],  // every movable joint
///   "fixed_joints": ["base_link_torso", ...],         // every other URDF joint
///   "velocity_limits": [2.26893, ...],                // per joint_names (rad/s or m/s)
///   "acceleration_limits": [3.0, ...],                // per joint_names (rad/s^2 or m/s^2)
///   "velocity_scale": 1.0, "acceleration_scale": 1.0,  // the fractions of the limits used
///   "blend_deviation": 0.02,                          // delta (rad): 0, a stop at every corner
///   "unblended_moves": [3],                           // moves timed with delta = 0
///   "time_parameterization": "straight pieces and circular blends (Kunz and Stilman 2012) ...",
///   "tcp_link": "arm_left_tcp",
///   "points": [{"positions": [...], "velocities": [...], "accelerations": [...],
///               "time_from_start": {"sec": 1, "nanosec": 250000000},
///               "move": 0, "segment": "transit_in"}, ...],
///   "events": [{"type": "attach", "move": 0, "point": 14, "time": 2.53,
///               "object": "c0", "object_index": 0, "link": "arm_left_tcp",
///               "grasp": 3, "place_grasp": 3,
///               "gripper_to_object": {"translation": [x, y, z], "rotation": [qx, qy, qz, qw]},
///               "object_pose": {"translation": [...], "rotation": [...]}}, ...]
/// }
/// @endcode
/// `segment` names the segment that arrives at the point ("start" for the first point, the home
/// configuration at time 0). An attach event is at the last point of a move's transit-in (the
/// object at its start pose), a detach event at the last point of its transfer (the object where
/// it is released). `gripper_to_object` is X_GO, the object frame O (centre of its bottom face)
/// in the `link` frame; rotations are quaternions (x, y, z, w) as in geometry_msgs. The limits
/// are those before the scales. A file without `blend_deviation` and `unblended_moves` (written
/// before blends) is read with 0 and none, which is how it was timed. Version 1 files (each edge at
/// constant velocity, positions only) are read too, with empty velocities, accelerations and
/// acceleration limits.
///
/// @par CSV
/// One header line `time_from_start,move,segment,held_object,<joint_names...>,
/// <joint_names>_velocity...,<joint_names>_acceleration...`, then one line per point; held_object
/// names the object the gripper holds on the edge arriving at the point.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/arm/arm_world.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/robot/joint_limits.hpp"
#include "rearrange/validate/plan_validator.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::trajectory {

/// The blend deviation makeTrajectory(), planDuration() and `rearrange export` use by default
/// (rad, joint-space Euclidean): about a degree, well inside the planner's collision margins of
/// the straight edges yet enough to keep the arm moving through most corners.
inline constexpr double kDefaultBlendDeviation = 0.02;

struct JointTrajectory;

/// How makeTrajectory() and timingLimits() time a plan.
struct TrajectoryOptions {
  /// Fraction of the velocity limits the trajectory uses, in (0, 1].
  double velocityScale = 1.0;
  /// Fraction of the acceleration limits the trajectory uses, in (0, 1].
  double accelerationScale = 1.0;
  /// How far (rad, joint-space Euclidean, >= 0) the path may pass from a corner between two
  /// rests (the file comment); 0 stops the arm at every corner.
  double blendDeviation = kDefaultBlendDeviation;
  /// Moves (by index) timed with no blends, at rest at every corner: `rearrange export`'s
  /// fallback for a move whose blends collide. The stretch from a place to the next pick is
  /// one, shared by two moves: it goes without blends if either move is listed.
  std::vector<int> unblendedMoves;
  /// The most values (points times joints) the trajectory may hold, 0 for no bound: a longer one
  /// is refused by makeTrajectory() before its points are made (slow limits timed a plan at
  /// 2e7 points, 4 GB).
  double maxValues = 0;
  /// Called by makeValidTrajectory() on each trajectory it makes, before the validator replays
  /// it (which takes seconds at a million points): `rearrange export` writes the text there and
  /// refuses one beyond the file bound without that wait. May throw.
  std::function<void(const JointTrajectory&)> beforeValidation;
};

/// Consecutive edges whose unit directions differ by less than this (the angle, rad) are one
/// straight piece: the velocity's direction then jumps by at most this fraction of its size.
inline constexpr double kCollinearTolerance = 1e-6;
/// The largest time (s) between two consecutive points of a trajectory.
inline constexpr double kMaxPointInterval = 0.05;
/// The largest angle (rad) of an arc between two consecutive points.
inline constexpr double kBlendStepAngle = 0.05;
/// How far (rad) the parabola between two points of an arc may stray from the arc.
inline constexpr double kBlendTolerance = 1e-6;

/// How time_parameterization describes the timing in a trajectory file.
inline constexpr char kTimeParameterization[] =
    "straight pieces joined by circular blends passing at most blend_deviation from the corners "
    "(Kunz and Stilman 2012 path), constant speed through each blend and time-optimal trapezoids "
    "between (not their exact phase-plane integration): at rest at the start, attach, detach and "
    "the end, and at every corner with blend_deviation 0";

/// @brief The time-optimal motion over a distance from an entry speed to an exit speed with
/// bounded speed and acceleration: accelerate at the limit, cruise at the speed limit,
/// decelerate at the limit (a trapezoid of speed over time), or without the cruise (a triangle)
/// when the distance is too short to reach the speed limit. From rest to rest (both speeds 0),
/// the trapezoid is maxSpeed^2 / maxAcceleration or more long.
class Trapezoid {
 public:
  /// The profile's state at one time.
  struct State {
    double position = 0.0;      ///< distance covered
    double speed = 0.0;         ///< its first derivative
    double acceleration = 0.0;  ///< its second derivative, that of the phase starting then
  };

  /// @param distance >= 0; @param maxSpeed > 0, infinity for none; @param maxAcceleration > 0;
  /// @param entrySpeed,exitSpeed in [0, maxSpeed], their squares at most 2 maxAcceleration
  /// distance apart (up to rounding).
  /// @throws Error(InvalidArgument, "speed profile", ...) for other values.
  Trapezoid(double distance, double maxSpeed, double maxAcceleration, double entrySpeed = 0.0,
            double exitSpeed = 0.0);

  double distance() const { return distance_; }
  /// The highest speed reached.
  double peakSpeed() const { return peak_; }
  /// When the acceleration phase ends (0 if the entry speed is the peak).
  double accelerationEnd() const { return accelerationTime_; }
  /// When the deceleration phase starts (accelerationEnd() for a triangle).
  double decelerationStart() const { return accelerationTime_ + cruiseTime_; }
  double duration() const { return accelerationTime_ + cruiseTime_ + decelerationTime_; }

  /// The state at time t, clamped to [0, duration()]; at a phase switch the acceleration is the
  /// next phase's, at the end 0.
  State at(double t) const;
  /// When the position `s` (clamped to [0, distance()]) is reached.
  double timeAt(double s) const;

 private:
  double distance_ = 0.0, acceleration_ = 0.0, peak_ = 0.0, entry_ = 0.0, exit_ = 0.0;
  double accelerationTime_ = 0.0, cruiseTime_ = 0.0, decelerationTime_ = 0.0;
};

/// Velocity and acceleration limits of the planning group's joints with the scales applied:
/// what a trajectory keeps within.
struct TimingLimits {
  Eigen::VectorXd velocity;      ///< per group joint (rad/s or m/s); 0: none
  Eigen::VectorXd acceleration;  ///< per group joint (rad/s^2 or m/s^2), > 0
};

/// @brief The circular blend of Kunz and Stilman (2012) at a corner between two straight pieces
/// (the file comment): theta in [0, angle] runs along the arc
/// p(theta) = center + radius (sin(theta) x - cos(theta) y), from the point `length` before the
/// corner on the first piece (theta = 0, tangent x, the first piece's direction) to the point
/// `length` after it on the second.
struct CornerBlend {
  Eigen::VectorXd center, x, y;  ///< x, y orthonormal: the first direction, towards the second
  double radius = 0.0;
  double angle = 0.0;   ///< between the pieces' directions (rad)
  double length = 0.0;  ///< along each piece from the corner; 0: no arc, a stop

  /// The blend at `corner`, between the pieces previous -> corner and corner -> next, passing
  /// at most `deviation` from the corner; none (length 0) for a deviation of 0, directions that
  /// do not differ by more than kCollinearTolerance or are opposite.
  static CornerBlend at(const Eigen::VectorXd& previous, const Eigen::VectorXd& corner,
                        const Eigen::VectorXd& next, double deviation);

  bool empty() const { return length == 0.0; }
  double arcLength() const { return radius * angle; }
  Eigen::VectorXd position(double theta) const;
  /// The unit tangent at theta: the direction of motion.
  Eigen::VectorXd tangent(double theta) const;
  /// The unit normal at theta, towards the centre: the acceleration at speed v is v^2 / radius
  /// times it.
  Eigen::VectorXd normal(double theta) const;
  /// The largest angle between two points written on the arc (the file comment).
  double stepAngle() const;
  /// The constant speed along the arc within `limits` (the file comment).
  double maxSpeed(const TimingLimits& limits) const;
};

/// The limits of `group`'s joints in `limits`, times the options' scales.
/// @throws Error(InvalidArgument, "velocity scale" | "acceleration scale", ...) for a scale
///         outside (0, 1].
TimingLimits timingLimits(const robot::PlanningGroup& group, const robot::JointLimits& limits,
                          const TrajectoryOptions& options = {});

/// The limits makeTrajectory() times `world`'s plans with: its joint limits
/// (arm::ArmWorld::jointLimits()), scaled.
/// @throws Error as timingLimits() above.
TimingLimits timingLimits(const arm::ArmWorld& world, const TrajectoryOptions& options = {});

/// The duration (s) of the arm motion of `plan` timed as makeTrajectory() does with this blend
/// deviation (the file comment), without building the trajectory. It does not check the blends
/// for collisions (`rearrange export` does, and falls back to 0 where they collide).
/// @throws Error(Mismatch, "plan", ...) for a waypoint of another size than the limits;
///         Error(InvalidArgument, "timing limits", ...) for limits of different sizes or an
///         acceleration limit that is not positive; Error(InvalidArgument, "blend deviation", ...)
///         for a deviation that is negative or not finite.
double planDuration(const Plan& plan, const TimingLimits& limits,
                    double blendDeviation = kDefaultBlendDeviation);

/// One point of the trajectory.
struct TrajectoryPoint {
  Eigen::VectorXd positions;      ///< one per JointTrajectory::jointNames (rad or m)
  Eigen::VectorXd velocities;     ///< one per joint (rad/s or m/s); empty in a version 1 file
  Eigen::VectorXd accelerations;  ///< leaving the point (rad/s^2 or m/s^2); empty in version 1
  double time = 0.0;              ///< time from the start (s)
  int move = 0;                   ///< the move the point belongs to
  /// The segment arriving at the point; None for the first point (home at time 0).
  validate::Segment segment = validate::Segment::None;
};

enum class EventKind { Attach, Detach };

/// The gripper takes (Attach) or releases (Detach) an object.
struct GraspEvent {
  EventKind kind = EventKind::Attach;
  int move = 0;
  int point = 0;      ///< index into JointTrajectory::points
  double time = 0.0;  ///< that point's time (s)
  ObjectId object = kInvalidId;
  std::string objectName;
  GraspId grasp = kInvalidId;       ///< the grasp holding the object
  GraspId placeGrasp = kInvalidId;  ///< the grasp the place configuration was planned for
  Eigen::Isometry3d X_GO = Eigen::Isometry3d::Identity();  ///< object in the TCP frame
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< object at this end
};

/// A timed trajectory of every movable joint of the robot (see the file comment).
struct JointTrajectory {
  std::string problemFile;
  std::string problemFingerprint;
  std::string frameId;                   ///< the URDF root link
  std::string tcpLink;                   ///< the planning group's tip link
  std::vector<std::string> jointNames;   ///< every movable, non-mimic joint, in URDF order
  std::vector<std::string> fixedJoints;  ///< every other joint of the URDF
  Eigen::VectorXd velocityLimits;        ///< per jointNames (0: none), before the scale
  Eigen::VectorXd accelerationLimits;    ///< per jointNames, before the scale; empty in version 1
  double velocityScale = 1.0;
  double accelerationScale = 1.0;
  double blendDeviation = 0.0;      ///< TrajectoryOptions::blendDeviation it was timed with
  std::vector<int> unblendedMoves;  ///< TrajectoryOptions::unblendedMoves it was timed with
  std::vector<TrajectoryPoint> points;
  std::vector<GraspEvent> events;  ///< in time order: attach, detach per move

  /// Total duration (s): the last point's time, 0 if there is none.
  double duration() const { return points.empty() ? 0.0 : points.back().time; }
};

/// The trajectory of the plan in `file`, which solves `problem` on the robot of `armWorld`.
/// The plan is not validated here (PlanValidator does that).
/// @throws Error as timingLimits(world, options) and planDuration();
///         Error(Mismatch, file.source, ...) for a plan of another problem, a move whose object
///         is not in the problem or whose grasp is not of its type, or waypoints of another
///         dimension than the group's.
JointTrajectory makeTrajectory(const arm::ArmWorld& armWorld, const world::Problem& problem,
                               const world::PlanFile& file, const TrajectoryOptions& options = {});

/// What makeValidTrajectory() made of a plan: its trajectory, or why there is none.
struct ValidTrajectory {
  /// Set when the plan and its trajectory (read back with toPlanFile()) are both valid.
  std::optional<JointTrajectory> trajectory;
  /// When there is no trajectory: true if the plan itself is invalid, false if the trajectory
  /// of a valid plan without blends is (which should never happen).
  bool planInvalid = false;
  std::string violation;  ///< the first violation when there is no trajectory
  /// Why moves were timed without blends: each blended move's violation, in the order found.
  std::vector<std::string> blendViolations;
};

/// The trajectory `rearrange export` writes: the plan of `file` replayed by `validator` first
/// (an invalid plan gets none), then timed with `options` and the trajectory replayed too; a move
/// whose blends make it invalid is timed again without them (TrajectoryOptions::unblendedMoves),
/// until the trajectory is valid or a violation is not the blends' doing. `note`, if given, is
/// told of each move timed again (its index and violation).
/// @throws Error as PlanValidator::validate(problem, file) and makeTrajectory().
ValidTrajectory makeValidTrajectory(
    const arm::ArmWorld& armWorld, const validate::PlanValidator& validator,
    const world::Problem& problem, const world::PlanFile& file, TrajectoryOptions options = {},
    const std::function<void(int move, const std::string& violation)>& note = {});

/// The group configuration (robot::PlanningGroup joint order) of `point`.
/// @throws Error(Mismatch, "trajectory", ...) if the trajectory lacks one of the group's joints.
Eigen::VectorXd groupPositions(const JointTrajectory& trajectory,
                               const robot::PlanningGroup& group, const TrajectoryPoint& point);

/// The trajectory file text (see the file comment), and its CSV form. Written point by point,
/// they stop once the text passes `maxBytes`: a text longer than maxBytes is then incomplete
/// (the caller refuses it), and a trajectory too long to write costs no more than that.
std::string toJson(const JointTrajectory& trajectory,
                   std::size_t maxBytes = std::numeric_limits<std::size_t>::max());
std::string toCsv(const JointTrajectory& trajectory,
                  std::size_t maxBytes = std::numeric_limits<std::size_t>::max());

/// Reads a trajectory file written by toJson(); `source` names it in messages.
/// @throws Error(Parse, source, ...) for malformed JSON; Error(Schema, source, ...) for another
///         format or version, a missing or wrong-typed field, positions, velocities or
///         accelerations of the wrong size or times that do not increase.
JointTrajectory parseTrajectory(const std::string& text, const std::string& source);

/// The plan a trajectory encodes, as a plan file the PlanValidator replays: per move its object,
/// the attach pose as `from`, the detach pose as `to` (the object's rest pose, so `place_grasp`
/// is the held grasp: the same motion, without the regrasp bookkeeping), and its three segments
/// from the points (each segment starting at the point before its first one).
/// @throws Error(Schema, "trajectory", ...) for events that do not pair up, a move without one of
///         its three segments; Error(Mismatch, ...) as groupPositions().
world::PlanFile toPlanFile(const JointTrajectory& trajectory, const robot::PlanningGroup& group);

}  // namespace rearrange::trajectory
