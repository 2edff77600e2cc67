#pragma once
/// @file
/// A plan as a timed joint trajectory of the whole robot, for use outside this library (a ROS
/// controller, a simulator, a spreadsheet). Every URDF joint is named: the movable ones carry a
/// position at every point (the planning group's from the plan, every other joint, a tucked arm
/// or the torso, at the value the planning file fixes), the fixed ones are listed apart. Attach
/// and detach events say when the gripper takes and releases which object, with the grasp
/// transform X_GO and the object's pose at that end.
///
/// @par Time parameterisation
/// The trajectory follows the plan's path, the piecewise-linear joint-space path the PlanValidator
/// replays: every position lies on it. A motion with bounded acceleration cannot turn a corner of
/// such a path at non-zero speed, so its time-optimal parameterisation within velocity and
/// acceleration limits (Kunz and Stilman, "Time-optimal trajectory generation for path following
/// with bounded acceleration and velocity", RSS 2012, with zero blend deviation) is:
/// - consecutive edges whose directions differ by less than kCollinearTolerance form one straight
///   piece qa -> qb (its interior waypoints are still passed exactly);
/// - each piece runs from rest to rest, q = qa + s d with d = qb - qa and s from 0 to 1, every
///   joint synchronised, with the time-optimal profile of s (RestToRest) under
///   ds/dt <= min_i v_i / |d_i| and |d2s/dt2| <= min_i a_i / |d_i|, v_i and a_i the joint's
///   velocity and acceleration limits times the scales: accelerate at the limit, cruise at the
///   speed limit if the piece is long enough for it (a trapezoid of speed over time) or not (a
///   triangle), decelerate at the limit.
///
/// The velocity is therefore zero at every corner, and always at an attach or detach (the end of
/// a transit-in or of a transfer ends a piece even where the path goes on straight). This is the
/// optimum for the path as validated; making the path itself shorter and smoother is a separate
/// step, before the timing. The limits are robot::JointLimits (robot/joint_limits.hpp): the URDF's
/// velocities, a joint_limits.yaml beside the planning file, the planning file's
/// `acceleration_limits`, robot::kDefaultAcceleration.
///
/// @par Points
/// A point at the start and end of every piece, at every waypoint, at every switch between
/// phases (end of acceleration, end of cruise), and samples between them so that consecutive
/// points are at most kMaxPointInterval apart, so a consumer that interpolates linearly (the
/// viewer, a spreadsheet) still sees the speed profile. A point's accelerations are those of the
/// motion leaving it (they change step-wise at a phase switch; the last point's are 0), so
/// between consecutive points k and k + 1 the motion is exactly
/// q(t) = q_k + v_k (t - t_k) + a_k (t - t_k)^2 / 2. A waypoint within 1e-9 rad of the previous
/// point is the same point, written once, so times increase strictly.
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
///   "time_parameterization": "time-optimal rest-to-rest per straight piece, ...",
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
/// are those before the scales. Version 1 files (each edge at constant velocity, positions only)
/// are read too, with empty velocities, accelerations and acceleration limits.
///
/// @par CSV
/// One header line `time_from_start,move,segment,held_object,<joint_names...>,
/// <joint_names>_velocity...,<joint_names>_acceleration...`, then one line per point; held_object
/// names the object the gripper holds on the edge arriving at the point.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "rearrange/core/ids.hpp"
#include "rearrange/collision/arm_world.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/robot/joint_limits.hpp"
#include "rearrange/validate/plan_validator.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::trajectory {

/// How makeTrajectory() and timingLimits() time a plan.
struct TrajectoryOptions {
  /// Fraction of the velocity limits the trajectory uses, in (0, 1].
  double velocityScale = 1.0;
  /// Fraction of the acceleration limits the trajectory uses, in (0, 1].
  double accelerationScale = 1.0;
};

/// Consecutive edges whose unit directions differ by less than this (the angle, rad) are one
/// straight piece: the velocity's direction then jumps by at most this fraction of its size.
inline constexpr double kCollinearTolerance = 1e-6;
/// The largest time (s) between two consecutive points of a trajectory.
inline constexpr double kMaxPointInterval = 0.05;
/// How time_parameterization describes the timing in a trajectory file.
inline constexpr char kTimeParameterization[] =
    "time-optimal rest-to-rest per straight piece (Kunz and Stilman 2012, zero blend "
    "deviation): stops at every corner, attach and detach";

