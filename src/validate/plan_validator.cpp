#include "rearrange/validate/plan_validator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "rearrange/collision/placement_set.hpp"
#include "rearrange/core/decimal.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/geometry/shape_collision.hpp"
#include "rearrange/robot/inverse_kinematics.hpp"
#include "rearrange/validate/object_motion.hpp"

namespace rearrange::validate {

namespace {

using collision::HeldObject;
using collision::PlacementSet;
using robot::GroupConfiguration;
using world::PlanFile;
using world::PosePool;
using world::ProblemObject;

std::string fixed(double value, int digits = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

/// "(0.600, 0.100, 0.800) yaw 0.000".
std::string describe(const Eigen::Isometry3d& X_WO) {
  const Eigen::Vector3d p = X_WO.translation();
  return "(" + fixed(p.x()) + ", " + fixed(p.y()) + ", " + fixed(p.z()) + ") yaw " +
         fixed(world::placementYaw(X_WO));
}

/// True iff two placements are the same pose by the pose pool's match tolerances; the yaw of an
/// axisymmetric object does not matter.
bool samePlacement(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, bool axisymmetric) {
  if ((a.translation() - b.translation()).norm() > PosePool::kPositionMatchTolerance) return false;
  if (axisymmetric) return true;
  const double dyaw = std::remainder(world::placementYaw(a) - world::placementYaw(b), 2.0 * M_PI);
  return std::abs(dyaw) <= PosePool::kYawMatchTolerance;
}

const JointPath& segmentPath(const Move& move, Segment s) {
  return s == Segment::TransitIn  ? move.transitIn
         : s == Segment::Transfer ? move.transfer
                                  : move.transitOut;
}

Violation violation(int move, Segment segment, int waypoint, std::int64_t step,
                    std::string reason) {
  Violation v;
  v.move = move;
  v.segment = segment;
  v.waypoint = waypoint;
  v.step = step;
  v.reason = std::move(reason);
  return v;
}

/// Throws Mismatch unless `other` has the object types of `scene` (same names, same order).
void checkSameTypes(const world::Scene& scene, const world::Scene& other,
                    const std::string& source) {
  if (&scene == &other) return;
  bool same = scene.types.size() == other.types.size();
  for (std::size_t t = 0; same && t < scene.types.size(); ++t)
    same = scene.types[t].name == other.types[t].name;
  if (!same)
    throw Error(ErrorKind::Mismatch, source,
                "its scene '" + other.name +
                    "' has other object types than the validator's scene '" + scene.name + "'");
}

}  // namespace

const char* toString(Segment segment) {
  switch (segment) {
    case Segment::TransitIn:
      return "transit_in";
    case Segment::Transfer:
      return "transfer";
    case Segment::TransitOut:
      return "transit_out";
    case Segment::None:
      break;
  }
  return "";
}

std::string Violation::message() const {
  std::string where =
      move < 0 ? std::string("after the last move") : "move " + std::to_string(move);
  if (segment != Segment::None) where += std::string(" ") + toString(segment);
  if (step >= 0)
    where += " step " + std::to_string(step);
  else if (waypoint >= 0)
    where += " waypoint " + std::to_string(waypoint);
  return where + ": " + reason;
}

/// One replay: the current placement of every object, and the checks of one move after another.
class PlanValidator::Replay {
 public:
  Replay(const PlanValidator& validator, const std::vector<ProblemObject>& objects,
         ValidationReport& report)
      : v_(validator), group_(validator.checker_.group()), objects_(objects), report_(report) {
    for (const ProblemObject& o : objects_) {
      if (o.type < 0 || static_cast<std::size_t>(o.type) >= v_.scene_->types.size())
        throw Error(ErrorKind::InvalidArgument, "objects",
                    "object '" + o.name + "' has type " + std::to_string(o.type) +
                        ", the scene has " + std::to_string(v_.scene_->types.size()) + " types");
      current_.push_back(o.start);
    }
  }

