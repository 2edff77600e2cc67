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
/// Each straight joint-space edge qa -> qb of a plan is run at constant joint velocity, as fast
/// as the URDF velocity limits allow: its duration is max_i |qb_i - qa_i| / (s v_i) over the
/// group joints (v_i the joint's URDF velocity limit, s the velocity scale in (0, 1]), so the
/// slowest joint of the edge moves at s times its limit and every other joint slower. Velocity
/// changes step-wise at waypoints (the URDF has no acceleration limits); a controller that needs
/// smooth velocities should re-time the positions (e.g. MoveIt's time-optimal parameterisation).
/// A waypoint equal to the previous point (a segment join) is written once, so times increase
/// strictly.
///
/// @par Trajectory file format (JSON), close to ROS trajectory_msgs/JointTrajectory
/// @code{.json}
/// {
///   "format": "rearrange-trajectory", "version": 1,
///   "problem": {"file": "grid_shelf_8.json", "fingerprint": "3f2a9c0d81b7e644"},
///   "header": {"frame_id": "base_link"},             // the URDF root: every pose is in it
///   "joint_names": ["torso_joint_b1", "arm_left_joint_1_s", ...],  // every movable joint
///   "fixed_joints": ["base_link_torso", ...],         // every other URDF joint
///   "velocity_limits": [2.26893, ...],                // per joint_names (rad/s or m/s)
///   "velocity_scale": 1.0,
///   "time_parameterization": "constant velocity per edge, slowest joint at its limit",
///   "tcp_link": "arm_left_tcp",
///   "points": [{"positions": [...], "time_from_start": {"sec": 1, "nanosec": 250000000},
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
/// in the `link` frame; rotations are quaternions (x, y, z, w) as in geometry_msgs.
///
/// @par CSV
/// One header line `time_from_start,move,segment,held_object,<joint_names...>`, then one line per
/// point; held_object names the object the gripper holds on the edge arriving at the point.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "rearrange/core/ids.hpp"
#include "rearrange/collision/arm_world.hpp"
#include "rearrange/validate/plan_validator.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::trajectory {

/// How makeTrajectory() times a plan.
struct TrajectoryOptions {
  /// Fraction of the URDF velocity limits the trajectory uses, in (0, 1].
  double velocityScale = 1.0;
};

/// One point of the trajectory.
struct TrajectoryPoint {
  Eigen::VectorXd positions;  ///< one per JointTrajectory::jointNames (rad or m)
  double time = 0.0;          ///< time from the start (s)
  int move = 0;               ///< the move the point belongs to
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
  Eigen::VectorXd velocityLimits;        ///< per jointNames (0: the URDF gives none)
  double velocityScale = 1.0;
  std::vector<TrajectoryPoint> points;
  std::vector<GraspEvent> events;  ///< in time order: attach, detach per move

  /// Total duration (s): the last point's time, 0 if there is none.
  double duration() const { return points.empty() ? 0.0 : points.back().time; }
};

/// Duration (s) of the edge qa -> qb of group configurations at constant velocity, the slowest
/// joint at velocityScale times its limit (joints without a limit do not constrain it).
double edgeDuration(const robot::PlanningGroup& group, const Eigen::VectorXd& qa,
                    const Eigen::VectorXd& qb, double velocityScale = 1.0);

/// The trajectory of the plan in `file`, which solves `problem` on the robot of `setup`.
/// The plan is not validated here (PlanValidator does that).
/// @throws Error(InvalidArgument, "velocity scale", ...) for a scale outside (0, 1];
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
/// @throws Error(Parse, source, ...) for malformed JSON; Error(Schema, source, ...) for a missing
///         or wrong-typed field, positions of the wrong size or times that do not increase.
JointTrajectory parseTrajectory(const std::string& text, const std::string& source);

/// The plan a trajectory encodes, as a plan file the PlanValidator replays: per move its object,
/// the attach pose as `from`, the detach pose as `to` (the object's rest pose, so `place_grasp`
/// is the held grasp: the same motion, without the regrasp bookkeeping), and its three segments
/// from the points (each segment starting at the point before its first one).
/// @throws Error(Schema, "trajectory", ...) for events that do not pair up, a move without one of
///         its three segments; Error(Mismatch, ...) as groupPositions().
world::PlanFile toPlanFile(const JointTrajectory& trajectory, const robot::PlanningGroup& group);

}  // namespace rearrange::trajectory