/// @brief The time-optimal motion over a distance from rest to rest with bounded speed and
/// acceleration: accelerate at the limit, cruise at the speed limit, decelerate at the limit (a
/// trapezoid of speed over time), or without the cruise (a triangle) when the distance is
/// shorter than maxSpeed^2 / maxAcceleration.
class RestToRest {
 public:
  /// The profile's state at one time.
  struct State {
    double position = 0.0;      ///< distance covered
    double speed = 0.0;         ///< its first derivative
    double acceleration = 0.0;  ///< its second derivative, that of the phase starting then
  };

  /// @param distance >= 0; @param maxSpeed > 0, infinity for none; @param maxAcceleration > 0.
  /// @throws Error(InvalidArgument, "rest-to-rest profile", ...) for other values.
  RestToRest(double distance, double maxSpeed, double maxAcceleration);

  double distance() const { return distance_; }
  /// The highest speed reached: maxSpeed (trapezoid) or sqrt(distance * maxAcceleration).
  double peakSpeed() const { return peak_; }
  /// When the acceleration phase ends.
  double accelerationEnd() const { return accelerationTime_; }
  /// When the deceleration phase starts (accelerationEnd() for a triangle).
  double decelerationStart() const { return accelerationTime_ + cruiseTime_; }
  /// distance / maxSpeed + maxSpeed / maxAcceleration (trapezoid), 2 sqrt(distance /
  /// maxAcceleration) (triangle).
  double duration() const { return 2.0 * accelerationTime_ + cruiseTime_; }

  /// The state at time t, clamped to [0, duration()]; at a phase switch the acceleration is the
  /// next phase's, at the end 0.
  State at(double t) const;
  /// When the position `s` (clamped to [0, distance()]) is reached.
  double timeAt(double s) const;

 private:
  double distance_ = 0.0, acceleration_ = 0.0, peak_ = 0.0;
  double accelerationTime_ = 0.0, cruiseTime_ = 0.0;
};

/// Velocity and acceleration limits of the planning group's joints with the scales applied:
/// what a trajectory keeps within.
struct TimingLimits {
  Eigen::VectorXd velocity;      ///< per group joint (rad/s or m/s); 0: none
  Eigen::VectorXd acceleration;  ///< per group joint (rad/s^2 or m/s^2), > 0
};

/// The limits of `group`'s joints in `limits`, times the options' scales.
/// @throws Error(InvalidArgument, "velocity scale" | "acceleration scale", ...) for a scale
///         outside (0, 1].
TimingLimits timingLimits(const robot::PlanningGroup& group, const robot::JointLimits& limits,
                          const TrajectoryOptions& options = {});

/// The limits makeTrajectory() times `world`'s plans with: robot::JointLimits::load() of its
/// robot and planning file, scaled.
/// @throws Error as timingLimits() above and robot::JointLimits::load().
TimingLimits timingLimits(const collision::ArmWorld& world, const TrajectoryOptions& options = {});

/// The duration (s) of the arm motion of `plan` timed as makeTrajectory() does (the file
/// comment), without building the trajectory: the sum of its pieces' RestToRest durations.
/// @throws Error(Mismatch, "plan", ...) for a waypoint of another size than the limits;
///         Error(InvalidArgument, "timing limits", ...) for limits of different sizes or an
///         acceleration limit that is not positive.
double planDuration(const Plan& plan, const TimingLimits& limits);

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
  std::vector<TrajectoryPoint> points;
  std::vector<GraspEvent> events;  ///< in time order: attach, detach per move

  /// Total duration (s): the last point's time, 0 if there is none.
  double duration() const { return points.empty() ? 0.0 : points.back().time; }
};

/// The trajectory of the plan in `file`, which solves `problem` on the robot of `setup`.
/// The plan is not validated here (PlanValidator does that).
/// @throws Error as timingLimits(world, options);
///         Error(Mismatch, file.source, ...) for a plan of another problem, a move whose object
///         is not in the problem or whose grasp is not of its type, or waypoints of another
///         dimension than the group's.
JointTrajectory makeTrajectory(const collision::ArmWorld& setup, const world::Problem& problem,
                               const world::PlanFile& file, const TrajectoryOptions& options = {});

/// The group configuration (robot::PlanningGroup joint order) of `point`.
/// @throws Error(Mismatch, "trajectory", ...) if the trajectory lacks one of the group's joints.
Eigen::VectorXd groupPositions(const JointTrajectory& trajectory,
                               const robot::PlanningGroup& group, const TrajectoryPoint& point);

/// The trajectory file text (see the file comment), and its CSV form.
std::string toJson(const JointTrajectory& trajectory);
std::string toCsv(const JointTrajectory& trajectory);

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