  /// Replays the first `count` moves; with `checkGoal`, then compares the arrangement to the goal.
  std::optional<Violation> run(const Plan& plan, const std::vector<PlanFile::MoveRecord>& ends,
                               std::size_t count, bool checkGoal) {
    for (std::size_t i = 0; i < count; ++i) {
      // A transit-in starts where the arm is: home, or the previous transit-out's end.
      const Eigen::VectorXd& arm = i == 0 ? v_.home_ : plan.moves[i - 1].transitOut.back();
      if (auto bad = replayMove(static_cast<int>(i), plan.moves[i], ends[i], arm,
                                i + 1 == plan.moves.size()))
        return bad;
      ++report_.movesChecked;
    }
    if (!checkGoal) return std::nullopt;
    for (std::size_t o = 0; o < objects_.size(); ++o)
      if (!samePlacement(current_[o], objects_[o].goal, typeOf(o).axisymmetric))
        return violation(-1, Segment::None, -1, -1,
                         "object '" + objects_[o].name + "' is at " + describe(current_[o]) +
                             ", its goal is " + describe(objects_[o].goal));
    return std::nullopt;
  }

 private:
  const world::ObjectType& typeOf(std::size_t object) const {
    return v_.scene_->types[objects_[object].type];
  }

  /// Move m, the arm at `arm` before it; the `last` move's transit-out must end at home.
  std::optional<Violation> replayMove(int m, const Move& move, const PlanFile::MoveRecord& ends,
                                      const Eigen::VectorXd& arm, bool last) {
    const auto bad = [&](std::string reason) {
      return violation(m, Segment::None, -1, -1, std::move(reason));
    };
    if (move.object < 0 || static_cast<std::size_t>(move.object) >= objects_.size())
      return bad("object " + std::to_string(move.object) + " is not in the problem (" +
                 std::to_string(objects_.size()) + " objects)");
    const auto o = static_cast<std::size_t>(move.object);
    const std::string& name = objects_[o].name;
    const world::ObjectType& type = typeOf(o);
    const world::Scene& scene = *v_.scene_;

    // The object must be where the move picks it up.
    if (!samePlacement(current_[o], ends.X_WFrom, type.axisymmetric))
      return bad("object '" + name + "' rests at " + describe(current_[o]) +
                 ", but the move picks it up at " + describe(ends.X_WFrom));

    // The grasp, and the place.
    const world::GraspSet& grasps = v_.graspSets_[objects_[o].type];
    for (GraspId g : {move.grasp, move.placeGrasp})
      if (g < 0 || static_cast<std::size_t>(g) >= grasps.size())
        return bad("grasp " + std::to_string(g) + " is not a grasp of type '" + type.name +
                   "' (it has " + std::to_string(grasps.size()) + ")");
    // A regrasp holds the object in the same space only within a class of a symmetric type.
    if (grasps.graspClass(move.grasp) != grasps.graspClass(move.placeGrasp))
      return bad("object '" + name + "' is picked with grasp " + std::to_string(move.grasp) +
                 " and placed with grasp " + std::to_string(move.placeGrasp) +
                 (type.axisymmetric ? ", of another grasp class"
                                    : "; type '" + type.name + "' is not axisymmetric"));
    const int fromRegion = scene.supportRegionOf(objects_[o].type, ends.X_WFrom);
    const int toRegion = scene.supportRegionOf(objects_[o].type, ends.X_WTo);
    if (toRegion < 0)
      return bad("object '" + name + "' is placed at " + describe(ends.X_WTo) +
                 ", on no support surface");
    for (const auto& [region, g] :
         {std::pair{fromRegion, move.grasp}, {toRegion, move.placeGrasp}}) {
      if (region < 0)
        continue;  // the start rests on a surface (the problem is validated); a place too
      const std::vector<GraspId> allowed = grasps.allowedOn(scene.regions[region]);
      if (!std::binary_search(allowed.begin(), allowed.end(), g))
        return bad("grasp " + std::to_string(g) + " of object '" + name + "' is not allowed on '" +
                   scene.regions[region].name + "' (no overhand grasps there)");
    }
    const int hit = scene.obstacleHit(objects_[o].type, ends.X_WTo);
    if (hit >= 0)
      return bad("object '" + name + "' placed at " + describe(ends.X_WTo) +
                 " touches static obstacle '" + scene.obstacles[hit].name + "'");
    for (std::size_t other = 0; other < objects_.size(); ++other)
      if (other != o &&
          scene.objectsOverlap(objects_[o].type, ends.X_WTo, objects_[other].type, current_[other]))
        return bad("object '" + name + "' placed at " + describe(ends.X_WTo) +
                   " overlaps object '" + objects_[other].name + "' at " +
                   describe(current_[other]));

    // Waypoints, joins, grasp configurations.
    for (Segment s : {Segment::TransitIn, Segment::Transfer, Segment::TransitOut})
      if (auto wrong = checkWaypoints(m, s, segmentPath(move, s))) return wrong;
    if (auto gap = checkJoin(m, Segment::TransitIn, 0, arm, move.transitIn.front(), "starts",
                             m == 0 ? "home" : "the end of the previous transit_out"))
      return gap;
    if (auto gap = checkJoin(m, Segment::Transfer, 0, move.transitIn.back(), move.transfer.front(),
                             "starts", "the end of transit_in"))
      return gap;
    if (auto gap = checkJoin(m, Segment::TransitOut, 0, move.transfer.back(),
                             move.transitOut.front(), "starts", "the end of the transfer"))
      return gap;
    if (last)
      if (auto gap =
              checkJoin(m, Segment::TransitOut, static_cast<int>(move.transitOut.size()) - 1,
                        move.transitOut.back(), v_.home_, "ends", "home"))
        return gap;
    const world::Grasp& grasp = grasps.grasp(move.grasp);
    const world::Grasp& placeGrasp = grasps.grasp(move.placeGrasp);
    if (auto wrong = checkGrasp(m, 0, move.transfer.front(), graspTcpPose(ends.X_WFrom, grasp), name,
                                move.grasp, "pick"))
      return wrong;
    if (auto wrong = checkGrasp(m, static_cast<int>(move.transfer.size()) - 1, move.transfer.back(),
                                graspTcpPose(ends.X_WTo, placeGrasp), name, move.placeGrasp,
                                "place"))
      return wrong;

    // Every interpolated state of the three segments.
    if (auto hitIn =
            checkStates(m, Segment::TransitIn, move.transitIn, nullptr, "", restingSet(kInvalidId)))
      return hitIn;
    // Tested against every non-gripper shape: the validator leaves nothing out on a bound.
    const HeldObject held{v_.shapes_[objects_[o].type], gripperToObject(grasp) * type.X_OS,
                          nullptr};
    if (auto hitTransfer =
            checkStates(m, Segment::Transfer, move.transfer, &held, name, restingSet(move.object)))
      return hitTransfer;
    // Held in `grasp`, the object lands turned about its axis by a regrasp.
    current_[o] = placedObjectPose(ends.X_WTo, grasp, placeGrasp);
    return checkStates(m, Segment::TransitOut, move.transitOut, nullptr, "",
                       restingSet(kInvalidId));
  }

