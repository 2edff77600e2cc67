#pragma once
/// @file
/// PlanValidator: an independent replay of a plan (docs/architecture.md). It uses nothing of any
/// planner's state: only the robot (the planning group inside a CollisionChecker with the scene's
/// static obstacles as given, not inflated), the home configuration, and the scene (object types
/// and their grasp sets, support regions). Objects are given by type and placements X_WO, so a plan
/// file and its problem file suffice; an in-memory Plan's pose ids resolve through the world
/// PosePool (world data).
///
/// The replay starts from the start arrangement and, for every move in order, checks:
///   - the moved object rests at the move's `from` (an object never changes pose unless carried);
///   - the grasp is one of its type's grasp set, allowed on the support regions of both ends;
///   - the place: the object at `to` rests on a support surface, touches no static obstacle and
///     overlaps no resting object (placement cylinders, world::Scene::objectsOverlap());
///   - every segment has waypoints of the group's dimension, finite and within the joint limits;
///   - the segments join: transit-in starts where the arm is (home for the first move, else
///     where the previous transit-out ended: core/plan.hpp), its end is the transfer's start, the
///     transfer's end is transit-out's start, and the last move's transit-out ends at home (per
///     joint, within ValidatorOptions::joinTolerance);
///   - forward kinematics of the transfer's first and last waypoints gives the TCP at
///     X_WO(from) X_OG(grasp) and X_WO(to) X_OG(grasp) (position and orientation tolerances);
///   - every segment, interpolated linearly in joint space so that no joint moves more than
///     ValidatorOptions::maxJointStep between two checked states (ends included), is free at
///     every checked state of self-collision and the static obstacles, and of every resting
///     object: in transit all objects at their current poses (the one about to be grasped or just
///     released included), in transfer all but the held one; in transfer the held object, attached
///     to the TCP at X_GO = X_OG⁻¹, is free of the static obstacles (its support surface excepted,
///     collision::kHeldObjectLift), of the robot's non-gripper links and of the resting objects.
/// After the last move every object must be at its goal placement. The first violation is
/// reported with its move, segment, waypoint or step, and a reason naming what collided.
/// Objects are checked with their types' collision shapes (a mesh type's mesh).
///
/// Placements are compared with world::PosePool's match tolerances (position and yaw).
///
/// Frames: W is the robot's root frame (the scene's world frame); O an object frame (origin at the
/// centre of its bottom face); G the TCP frame (the planning group's tip). Radians and metres.
///
/// Threads: validate() is const and may run on several threads at once.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/arm/arm_world.hpp"
#include "rearrange/collision/collision_checker.hpp"
#include "rearrange/collision/prepared_shape.hpp"
#include "rearrange/core/instance.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/world/grasp_set.hpp"
#include "rearrange/world/plan_io.hpp"
#include "rearrange/world/pose_pool.hpp"
#include "rearrange/world/problem.hpp"
#include "rearrange/world/scene.hpp"

namespace rearrange::validate {

/// The three arm motions of a move (None: the violation is not in one segment).
enum class Segment { None, TransitIn, Transfer, TransitOut };

/// "transit_in", "transfer", "transit_out" (the plan file's names), or "" for None.
const char* toString(Segment segment);

/// Parameters of PlanValidator: the interpolation step and the join and grasp tolerances.
struct ValidatorOptions {
  /// Largest change of any joint between two consecutive checked states (rad). The default moves
  /// no point of the SDA10F arm (a held object included) more than about 1.5 mm per joint, several
  /// times finer than the roadmap's 8 mm workspace resolution.
  double maxJointStep = arm::ArmWorld::kExactJointStep;
  /// The range maxJointStep may take (rad). Below 1e-5 a replay would check millions of states
  /// per segment for no gain; above 0.01 it would check less finely than the planner moved
  /// (a validator must never be made to check less than the plan needs).
  static constexpr double kMinJointStep = 1e-5;
  static constexpr double kMaxJointStep = 0.01;
  /// Segments join, and start or end at home, when every joint differs by at most this (rad).
  double joinTolerance = 1e-6;
  /// Grasp configurations: largest TCP position error (m) and rotation error (rad) against
  /// X_WO X_OG.
  double graspPositionTolerance = 1e-4;
  double graspOrientationTolerance = 1e-3;
};

/// The first thing wrong with a plan.
struct Violation {
  int move = -1;                    ///< index of the move; -1 after the last move (the goal)
  Segment segment = Segment::None;  ///< the segment, or None for a check of the whole move
  int waypoint = -1;                ///< the waypoint (or, with a step, the one before it), or -1
  std::int64_t step = -1;           ///< index of the checked state along the segment, or -1
  std::string reason;               ///< what is wrong, naming objects, obstacles or links

