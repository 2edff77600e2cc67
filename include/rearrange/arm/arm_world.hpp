#pragma once
/// @file
/// ArmWorld: the arm's world, the fixed part of an arm environment read from a scene file. The
/// scene (static obstacles, support regions, object types), the robot (URDF model, planning group,
/// home configuration, allowed collisions, from the scene's planning file), two collision checkers
/// and the grasp set of every object type: what the roadmap, the labels, the arm space and the
/// validator all check against. ArmSpace::load (arm/arm_space.hpp) builds a space on it.
///
/// Planning is conservative (docs/architecture.md, "Performance model and caching": the cached data
/// must be trustworthy for the validator's finer replay). Every motion is checked at discrete
/// states whose spacing bounds how far any point of the robot (and of a held object) moves between
/// two checked states: at most `resolution` metres (motionSteps()). The planning checker tests
/// against static obstacles inflated by `margin` >= resolution / 2, and labels test against resting
/// objects inflated by `margin`, so a collision between two checked states is always seen at one of
/// them. The exact checker has the obstacles as the scene gives them (for replays and validation).
///
/// A held object (transfer) is the object's placement cylinder (for a mesh object, a bound of
/// its mesh the scene checks on load; primitive tests are far faster than FCL's mesh ones)
/// attached at X_GO = X_OG^-1; the checker
/// tests it against static obstacles lifted by collision::kHeldObjectLift, and against the
/// inflated obstacles like the arm. At a grasp or place configuration it rests on its support
/// surface, which the inflated support touches: the approach edges are therefore checked while
/// the roadmap is built, holding the object against the exact obstacles (arm/arm_roadmap.hpp),
/// and not again in transfer labels (arm/arm_labels.hpp).
///
/// Frames: W is the robot's root frame (the scene's world frame), O an object frame (origin at the
/// centre of its bottom face), G the gripper's TCP frame (the planning group's tip).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/collision/collision_checker.hpp"
#include "rearrange/collision/placement_set.hpp"
#include "rearrange/collision/prepared_shape.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/geometry/shape.hpp"
#include "rearrange/robot/joint_limits.hpp"
#include "rearrange/robot/planning_group.hpp"
#include "rearrange/robot/robot_model.hpp"
#include "rearrange/world/grasp_set.hpp"
#include "rearrange/world/scene.hpp"

namespace rearrange::arm {

/// How conservatively motions are checked.
struct ArmWorldOptions {
  /// Inflation of static obstacles and resting objects for planning (m).
  double margin = 0.004;
  /// Largest displacement of any robot or held-object point between two checked states (m);
  /// must be in (0, 2 * margin].
  double resolution = 0.008;
};

/// @brief The fixed part of an arm environment read from a scene file: scene, robot, collision
/// checkers and grasp sets.
class ArmWorld {
 public:
  /// Loads the scene at `scenePath`, its planning file (robot::RobotSetup), URDF and joint limits,
  /// and prepares the checkers and grasp sets. The scene's home override, if any, replaces the
  /// planning file's.
  /// @throws Error as world::Scene::load() and robot::RobotSetup::load() do, and those of
  ///         robot::JointLimits::load() as Error(kind, scene) naming `robot.joint_limits`;
  ///         Error(InvalidArgument, "options") for a margin or resolution out of range;
  ///         Error(Schema, scene) for a home of the wrong size or outside the joint limits;
  ///         Error(Overlap, scene) if the home configuration is in collision.
  static std::shared_ptr<const ArmWorld> load(const std::string& scenePath,
                                              const ArmWorldOptions& options = {});

  const ArmWorldOptions& options() const { return options_; }
  const world::Scene& scene() const { return *scene_; }
  const std::shared_ptr<const world::Scene>& scenePtr() const { return scene_; }
  const robot::RobotModel& model() const { return *model_; }
  const robot::PlanningGroup& group() const { return *group_; }
  const std::shared_ptr<const robot::PlanningGroup>& groupPtr() const { return group_; }
  /// The planning description file the robot came from.
  const std::string& planningFile() const { return planningFile_; }
  /// The joints' velocity and acceleration limits (robot::JointLimits::load() of the scene's
  /// robot.joint_limits, else the joint_limits.yaml beside the planning file), for timing.
  const robot::JointLimits& jointLimits() const { return jointLimits_; }
  /// q_home, in group joint order (rad).
  const Eigen::VectorXd& home() const { return home_; }
  /// The checker with the scene's obstacles as given (validation, replays).
  const collision::CollisionChecker& exactChecker() const { return *exact_; }
  /// The checker with obstacles inflated by margin (the roadmap and every planned motion).
  const collision::CollisionChecker& planningChecker() const { return *planning_; }
  /// The grasp set of `type`.
  /// @throws Error(InvalidArgument) for an unknown type.
  const world::GraspSet& graspSet(TypeId type) const;
  std::size_t typeCount() const { return graspSets_.size(); }
  /// The largest grasp set size over the types (transfer label modes per type).
  std::size_t maxGraspCount() const;