  /// Non-empty, the group's dimension, finite, within the joint limits.
  std::optional<Violation> checkWaypoints(int m, Segment s, const JointPath& path) const {
    if (path.empty()) return violation(m, s, -1, -1, "the segment has no waypoint");
    for (std::size_t w = 0; w < path.size(); ++w) {
      const Eigen::VectorXd& q = path[w];
      const int at = static_cast<int>(w);
      if (q.size() != group_.dof())
        return violation(m, s, at, -1,
                         "the waypoint has " + std::to_string(q.size()) +
                             " values, the planning group has " + std::to_string(group_.dof()) +
                             " joints");
      for (int j = 0; j < group_.dof(); ++j) {
        const std::string& joint = group_.jointNames()[static_cast<std::size_t>(j)];
        if (!std::isfinite(q[j]))
          return violation(m, s, at, -1, "joint '" + joint + "' is not a finite number");
        if (q[j] < group_.lower()[j] || q[j] > group_.upper()[j])
          return violation(m, s, at, -1,
                           "joint '" + joint + "' is " + fixed(q[j], 4) +
                               " rad, outside its limits [" + fixed(group_.lower()[j], 4) + ", " +
                               fixed(group_.upper()[j], 4) + "]");
      }
    }
    return std::nullopt;
  }