  /// E.g. "move 3 transfer step 41: held object 'b' collides with static obstacle 'shelf_top'",
  /// "after the last move: object 'a' is at (0.600, 0.100, 0.800) yaw 0.000, its goal is ...".
  std::string message() const;
};

/// The outcome of a replay.
struct ValidationReport {
  std::optional<Violation> violation;  ///< nullopt when the plan is valid
  std::size_t statesChecked = 0;       ///< interpolated states collision-checked
  std::size_t movesChecked = 0;        ///< moves replayed completely

  bool valid() const { return !violation; }
};

/// @brief Replays a plan from the start arrangement without any planner state and reports the first
/// violation (docs/architecture.md, "PlanValidator").
class PlanValidator {
 public:
  /// @param scene the scene of the problems to validate (object types, support regions; its
  ///        static obstacles must be `checker`'s).
  /// @param checker collision checking of the planning group against the scene's static obstacles
  ///        as given (not inflated), with the robot's allowed-collision list.
  /// @param home q_home in the group's joint order (rad).
  /// @param options interpolation step and tolerances of the replay.
  /// @throws Error(InvalidArgument, ...) for a null scene, a home of the wrong size or outside the
  ///         joint limits, a maxJointStep outside [kMinJointStep, kMaxJointStep] or a negative
  ///         tolerance; the errors of world::GraspSet for a type with a bad grasp set.
  PlanValidator(std::shared_ptr<const world::Scene> scene, collision::CollisionChecker checker,
                Eigen::VectorXd home, ValidatorOptions options = {});
  /// The validator of an arm world: its scene, its exact checker (static obstacles as given) and
  /// its home; what every command that replays a plan of a scene builds.
  explicit PlanValidator(const arm::ArmWorld& world, ValidatorOptions options = {});

  const world::Scene& scene() const { return *scene_; }
  const collision::CollisionChecker& checker() const { return checker_; }
  const Eigen::VectorXd& home() const { return home_; }
  const ValidatorOptions& options() const { return options_; }

  /// The most states a plan file's replay may check (the interpolation of all its paths):
  /// about 12 s of checks on a 2-core machine, beyond any plan the planners return (a 46-move
  /// first solution on the 12-object shelf checks 8 x 10^5, a 4-move tabletop plan 2 x 10^4).
  static constexpr double kMaxPlanStates = 1e7;

  /// Replays the plan of a plan file against the problem it solves, with the placements the file
  /// records (no pose pool needed: pose ids are not used).
  /// @throws Error(Mismatch, file.source, ...) if the file is for another problem (its
  ///         fingerprint is not problem.fingerprint()), or a move names an object the problem does
  ///         not have or by another name; Error(Mismatch, problem.source, ...) if the problem's
  ///         scene has other object types than this validator's; Error(Schema, file.source, ...)
  ///         if its paths need more than kMaxPlanStates states checked.
  ValidationReport validate(const world::Problem& problem, const world::PlanFile& file) const;

  /// Replays `plan`, whose pose ids are of `pool`, from instance.start; the goal is
  /// instance.goal. `objectNames` (one per object, or empty) name the objects in messages, which
  /// otherwise say "object 3". A move whose object or pose ids are out of range, or whose pose is
  /// of another type than its object, is a violation.
  /// @throws Error(InvalidArgument, ...) for an instance whose start or goal size differs from
  ///         its object count, a start or goal pose id out of the pool, or objectNames of the
  ///         wrong size; Error(Mismatch, ...) for a pool of a scene with other object types.
  ValidationReport validate(const Instance& instance, const Plan& plan, const world::PosePool& pool,
                            const std::vector<std::string>& objectNames = {}) const;

  /// Replays `plan` for `objects` (types, start and goal placements X_WO, names for messages),
  /// the ends of move i at ends[i].X_WFrom and ends[i].X_WTo (its objectName is not used): the
  /// form both other overloads reduce to. A move whose object is out of range is a violation.
  /// @throws Error(InvalidArgument, ...) if ends.size() != plan.moves.size() or an object's type
  ///         is not in the scene.
  ValidationReport validate(const std::vector<world::ProblemObject>& objects, const Plan& plan,
                            const std::vector<world::PlanFile::MoveRecord>& ends) const;

 private:
  class Replay;

  std::shared_ptr<const world::Scene> scene_;
  collision::CollisionChecker checker_;
  Eigen::VectorXd home_;
  ValidatorOptions options_;
  std::vector<world::GraspSet> graspSets_;        ///< per object type
  std::vector<collision::PreparedShape> shapes_;  ///< per object type: its collision shape
};

}  // namespace rearrange::validate