  /// The resting object of `type` as labels test it: its placement cylinder inflated by margin
  /// (its frame S centred on the cylinder, restingShapePose()).
  /// @throws Error(InvalidArgument) for an unknown type.
  const collision::PreparedShape& restingShape(TypeId type) const;
  /// X_WS of restingShape(type) for an object of `type` resting at X_WO.
  /// @throws Error(InvalidArgument) for an unknown type.
  Eigen::Isometry3d restingShapePose(TypeId type, const Eigen::Isometry3d& X_WO) const;
  /// The object of `type` held in grasp `grasp` (see the file comment).
  /// @throws Error(InvalidArgument) for an unknown type or grasp.
  const collision::HeldObject& heldObject(TypeId type, GraspId grasp) const;

  /// Number of straight segments the planner checks the joint-space motion qa -> qb in, so that
  /// no point of the robot or of a held object moves more than resolution between two checked
  /// states: ceil(sum_i R_i |qb_i - qa_i| / resolution), at least 1, where R_i bounds the distance
  /// of any such point from joint i's axis (jointReach()).
  int motionSteps(const Eigen::Ref<const Eigen::VectorXd>& qa,
                  const Eigen::Ref<const Eigen::VectorXd>& qb) const;
  /// R_i of motionSteps(), per group joint (m).
  const Eigen::VectorXd& jointReach() const { return reach_; }
  /// Motions are culled in intervals of this many checked steps: over an interval every point
  /// stays in the union of its boxes at both ends grown by half the interval's largest
  /// displacement, and only the intervals where that region meets something have their states
  /// checked (heldMotionsClear(), the labels).
  static constexpr int kIntervalSteps = 8;
  /// The region over an interval of `steps` checked steps, each moving no point more than
  /// `step`, of what the boxes `atStart` and `atEnd` hold at the interval's ends: their union
  /// grown by half the interval's largest displacement.
  static geometry::Aabb intervalRegion(const geometry::Aabb& atStart, const geometry::Aabb& atEnd,
                                       int steps, double step) {
    geometry::Aabb region = atStart;
    region.extend(atEnd);
    return region.inflated(0.5 * steps * step);
  }

  /// The checked states of the straight joint-space motion qa -> qb: steps() = motionSteps()
  /// segments, state k at k / steps() of the way (at(k), ends included), and stepReach(), the
  /// most any point of the arm or a held object moves in one step (jointReach()), which the
  /// interval regions grow by. at() fills one buffer: its reference holds until the next call.
  class MotionStates {
   public:
    MotionStates(const ArmWorld& world, const Eigen::VectorXd& qa, const Eigen::VectorXd& qb)
        : qa_(qa),
          qb_(qb),
          q_(qa.size()),
          steps_(world.motionSteps(qa, qb)),
          stepReach_((qb - qa).cwiseAbs().dot(world.jointReach()) / steps_) {}
    int steps() const { return steps_; }
    double stepReach() const { return stepReach_; }
    const Eigen::VectorXd& at(int k) {
      q_ = qa_ + (qb_ - qa_) * (static_cast<double>(k) / steps_);
      return q_;
    }

   private:
    const Eigen::VectorXd& qa_;
    const Eigen::VectorXd& qb_;
    Eigen::VectorXd q_;
    int steps_;
    double stepReach_;
  };

  /// True iff every checked state of qa -> qb (motionSteps() segments, ends included) is valid
  /// for the planning checker (limits, self-collision, inflated obstacles). The intervals
  /// (kIntervalSteps) are visited in bisection order, so a collision is usually found early, and
  /// in each only the shape pairs and obstacles its regions bring together are tested.
  bool motionValid(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb) const;
  /// True iff every state of the straight motion qa -> qb at most `maxJointStep` apart in every
  /// joint (ends included) is valid for the exact checker with `held` (may be null) attached: the
  /// plan validator's test, for motions made outside the roadmap, whose planning check does not
  /// bound how far two moving links approach each other between checked states.
  bool exactMotionValid(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                        const collision::HeldObject* held,
                        double maxJointStep = kExactJointStep) const;
  /// The plan validator's default joint step (rad): no point of the SDA10F arm, a held object
  /// included, moves more than about 1.5 mm between two checked states.
  static constexpr double kExactJointStep = 0.001;
  /// For each held object of `held`, whether at every checked state of qa -> qb (motionSteps()
  /// segments, ends included) it is clear of the inflated obstacles and of the robot's
  /// non-gripper links: clear[i] for held[i]. One forward kinematics per state serves them all;
  /// only the intervals (kIntervalSteps) where a held object's region meets one of those have
  /// their states checked, stopping once every one is blocked. The group's links are not tested
  /// (for a roadmap edge their motion is valid already).
  void heldMotionsClear(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                        const std::vector<const collision::HeldObject*>& held,
                        std::vector<char>& clear) const;

 private:
  ArmWorld() = default;
  void computeReach();

  ArmWorldOptions options_;
  std::shared_ptr<const world::Scene> scene_;
  std::shared_ptr<const robot::RobotModel> model_;
  std::shared_ptr<const robot::PlanningGroup> group_;
  std::string planningFile_;
  robot::JointLimits jointLimits_;
  Eigen::VectorXd home_;
  std::optional<collision::CollisionChecker> exact_;
  std::optional<collision::CollisionChecker> planning_;
  std::vector<world::GraspSet> graspSets_;
  std::vector<collision::PreparedShape> resting_;
  std::vector<std::vector<collision::HeldObject>> held_;
  Eigen::VectorXd reach_;
};

}  // namespace rearrange::arm