  /// `actual` (waypoint `waypoint` of segment s) must equal `expected` within the join tolerance.
  std::optional<Violation> checkJoin(int m, Segment s, int waypoint,
                                     const Eigen::VectorXd& expected, const Eigen::VectorXd& actual,
                                     const char* verb, const char* what) const {
    Eigen::Index worst = 0;
    const double gap = (actual - expected).cwiseAbs().maxCoeff(&worst);
    if (gap <= v_.options_.joinTolerance) return std::nullopt;
    return violation(m, s, waypoint, -1,
                     std::string("the segment ") + verb + " " + fixed(gap, 6) + " rad (joint '" +
                         group_.jointNames()[static_cast<std::size_t>(worst)] + "') away from " +
                         what);
  }

  /// FK of q must put the TCP at X_WG.
  std::optional<Violation> checkGrasp(int m, int waypoint, const Eigen::VectorXd& q,
                                      const Eigen::Isometry3d& X_WG, const std::string& name,
                                      GraspId grasp, const char* end) const {
    const robot::PoseError e = robot::poseError(group_.tipPose(q), X_WG);
    if (e.position <= v_.options_.graspPositionTolerance &&
        e.orientation <= v_.options_.graspOrientationTolerance)
      return std::nullopt;
    return violation(m, Segment::Transfer, waypoint, -1,
                     std::string("the ") + end + " configuration puts the TCP " +
                         fixed(e.position, 4) + " m and " + fixed(e.orientation, 4) +
                         " rad away from grasp " + std::to_string(grasp) + " of object '" + name +
                         "' at its " + end + " pose");
  }

  /// The resting objects (all at their current poses but `held`), and their object ids.
  std::pair<PlacementSet, std::vector<std::size_t>> restingSet(ObjectId held) const {
    std::vector<PlacementSet::Placement> placements;
    std::vector<std::size_t> ids;
    for (std::size_t o = 0; o < objects_.size(); ++o) {
      if (static_cast<ObjectId>(o) == held) continue;
      placements.push_back({v_.shapes_[objects_[o].type], current_[o] * typeOf(o).X_OS});
      ids.push_back(o);
    }
    return {PlacementSet(std::move(placements)), std::move(ids)};
  }

  /// Every state of `path` at most maxJointStep apart per joint, ends included.
  std::optional<Violation> checkStates(
      int m, Segment s, const JointPath& path, const HeldObject* held, const std::string& heldName,
      const std::pair<PlacementSet, std::vector<std::size_t>>& resting) {
    std::int64_t step = 0;
    GroupConfiguration q;
    for (std::size_t w = 0; w < path.size(); ++w) {
      const bool last = w + 1 == path.size();
      const Eigen::VectorXd delta =
          last ? Eigen::VectorXd::Zero(path[w].size()) : Eigen::VectorXd(path[w + 1] - path[w]);
      // The count in floating point first: waypoints within the joint limits and a step of at
      // least kMinJointStep keep it far below 2^53, and nothing is converted that could overflow.
      const double states =
          last ? 1.0 : std::ceil(delta.cwiseAbs().maxCoeff() / v_.options_.maxJointStep);
      if (!(states < 9e15))
        return violation(m, s, static_cast<int>(w), step,
                         "the segment to the next waypoint is too long to interpolate");
      const auto n = std::max<std::int64_t>(1, static_cast<std::int64_t>(states));
      for (std::int64_t j = 0; j < n; ++j, ++step) {
        // Clamping only removes rounding: states between waypoints within the limits are within
        // them.
        q = group_.clamp(path[w] + delta * (static_cast<double>(j) / n));
        ++report_.statesChecked;
        std::string reason = collisionAt(q, held, heldName, resting);
        if (!reason.empty()) return violation(m, s, static_cast<int>(w), step, std::move(reason));
      }
    }
    return std::nullopt;
  }

