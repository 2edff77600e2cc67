#include "rearrange/arm/arm_world.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rearrange/core/error.hpp"
#include "rearrange/robot/robot_setup.hpp"

namespace rearrange::arm {

namespace {

/// `shape` grown by `margin` on every side. A mesh is replaced by its inflated bounding box
/// (meshes cannot be offset; the box encloses the mesh).
geometry::PlacedShape inflate(const geometry::PlacedShape& placed, double margin) {
  geometry::PlacedShape out = placed;
  geometry::Shape& s = out.shape;
  switch (s.kind) {
    case geometry::ShapeKind::Box:
      s.size.array() += 2.0 * margin;
      break;
    case geometry::ShapeKind::Cylinder:
      s.radius += margin;
      s.length += 2.0 * margin;
      break;
    case geometry::ShapeKind::Sphere:
    case geometry::ShapeKind::Capsule:
      s.radius += margin;
      break;
    case geometry::ShapeKind::Mesh: {
      const geometry::Aabb box = geometry::computeAabb(s, Eigen::Isometry3d::Identity());
      out.shape = geometry::Shape::box(box.max - box.min + Eigen::Vector3d::Constant(2.0 * margin));
      out.X_FS = placed.X_FS * Eigen::Translation3d(0.5 * (box.min + box.max));
      break;
    }
  }
  return out;
}

/// Distance from a frame's origin to the farthest point of `shapes` placed in it (bound).
double extent(const std::vector<geometry::PlacedShape>& shapes) {
  double r = 0.0;
  for (const geometry::PlacedShape& s : shapes) {
    const geometry::Aabb box = geometry::computeAabb(s.shape, s.X_FS);
    if (box.empty()) continue;
    r = std::max(r, box.min.cwiseAbs().cwiseMax(box.max.cwiseAbs()).norm());
  }
  return r;
}

}  // namespace

std::shared_ptr<const ArmWorld> ArmWorld::load(const std::string& scenePath,
                                               const ArmWorldOptions& options) {
  if (!(options.margin > 0.0) || !std::isfinite(options.margin))
    throw Error(ErrorKind::InvalidArgument, "options", "the planning margin must be > 0 m");
  if (!(options.resolution > 0.0) || options.resolution > 2.0 * options.margin + 1e-12)
    throw Error(ErrorKind::InvalidArgument, "options",
                "the motion resolution must be in (0, 2 * margin] = (0, " +
                    std::to_string(2.0 * options.margin) + "] m");

  std::shared_ptr<ArmWorld> armWorld(new ArmWorld());
  armWorld->options_ = options;
  armWorld->scene_ = std::make_shared<const world::Scene>(world::Scene::load(scenePath));
  const world::Scene& scene = *armWorld->scene_;
  // The scene's robot.urdf is the URDF (the planning file's own "urdf" is for the file alone);
  // an error in either robot file names the scene that refers to it.
  robot::RobotSetup robotSetup = [&] {
    try {
      return robot::RobotSetup::load(scene.robot);
    } catch (const Error& e) {
      throw Error(e.kind(), scene.source,
                  "its robot (urdf '" + scene.robot.urdf + "', planning '" + scene.robot.planning +
                      "'): " + e.what());
    }
  }();
  robotSetup.applyHomeOf(scene);  // the scene's own key: its errors name the scene
  armWorld->planningFile_ = robotSetup.planningFileOf(scene);
  // Read with the robot: it was read when the first plan was timed, after the work, and its
  // errors named the YAML file alone.
  armWorld->jointLimits_ = robotSetup.jointLimitsOf(scene);
  armWorld->model_ = robotSetup.model;
  armWorld->group_ = robotSetup.group;
  armWorld->home_ = robotSetup.home;

  std::vector<geometry::PlacedShape> exact, inflated;
  for (const world::StaticObstacle& o : scene.obstacles) {
    geometry::PlacedShape placed{o.shape, o.X_WS, o.name};
    inflated.push_back(inflate(placed, options.margin));
    exact.push_back(std::move(placed));
  }
  const collision::AllowedCollisions allowed(robotSetup.allowedCollisions);
  armWorld->exact_.emplace(armWorld->group_, exact, allowed);
  armWorld->planning_.emplace(armWorld->group_, inflated, allowed);
  if (!armWorld->planning_->isValid(armWorld->home_)) {
    std::ostringstream why;
    for (const auto& [a, b] : armWorld->planning_->selfCollisions(armWorld->home_))
      why << " " << a << "/" << b;
    throw Error(ErrorKind::Overlap, scene.source,
                "the home configuration collides with the robot or a static obstacle (within the " +
                    std::to_string(options.margin) + " m planning margin)" +
                    (why.str().empty() ? std::string() : ":" + why.str()));
  }

  for (std::size_t t = 0; t < scene.types.size(); ++t) {
    const world::ObjectType& type = scene.types[t];
    armWorld->graspSets_.emplace_back(type);
    armWorld->resting_.emplace_back(geometry::Shape::cylinder(type.radius + options.margin,
                                                              type.height + 2.0 * options.margin));
    // The arm carries each object as its placement cylinder, which bounds a mesh (the scene
    // checks it): conservative, and its tests are primitive ones, far faster than FCL's mesh
    // tests. The validator replays plans with the exact shape.
    const collision::PreparedShape shape(geometry::Shape::cylinder(type.radius, type.height));
    const Eigen::Isometry3d X_OC(Eigen::Translation3d(0.0, 0.0, 0.5 * type.height));
    std::vector<collision::HeldObject> held;
    for (const world::Grasp& g : armWorld->graspSets_.back().grasps())
      held.push_back(armWorld->planning_->hold(shape, g.X_OG.inverse() * X_OC));
    armWorld->held_.push_back(std::move(held));
  }
  armWorld->computeReach();
  return armWorld;
}

void ArmWorld::computeReach() {
  const robot::PlanningGroup& group = *group_;
  const robot::RobotModel& model = *model_;
  // The held object's farthest point from the tip frame, over every type and grasp.
  double heldExtent = 0.0;
  for (const std::vector<collision::HeldObject>& perType : held_)
    for (const collision::HeldObject& h : perType)
      heldExtent =
          std::max(heldExtent, extent({geometry::PlacedShape{h.shape.shape(), h.X_GO, ""}}));

  reach_ = Eigen::VectorXd::Zero(group.dof());
  for (int i = 0; i < group.dof(); ++i) {
    const robot::Joint& joint = model.joint(group.jointIndices()[static_cast<std::size_t>(i)]);
    for (int link : group.movingLinks()) {
      // Walk up from `link` to joint i, adding the rigid offsets of the joints passed.
      double distance = 0.0;
      bool below = false;
      for (int l = link; l >= 0;) {
        const int j = model.link(l).parentJoint;
        if (j < 0) break;
        if (j == group.jointIndices()[static_cast<std::size_t>(i)]) {
          below = true;
          break;
        }
        const robot::Joint& passed = model.joint(j);
        distance += passed.X_PJ.translation().norm();
        if (passed.type == robot::JointType::Prismatic)
          distance += std::max(std::abs(passed.lower), std::abs(passed.upper));
        l = passed.parentLink;
      }
      if (!below) continue;
      double r = extent(model.link(link).collision);
      if (link == group.tipLink()) r = std::max(r, heldExtent);
      reach_[i] = std::max(reach_[i], distance + r);
    }
    if (joint.type == robot::JointType::Prismatic) reach_[i] = std::max(reach_[i], 1.0);
  }
}

const world::GraspSet& ArmWorld::graspSet(TypeId type) const {
  if (type < 0 || static_cast<std::size_t>(type) >= graspSets_.size())
    throw Error(ErrorKind::InvalidArgument, "type",
                "object type id " + std::to_string(type) + " is out of range");
  return graspSets_[static_cast<std::size_t>(type)];
}

std::size_t ArmWorld::maxGraspCount() const {
  std::size_t n = 1;
  for (const world::GraspSet& g : graspSets_) n = std::max(n, g.size());
  return n;
}

const collision::PreparedShape& ArmWorld::restingShape(TypeId type) const {
  graspSet(type);
  return resting_[static_cast<std::size_t>(type)];
}

Eigen::Isometry3d ArmWorld::restingShapePose(TypeId type, const Eigen::Isometry3d& X_WO) const {
  return X_WO * Eigen::Translation3d(0.0, 0.0, 0.5 * scene_->type(type).height);
}

const collision::HeldObject& ArmWorld::heldObject(TypeId type, GraspId grasp) const {
  const world::GraspSet& set = graspSet(type);
  if (grasp < 0 || static_cast<std::size_t>(grasp) >= set.size())
    throw Error(
        ErrorKind::InvalidArgument, "grasp",
        "grasp " + std::to_string(grasp) + " out of range for object type " + std::to_string(type));
  return held_[static_cast<std::size_t>(type)][static_cast<std::size_t>(grasp)];
}

int ArmWorld::motionSteps(const Eigen::Ref<const Eigen::VectorXd>& qa,
                          const Eigen::Ref<const Eigen::VectorXd>& qb) const {
  const double sweep = (qb - qa).cwiseAbs().dot(reach_);
  return std::max(1, static_cast<int>(std::ceil(sweep / options_.resolution - 1e-9)));
}

namespace {

/// Calls visit(k) for every k in [0, n]: the ends, then the midpoints coarse to fine (each k in
/// (0, n) is an odd multiple of exactly one power of two), so a collision is usually met early.
/// Stops, returning false, at the first visit that does.
template <typename Visit>
bool inBisectionOrder(int n, const Visit& visit) {
  if (!visit(0) || (n > 0 && !visit(n))) return false;
  int step = 1;
  while (2 * step < n) step *= 2;
  for (; step >= 1; step /= 2)
    for (int k = step; k < n; k += 2 * step)
      if (!visit(k)) return false;
  return true;
}

}  // namespace

bool ArmWorld::exactMotionValid(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                                const collision::HeldObject* held, double maxJointStep) const {
  const double span = (qb - qa).cwiseAbs().maxCoeff();
  const int steps = std::max(1, static_cast<int>(std::ceil(span / maxJointStep)));
  for (int k = 0; k <= steps; ++k)
    if (!exact_->isValid(qa + (qb - qa) * (static_cast<double>(k) / steps), held)) return false;
  return true;
}

bool ArmWorld::motionValid(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb) const {
  const collision::CollisionChecker& checker = *planning_;
  if (!checker.isValid(qa) || !checker.isValid(qb)) return false;
  MotionStates states(*this, qa, qb);
  const int n = states.steps();
  thread_local std::vector<geometry::Aabb> from, to, regions;
  thread_local collision::CollisionChecker::Contacts contacts;
  thread_local std::vector<Eigen::VectorXd> batch(kIntervalSteps);
  thread_local std::vector<char> mayCollide(kIntervalSteps);
  // Interval m holds the states (k0, k1]; its ends bound its regions, and only what they show
  // may touch is tested there: its states together through the sphere broad phase, the exact
  // test only where spheres meet. The limits hold between two valid ends.
  const int intervals = (n + kIntervalSteps - 1) / kIntervalSteps;
  return inBisectionOrder(intervals - 1, [&](int m) {
    const int k0 = m * kIntervalSteps, k1 = std::min(k0 + kIntervalSteps, n);
    checker.movingShapeAabbs(states.at(k0), from);
    checker.movingShapeAabbs(states.at(k1), to);
    regions.resize(from.size());
    for (std::size_t i = 0; i < from.size(); ++i)
      regions[i] = intervalRegion(from[i], to[i], k1 - k0, states.stepReach());
    checker.possibleContacts(regions, contacts);
    if (contacts.empty()) return true;
    const auto count = static_cast<std::size_t>(k1 - k0);
    for (std::size_t i = 0; i < count; ++i) batch[i] = states.at(k0 + 1 + static_cast<int>(i));
    checker.sphereMayCollide(batch.data(), count, contacts, mayCollide.data());
    for (std::size_t i = 0; i < count; ++i)
      if (mayCollide[i] && !checker.isValidAmong(batch[i], contacts)) return false;
    return true;
  });
}

void ArmWorld::heldMotionsClear(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                                const std::vector<const collision::HeldObject*>& held,
                                std::vector<char>& clear) const {
  clear.assign(held.size(), 1);
  MotionStates states(*this, qa, qb);
  const int n = states.steps();
  const std::size_t links = planning_->armAabbLinks().size();
  // Body 0 gives the links' boxes, body 1 + h held[h]'s (CollisionChecker::bodyAabbs()).
  std::vector<const collision::HeldObject*> bodies{nullptr};
  bodies.insert(bodies.end(), held.begin(), held.end());
  thread_local std::vector<geometry::Aabb> fromBoxes, toBoxes, linkRegions;
  std::vector<const collision::HeldObject*> near;
  std::vector<std::size_t> nearHeld;
  std::vector<char> collides;
  std::size_t left = held.size();
  planning_->bodyAabbs(states.at(0), bodies, toBoxes);
  for (int k0 = 0; k0 < n && left > 0; k0 += kIntervalSteps) {
    const int k1 = std::min(k0 + kIntervalSteps, n);
    std::swap(fromBoxes, toBoxes);
    planning_->bodyAabbs(states.at(k1), bodies, toBoxes);
    auto region = [&](std::size_t box) {
      return intervalRegion(fromBoxes[box], toBoxes[box], k1 - k0, states.stepReach());
    };
    linkRegions.resize(links);
    for (std::size_t l = 0; l < links; ++l) linkRegions[l] = region(l);
    near.clear();
    nearHeld.clear();
    for (std::size_t h = 0; h < held.size(); ++h)
      if (clear[h] && planning_->heldRegionMayCollide(*held[h], region(links + h), linkRegions)) {
        near.push_back(held[h]);
        nearHeld.push_back(h);
      }
    // State k0 was checked with the interval before, or that interval's region held it clear.
    std::size_t open = near.size();
    for (int k = k0 == 0 ? 0 : k0 + 1; k <= k1 && open > 0; ++k) {
      planning_->heldObjectsCollide(states.at(k), near, collides);
      for (std::size_t i = 0; i < near.size(); ++i)
        if (collides[i]) {
          clear[nearHeld[i]] = 0;
          near[i] = nullptr;
          --open;
          --left;
        }
    }
  }
}

}  // namespace rearrange::arm