  /// "" if q is free, else what collides.
  std::string collisionAt(const GroupConfiguration& q, const HeldObject* held,
                          const std::string& heldName,
                          const std::pair<PlacementSet, std::vector<std::size_t>>& resting) {
    const collision::CollisionChecker& checker = v_.checker_;
    if (!checker.isValid(q, held)) return diagnoseStatic(q, held, heldName);
    checker.collidingPlacements(q, resting.first, hits_, held);
    if (hits_.empty()) return "";
    const std::size_t other = resting.second[static_cast<std::size_t>(hits_.front())];
    const PlacementSet::Placement& p =
        resting.first.placement(static_cast<std::size_t>(hits_.front()));
    const std::string what =
        "object '" + objects_[other].name + "' at " + describe(current_[other]);
    if (held && !checker.collidesWithObject(q, p.shape, p.X_WO))
      return "held object '" + heldName + "' collides with " + what;
    return armPart(q, p.shape.shape(), p.X_WO) + " collides with " + what;
  }

  /// Why checker.isValid(q, held) failed: self-collision, a static obstacle, or the held object
  /// against the robot.
  std::string diagnoseStatic(const GroupConfiguration& q, const HeldObject* held,
                             const std::string& heldName) const {
    const collision::CollisionChecker& checker = v_.checker_;
    const auto self = checker.selfCollisions(q);
    if (!self.empty())
      return "self-collision between links '" + self.front().first + "' and '" +
             self.front().second + "'";
    const std::vector<geometry::PlacedShape>& obstacles = checker.obstacles();
    if (checker.collidesWithObstacles(q)) {
      for (const geometry::PlacedShape& o : obstacles) {
        const collision::CollisionChecker single(checker.groupPtr(), {o},
                                                 checker.allowedCollisions());
        if (single.collidesWithObstacles(q))
          return armPart(q, o.shape, o.X_FS) + " collides with static obstacle '" + o.name + "'";
      }
      return "the arm collides with a static obstacle";
    }
    if (held) {
      const collision::CollisionChecker robotOnly(checker.groupPtr(), {},
                                                  checker.allowedCollisions());
      if (robotOnly.collidesWithObstacles(q, held))
        return "held object '" + heldName + "' collides with the robot";
      for (const geometry::PlacedShape& o : obstacles) {
        const collision::CollisionChecker single(checker.groupPtr(), {o},
                                                 checker.allowedCollisions());
        if (single.collidesWithObstacles(q, held))
          return "held object '" + heldName + "' collides with static obstacle '" + o.name + "'";
      }
    }
    return "the configuration is not valid";
  }

  /// "link 'name'" for the first moving link whose shapes intersect `shape` at X_WS, or "the arm".
  std::string armPart(const GroupConfiguration& q, const geometry::Shape& shape,
                      const Eigen::Isometry3d& X_WS) const {
    const robot::RobotModel& model = group_.model();
    const std::vector<Eigen::Isometry3d> X_WL =
        model.forwardKinematics(group_.fullConfiguration(q));
    for (int link : group_.movingLinks())
      for (const geometry::PlacedShape& s : model.link(link).collision)
        if (geometry::shapesCollide(s.shape, X_WL[static_cast<std::size_t>(link)] * s.X_FS, shape,
                                    X_WS))
          return "link '" + model.link(link).name + "'";
    return "the arm";
  }

  const PlanValidator& v_;
  const robot::PlanningGroup& group_;
  const std::vector<ProblemObject>& objects_;
  ValidationReport& report_;
  std::vector<Eigen::Isometry3d> current_;
  std::vector<int> hits_;
};

PlanValidator::PlanValidator(std::shared_ptr<const world::Scene> scene,
                             collision::CollisionChecker checker, Eigen::VectorXd home,
                             ValidatorOptions options)
    : scene_(std::move(scene)),
      checker_(std::move(checker)),
      home_(std::move(home)),
      options_(options) {
  if (!scene_) throw Error(ErrorKind::InvalidArgument, "scene", "the plan validator needs a scene");
  const robot::PlanningGroup& group = checker_.group();
  if (home_.size() != group.dof() || !group.withinLimits(home_))
    throw Error(ErrorKind::InvalidArgument, "home",
                "the home configuration must have " + std::to_string(group.dof()) +
                    " finite values within the joint limits");
  if (!(options_.maxJointStep >= ValidatorOptions::kMinJointStep &&
        options_.maxJointStep <= ValidatorOptions::kMaxJointStep))
    throw Error(ErrorKind::InvalidArgument, "maxJointStep",
                "the largest joint step must be in [" +
                    std::to_string(ValidatorOptions::kMinJointStep) + ", " +
                    std::to_string(ValidatorOptions::kMaxJointStep) + "] rad");
  for (double t : {options_.joinTolerance, options_.graspPositionTolerance,
                   options_.graspOrientationTolerance})
    if (!(t >= 0.0)) throw Error(ErrorKind::InvalidArgument, "options", "tolerances must be >= 0");
  for (const world::ObjectType& type : scene_->types) {
    graspSets_.emplace_back(type);
    shapes_.emplace_back(type.shape);
  }
}

PlanValidator::PlanValidator(const arm::ArmWorld& world, ValidatorOptions options)
    : PlanValidator(world.scenePtr(), world.exactChecker(), world.home(), options) {}

ValidationReport PlanValidator::validate(const std::vector<ProblemObject>& objects,
                                         const Plan& plan,
                                         const std::vector<PlanFile::MoveRecord>& ends) const {
  if (ends.size() != plan.moves.size())
    throw Error(ErrorKind::InvalidArgument, "plan",
                std::to_string(plan.moves.size()) + " moves but " + std::to_string(ends.size()) +
                    " move ends");
  ValidationReport report;
  Replay replay(*this, objects, report);
  report.violation = replay.run(plan, ends, plan.moves.size(), true);
  return report;
}

namespace {

/// The states a replay checks along `plan` at `step` (rad) between waypoints: an upper bound
/// (edges of unequal sizes or not finite, which the replay reports, count nothing).
double statesToCheck(const Plan& plan, double step) {
  double states = 0.0;
  for (const Move& move : plan.moves)
    for (const JointPath* path : {&move.transitIn, &move.transfer, &move.transitOut})
      for (std::size_t i = 1; i < path->size(); ++i) {
        const Eigen::VectorXd& a = (*path)[i - 1];
        const Eigen::VectorXd& b = (*path)[i];
        if (a.size() == 0 || a.size() != b.size()) continue;
        const double largest = (b - a).cwiseAbs().maxCoeff();
        if (std::isfinite(largest)) states += std::ceil(largest / step) + 1.0;
      }
  return states;
}

}  // namespace

ValidationReport PlanValidator::validate(const world::Problem& problem,
                                         const PlanFile& file) const {
  // Bounded before the replay: a 418 KB file of a wrist turned back and forth 10 000 times took
  // 46 s, and one at the input bound would take hours.
  const double states = statesToCheck(file.plan, options_.maxJointStep);
  if (states > kMaxPlanStates)
    throw Error(ErrorKind::Schema, file.source,
                "its paths need " + decimalText(std::floor(states)) +
                    " states checked at the step of " + decimalText(options_.maxJointStep) +
                    " rad, more than the " +
                    std::to_string(static_cast<std::uint64_t>(kMaxPlanStates)) +
                    " a plan file may need");
  world::checkPlanFingerprint(file, problem);
  if (problem.scene)
    checkSameTypes(*scene_, *problem.scene, problem.source.empty() ? "problem" : problem.source);
  for (std::size_t i = 0; i < file.plan.moves.size(); ++i) {
    const ObjectId o = file.plan.moves[i].object;
    const std::string where = "moves[" + std::to_string(i) + "]";
    if (o < 0 || static_cast<std::size_t>(o) >= problem.objects.size())
      throw Error(ErrorKind::Mismatch, file.source,
                  where + ": object " + std::to_string(o) + " is not in the problem");
    if (i < file.records.size() &&
        file.records[i].objectName != problem.objects[static_cast<std::size_t>(o)].name)
      throw Error(ErrorKind::Mismatch, file.source,
                  where + ": object " + std::to_string(o) + " is '" +
                      problem.objects[static_cast<std::size_t>(o)].name + "' in the problem, '" +
                      file.records[i].objectName + "' in the plan");
  }
  return validate(problem.objects, file.plan, file.records);
}

ValidationReport PlanValidator::validate(const Instance& instance, const Plan& plan,
                                         const PosePool& pool,
                                         const std::vector<std::string>& objectNames) const {
  const std::size_t k = instance.objectCount();
  if (instance.start.size() != k || instance.goal.size() != k)
    throw Error(ErrorKind::InvalidArgument, "instance",
                "the start and goal must have one pose per object");
  if (!objectNames.empty() && objectNames.size() != k)
    throw Error(ErrorKind::InvalidArgument, "objectNames", "one name per object, or none");
  checkSameTypes(*scene_, pool.scene(), "pose pool");
  std::vector<ProblemObject> objects(k);
  for (std::size_t i = 0; i < k; ++i) {
    const auto o = static_cast<ObjectId>(i);
    for (PoseId p : {instance.start[o], instance.goal[o]})
      if (p < 0 || static_cast<std::size_t>(p) >= pool.size())
        throw Error(ErrorKind::InvalidArgument, "instance",
                    "object " + std::to_string(i) + " has pose " + std::to_string(p) +
                        ", not in the pose pool");
    objects[i].name = objectNames.empty() ? "object " + std::to_string(i) : objectNames[i];
    objects[i].type = instance.objectTypes[i];
    objects[i].start = pool.X_WO(instance.start[o]);
    objects[i].goal = pool.X_WO(instance.goal[o]);
  }

  // Resolve the moves' pose ids. The first move that cannot be resolved is a violation, reported
  // once the moves before it have been replayed without one.
  std::vector<PlanFile::MoveRecord> ends(plan.moves.size());
  std::size_t resolved = 0;
  bool badObject = false;
  std::optional<Violation> unresolved;
  for (; resolved < plan.moves.size() && !badObject && !unresolved; ++resolved) {
    const Move& m = plan.moves[resolved];
    if (m.object < 0 || static_cast<std::size_t>(m.object) >= k) {
      badObject = true;  // the replay reports it
      break;
    }
    const ProblemObject& object = objects[static_cast<std::size_t>(m.object)];
    for (PoseId p : {m.from, m.to}) {
      if (p < 0 || static_cast<std::size_t>(p) >= pool.size())
        unresolved = violation(static_cast<int>(resolved), Segment::None, -1, -1,
                               "pose " + std::to_string(p) + " is not in the pose pool (" +
                                   std::to_string(pool.size()) + " poses)");
      else if (pool.type(p) != object.type)
        unresolved =
            violation(static_cast<int>(resolved), Segment::None, -1, -1,
                      "pose " + std::to_string(p) + " is a pose of type '" +
                          pool.scene().type(pool.type(p)).name + "', object '" + object.name +
                          "' is a '" + pool.scene().type(object.type).name + "'");
      if (unresolved) break;
    }
    if (unresolved) break;
    ends[resolved].X_WFrom = pool.X_WO(m.from);
    ends[resolved].X_WTo = pool.X_WO(m.to);
  }

  ValidationReport report;
  Replay replay(*this, objects, report);
  if (badObject)
    report.violation = replay.run(plan, ends, resolved + 1, false);
  else if (unresolved)
    report.violation = replay.run(plan, ends, resolved, false).value_or(*unresolved);
  else
    report.violation = replay.run(plan, ends, plan.moves.size(), true);
  return report;
}

}  // namespace rearrange::validate
