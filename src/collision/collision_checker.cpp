#include "rearrange/collision/collision_checker.hpp"

#include <algorithm>
#include <atomic>

#include "aabb_tree.hpp"
#include "placement_set_impl.hpp"
#include "sphere_broad_phase.hpp"
#include "rearrange/core/error.hpp"

namespace rearrange::collision {

namespace {

/// One collision shape of a robot link.
struct RobotShape {
  int link = -1;
  int slot = -1;  ///< index into PlanningGroup::movingLinks(); -1 for a static link
  PreparedShape shape;
  Eigen::Isometry3d X_LS;                                  ///< shape in its link frame
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  ///< static shapes: world pose
  geometry::Aabb aabb;                                     ///< static shapes: world AABB
  bool gripper = false;                                    ///< rigidly attached to the tip
  int aabbEntry = -1;                                      ///< moving shapes: index in armAabbLinks
};

}  // namespace

struct CollisionChecker::Impl {
  std::shared_ptr<const robot::PlanningGroup> group;
  std::vector<geometry::PlacedShape> obstacles;
  std::vector<PreparedShape> obstacleShapes;
  std::vector<geometry::Aabb> obstacleAabbs;
  AabbTree obstacleTree;
  AllowedCollisions allowed;
  /// Robot shapes, the moving ones first (indices [0, movingCount)).
  std::vector<RobotShape> shapes;
  int movingCount = 0;
  /// Pairs of shapes tested for self-collision, grouped by link pair.
  std::vector<std::pair<int, int>> selfPairs;
  /// Link pairs (indices) of one rigid body that are apart (rigidBodies()): never checked.
  std::vector<std::pair<int, int>> apartPairs;
  /// Shapes a held object is tested against (every non-gripper shape).
  std::vector<int> heldTargets;
  std::vector<int> gripperLinks;
  std::vector<int> aabbLinks;
  int tipSlot = -1;
  /// The gripper's last joint (-1 if it does not turn on a moving link) and the tip in that
  /// joint's frame at angle 0: what hold() needs for the held object's turn about its axis.
  int wristJoint = -1;
  Eigen::Isometry3d X_JT = Eigen::Isometry3d::Identity();
  /// The broad phase on the moving shapes' covering spheres.
  SphereBroadPhase spheres;
  Contacts everything;  ///< every self pair, every moving shape against the obstacles
  /// Tells the checkers apart in the per-thread placed state (a freed Impl's address may be
  /// reused, its id is not).
  std::uint64_t id = nextId();

  static std::uint64_t nextId() {
    static std::atomic<std::uint64_t> next{1};
    return next++;
  }
};

namespace {

/// A held object where the tip puts it: its pose X_WO and world AABB.
struct HeldPlacement {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  geometry::Aabb aabb;
};

/// Per-thread scratch space of one query.
struct Scratch {
  std::vector<Eigen::Isometry3d> linkPoses;
  std::vector<Eigen::Isometry3d> shapePoses;  ///< moving shapes
  std::vector<geometry::Aabb> shapeAabbs;     ///< moving shapes
  HeldPlacement held;                         ///< the held object given to place()
  std::vector<char> marks;
  /// The checker (Impl::id) and configuration the link and shape poses are for: asking twice for
  /// one state (its boxes, then its narrow phase) costs one forward kinematics.
  std::uint64_t placedFor = 0;
  std::vector<double> placedAt;
};

using Impl = CollisionChecker::Impl;

void checkSize(const Impl& impl, const GroupConfiguration& q) {
  if (q.size() != impl.group->dof())
    throw Error(ErrorKind::InvalidArgument, "q",
                "has " + std::to_string(q.size()) + " values, the planning group has " +
                    std::to_string(impl.group->dof()));
}

/// `held` carried by the tip at the placed state `s`.
HeldPlacement placeHeld(const Impl& impl, const Scratch& s, const HeldObject& held) {
  HeldPlacement out;
  out.X_WO = s.linkPoses[impl.tipSlot] * held.X_GO;
  out.aabb = held.shape.worldAabb(out.X_WO);
  return out;
}

/// Poses and AABBs of the moving shapes (and the held object) at q.
Scratch& place(const Impl& impl, const GroupConfiguration& q, const HeldObject* held) {
  checkSize(impl, q);
  thread_local Scratch scratch;
  if (scratch.placedFor != impl.id || !std::equal(scratch.placedAt.begin(), scratch.placedAt.end(),
                                                  q.data(), q.data() + q.size())) {
    scratch.linkPoses.resize(impl.group->movingLinks().size());
    scratch.shapePoses.resize(impl.movingCount);
    scratch.shapeAabbs.resize(impl.movingCount);
    impl.group->movingLinkPoses(q.data(), scratch.linkPoses.data());
    for (int i = 0; i < impl.movingCount; ++i) {
      const RobotShape& s = impl.shapes[i];
      scratch.shapePoses[i] = scratch.linkPoses[s.slot] * s.X_LS;
      scratch.shapeAabbs[i] = s.shape.worldAabb(scratch.shapePoses[i]);
    }
    scratch.placedFor = impl.id;
    scratch.placedAt.assign(q.data(), q.data() + q.size());
  }
  if (held) scratch.held = placeHeld(impl, scratch, *held);
  return scratch;
}

const Eigen::Isometry3d& poseOf(const Impl& impl, const Scratch& s, int shape) {
  return shape < impl.movingCount ? s.shapePoses[shape] : impl.shapes[shape].X_WS;
}
const geometry::Aabb& aabbOf(const Impl& impl, const Scratch& s, int shape) {
  return shape < impl.movingCount ? s.shapeAabbs[shape] : impl.shapes[shape].aabb;
}

/// Whether robot shapes a and b collide at the placed state `s`.
bool pairCollides(const Impl& impl, const Scratch& s, int a, int b) {
  return aabbOf(impl, s, a).overlaps(aabbOf(impl, s, b)) &&
         collide(impl.shapes[a].shape, poseOf(impl, s, a), impl.shapes[b].shape,
                 poseOf(impl, s, b));
}

/// Self-collision; with `pairs`, every colliding link pair is appended, else stops at the first.
bool selfCollide(const Impl& impl, const Scratch& s, std::vector<std::pair<int, int>>* pairs) {
  bool any = false;
  for (const auto& [a, b] : impl.selfPairs) {
    if (pairs && !pairs->empty() &&
        pairs->back() == std::make_pair(impl.shapes[a].link, impl.shapes[b].link))
      continue;  // this link pair is already reported
    if (!pairCollides(impl, s, a, b)) continue;
    if (!pairs) return true;
    any = true;
    pairs->emplace_back(impl.shapes[a].link, impl.shapes[b].link);
  }
  return any;
}

bool hitsObstacle(const Impl& impl, const PreparedShape& shape, const Eigen::Isometry3d& X_WS,
                  const geometry::Aabb& aabb) {
  return impl.obstacleTree.query(aabb, [&](int o) {
    return collide(shape, X_WS, impl.obstacleShapes[o], impl.obstacles[o].X_FS);
  });
}

/// `box` raised by kHeldObjectLift: where a held object is tested against the static obstacles.
geometry::Aabb lifted(geometry::Aabb box) {
  box.min.z() += kHeldObjectLift;
  box.max.z() += kHeldObjectLift;
  return box;
}

/// The robot shapes `held` is tested against (HeldObject::targets).
const std::vector<int>& targetsOf(const Impl& impl, const HeldObject& held) {
  return held.targets ? *held.targets : impl.heldTargets;
}

/// The held object placed at `at` against the static obstacles (lifted by kHeldObjectLift) and
/// the robot's non-gripper links at the placed state `s`.
bool heldCollides(const Impl& impl, const Scratch& s, const HeldObject& held,
                  const HeldPlacement& at) {
  Eigen::Isometry3d raised = at.X_WO;
  raised.translation().z() += kHeldObjectLift;
  if (hitsObstacle(impl, held.shape, raised, lifted(at.aabb))) return true;
  for (int t : targetsOf(impl, held))
    if (at.aabb.overlaps(aabbOf(impl, s, t)) &&
        collide(held.shape, at.X_WO, impl.shapes[t].shape, poseOf(impl, s, t)))
      return true;
  return false;
}

bool obstaclesCollide(const Impl& impl, const Scratch& s, const HeldObject* held) {
  for (int i = 0; i < impl.movingCount; ++i)
    if (hitsObstacle(impl, impl.shapes[i].shape, s.shapePoses[i], s.shapeAabbs[i])) return true;
  return held && heldCollides(impl, s, *held, s.held);
}

/// The first of `tip`'s ancestors (itself included) joined to it through fixed joints only, and
/// X_RT, the tip in that root's frame.
int rigidRoot(const robot::RobotModel& model, int tip, Eigen::Isometry3d& X_RT) {
  X_RT.setIdentity();
  int root = tip;
  while (model.link(root).parentJoint >= 0 &&
         !model.joint(model.link(root).parentJoint).movable()) {
    const robot::Joint& fixed = model.joint(model.link(root).parentJoint);
    X_RT = fixed.X_PJ * fixed.motion(0.0) * X_RT;
    root = fixed.parentLink;
  }
  return root;
}

/// The links joined to `root` through fixed joints only, ascending.
std::vector<int> rigidWith(const robot::RobotModel& model, int root) {
  std::vector<int> links{root};
  for (std::size_t k = 0; k < links.size(); ++k)
    for (int j : model.link(links[k]).childJoints)
      if (!model.joint(j).movable()) links.push_back(model.joint(j).childLink);
  std::sort(links.begin(), links.end());
  return links;
}

/// For every link, the top link of the rigid body it belongs to while the group moves: reached
/// up through every joint that is neither the group's nor a mimic of one (the others hold their
/// values). Two links of one body keep their relative pose in every configuration, so whether
/// they touch never changes: a pair apart at the fixed configuration is never checked again
/// (MoveIt's setup assistant disables such pairs as never in contact): the static links, the
/// fingers held open, a shape fixed to a finger. Two interleaved meshes of 100 triangles on the fingers,
/// whose every pair of bounding boxes overlaps, took each self-collision check 10 000 triangle
/// tests and `robot --check` 22.7 s.
std::vector<int> rigidBodies(const robot::PlanningGroup& g) {
  const robot::RobotModel& model = g.model();
  std::vector<bool> moves(model.joints().size(), false);
  for (int j : g.jointIndices()) moves[static_cast<std::size_t>(j)] = true;
  for (std::size_t j = 0; j < model.joints().size(); ++j)  // a mimic follows a non-mimic joint
    if (const int leader = model.joints()[j].mimicJoint; leader >= 0)
      moves[j] = moves[static_cast<std::size_t>(leader)];
  std::vector<int> bodyOf(model.links().size());
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    int top = static_cast<int>(l);
    for (int j = model.link(top).parentJoint; j >= 0 && !moves[static_cast<std::size_t>(j)];
         j = model.link(top).parentJoint)
      top = model.joint(j).parentLink;
    bodyOf[l] = top;
  }
  return bodyOf;
}

/// The nearest ancestor of `link` with collision geometry, or -1.
int geometricParent(const robot::RobotModel& model, int link) {
  for (int j = model.link(link).parentJoint; j >= 0;
       j = model.link(model.joint(j).parentLink).parentJoint) {
    const int parent = model.joint(j).parentLink;
    if (!model.link(parent).collision.empty()) return parent;
  }
  return -1;
}

}  // namespace

CollisionChecker::CollisionChecker(std::shared_ptr<const robot::PlanningGroup> group,
                                   std::vector<geometry::PlacedShape> obstacles,
                                   const AllowedCollisions& allowed) {
  auto impl = std::make_shared<Impl>();
  impl->group = std::move(group);
  const robot::PlanningGroup& g = *impl->group;
  const robot::RobotModel& model = g.model();

  impl->obstacles = std::move(obstacles);
  for (const geometry::PlacedShape& o : impl->obstacles) {
    geometry::checkShape(o.shape, o.name.empty() ? "obstacle" : o.name);
    impl->obstacleShapes.emplace_back(o.shape);
    impl->obstacleAabbs.push_back(impl->obstacleShapes.back().worldAabb(o.X_FS));
  }
  impl->obstacleTree = AabbTree(impl->obstacleAabbs);

  for (const auto& [a, b] : allowed.pairs()) {
    model.linkIndex(a);
    model.linkIndex(b);
  }
  impl->allowed = allowed;
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    if (model.links()[l].collision.empty()) continue;
    const int parent = geometricParent(model, static_cast<int>(l));
    if (parent >= 0) impl->allowed.allow(model.links()[l].name, model.link(parent).name);
  }

  std::vector<int> slotOf(model.links().size(), -1);
  for (std::size_t i = 0; i < g.movingLinks().size(); ++i)
    slotOf[g.movingLinks()[i]] = static_cast<int>(i);
  impl->tipSlot = slotOf[g.tipLink()];
  Eigen::Isometry3d X_RT;
  const int gripperRoot = rigidRoot(model, g.tipLink(), X_RT);
  impl->gripperLinks = rigidWith(model, gripperRoot);
  if (const int joint = model.link(gripperRoot).parentJoint;
      joint >= 0 && slotOf[model.joint(joint).parentLink] >= 0 &&
      (model.joint(joint).type == robot::JointType::Revolute ||
       model.joint(joint).type == robot::JointType::Continuous)) {
    impl->wristJoint = joint;
    impl->X_JT = X_RT;  // at angle 0 the joint frame is the root's
  }
  if (impl->tipSlot < 0)
    throw Error(ErrorKind::Robot, model.link(g.tipLink()).name, "the tip link does not move");

  // Moving shapes first, then static ones, each group in link order.
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t l = 0; l < model.links().size(); ++l) {
      const bool moving = slotOf[l] >= 0;
      if (moving != (pass == 0)) continue;
      const robot::Link& link = model.links()[l];
      if (moving && !link.collision.empty()) {
        impl->aabbLinks.push_back(static_cast<int>(l));
      }
      for (const geometry::PlacedShape& placed : link.collision) {
        RobotShape s{static_cast<int>(l),
                     slotOf[l],
                     PreparedShape(placed.shape),
                     placed.X_FS,
                     Eigen::Isometry3d::Identity(),
                     geometry::Aabb(),
                     false,
                     -1};
        s.gripper = std::binary_search(impl->gripperLinks.begin(), impl->gripperLinks.end(),
                                       static_cast<int>(l));
        if (moving) {
          s.aabbEntry = static_cast<int>(impl->aabbLinks.size()) - 1;
        } else {
          s.X_WS = g.fixedLinkPoses()[l] * placed.X_FS;
          s.aabb = s.shape.worldAabb(s.X_WS);
        }
        impl->shapes.push_back(std::move(s));
      }
      if (pass == 0) impl->movingCount = static_cast<int>(impl->shapes.size());
    }

  const std::vector<int> bodyOf = rigidBodies(g);
  for (int a = 0; a < static_cast<int>(impl->shapes.size()); ++a) {
    if (!impl->shapes[a].gripper) impl->heldTargets.push_back(a);
    for (int b = a + 1; b < static_cast<int>(impl->shapes.size()); ++b) {
      const RobotShape &sa = impl->shapes[a], &sb = impl->shapes[b];
      if (sa.link == sb.link || (sa.slot < 0 && sb.slot < 0)) continue;
      // One rigid body: apart now, apart in every configuration (in contact, the pair stays
      // checked, and every configuration is in self-collision as before).
      if (bodyOf[static_cast<std::size_t>(sa.link)] == bodyOf[static_cast<std::size_t>(sb.link)] &&
          !collide(sa.shape, g.fixedLinkPoses()[static_cast<std::size_t>(sa.link)] * sa.X_LS,
                   sb.shape, g.fixedLinkPoses()[static_cast<std::size_t>(sb.link)] * sb.X_LS)) {
        impl->apartPairs.emplace_back(sa.link, sb.link);
        continue;
      }
      if (impl->allowed.allowed(model.link(sa.link).name, model.link(sb.link).name)) continue;
      impl->selfPairs.emplace_back(a, b);
    }
  }
  // Group the shape pairs of one link pair together, so selfCollisions() reports it once.
  std::stable_sort(
      impl->selfPairs.begin(), impl->selfPairs.end(), [&](const auto& x, const auto& y) {
        return std::make_pair(impl->shapes[x.first].link, impl->shapes[x.second].link) <
               std::make_pair(impl->shapes[y.first].link, impl->shapes[y.second].link);
      });

  std::vector<SphereBroadPhase::MovingShape> moving;
  std::vector<std::pair<PreparedShape, Eigen::Isometry3d>> fixed, obstaclePlacements;
  for (int i = 0; i < static_cast<int>(impl->shapes.size()); ++i) {
    const RobotShape& s = impl->shapes[static_cast<std::size_t>(i)];
    if (i >= impl->movingCount) {
      fixed.emplace_back(s.shape, s.X_WS);
      continue;
    }
    moving.push_back({s.slot, s.X_LS, coveringSpheres(s.shape.shape())});
    impl->everything.obstacleShapes.push_back(i);
  }
  for (std::size_t o = 0; o < impl->obstacles.size(); ++o)
    obstaclePlacements.emplace_back(impl->obstacleShapes[o], impl->obstacles[o].X_FS);
  impl->spheres = SphereBroadPhase(g, moving, fixed, obstaclePlacements);
  for (std::size_t p = 0; p < impl->selfPairs.size(); ++p)
    impl->everything.selfPairs.push_back(static_cast<int>(p));
  impl_ = std::move(impl);
}

const robot::PlanningGroup& CollisionChecker::group() const { return *impl_->group; }
const std::shared_ptr<const robot::PlanningGroup>& CollisionChecker::groupPtr() const {
  return impl_->group;
}
const std::vector<geometry::PlacedShape>& CollisionChecker::obstacles() const {
  return impl_->obstacles;
}
const AllowedCollisions& CollisionChecker::allowedCollisions() const { return impl_->allowed; }
const std::vector<int>& CollisionChecker::gripperLinks() const { return impl_->gripperLinks; }
const std::vector<int>& CollisionChecker::armAabbLinks() const { return impl_->aabbLinks; }

bool CollisionChecker::isValid(const GroupConfiguration& q, const HeldObject* held) const {
  checkSize(*impl_, q);
  if (!impl_->group->withinLimits(q)) return false;
  const Scratch& s = place(*impl_, q, held);
  return !selfCollide(*impl_, s, nullptr) && !obstaclesCollide(*impl_, s, held);
}

bool CollisionChecker::inSelfCollision(const GroupConfiguration& q) const {
  return selfCollide(*impl_, place(*impl_, q, nullptr), nullptr);
}

std::vector<AllowedCollisions::Pair> CollisionChecker::testedLinkPairs() const {
  const robot::RobotModel& model = impl_->group->model();
  std::vector<std::pair<int, int>> links = impl_->apartPairs;
  for (const auto& [a, b] : impl_->selfPairs)
    links.emplace_back(impl_->shapes[a].link, impl_->shapes[b].link);
  std::sort(links.begin(), links.end());
  links.erase(std::unique(links.begin(), links.end()), links.end());
  std::vector<AllowedCollisions::Pair> named;
  for (const auto& [a, b] : links) named.emplace_back(model.link(a).name, model.link(b).name);
  return named;
}

std::vector<AllowedCollisions::Pair> CollisionChecker::selfCollisions(
    const GroupConfiguration& q) const {
  std::vector<std::pair<int, int>> pairs;
  selfCollide(*impl_, place(*impl_, q, nullptr), &pairs);
  const robot::RobotModel& model = impl_->group->model();
  std::vector<AllowedCollisions::Pair> named;
  for (const auto& [a, b] : pairs) named.emplace_back(model.link(a).name, model.link(b).name);
  return named;
}

bool CollisionChecker::collidesWithObstacles(const GroupConfiguration& q,
                                             const HeldObject* held) const {
  return obstaclesCollide(*impl_, place(*impl_, q, held), held);
}

bool CollisionChecker::collidesWithObject(const GroupConfiguration& q, const PreparedShape& object,
                                          const Eigen::Isometry3d& X_WO,
                                          const HeldObject* held) const {
  const Scratch& s = place(*impl_, q, held);
  const geometry::Aabb box = object.worldAabb(X_WO);
  for (int i = 0; i < impl_->movingCount; ++i)
    if (s.shapeAabbs[i].overlaps(box) &&
        collide(impl_->shapes[i].shape, s.shapePoses[i], object, X_WO))
      return true;
  return held && s.held.aabb.overlaps(box) && collide(held->shape, s.held.X_WO, object, X_WO);
}

namespace {

/// Appends to `hits` the placements not marked, nor skipped, that `shape` at X_WS (AABB `box`)
/// collides with, and marks them.
void appendHits(const PlacementSet::Impl& set, const PreparedShape& shape,
                const Eigen::Isometry3d& X_WS, const geometry::Aabb& box,
                const std::vector<char>* skip, std::vector<char>& marks, std::vector<int>& hits) {
  set.tree.query(box, [&](int p) {
    if (!marks[p] && !(skip && (*skip)[p]) &&
        collide(shape, X_WS, set.placements[p].shape, set.placements[p].X_WO)) {
      marks[p] = 1;
      hits.push_back(p);
    }
    return false;
  });
}

/// The hits of the group's links at the placed state `s` (and of `held` if given), ascending.
void bodyHits(const Impl& impl, const Scratch& s, const PlacementSet::Impl& set,
              const HeldObject* held, const std::vector<char>* skip, std::vector<char>& marks,
              std::vector<int>& hits) {
  hits.clear();
  for (int i = 0; i < impl.movingCount; ++i)
    appendHits(set, impl.shapes[i].shape, s.shapePoses[i], s.shapeAabbs[i], skip, marks, hits);
  if (held) appendHits(set, held->shape, s.held.X_WO, s.held.aabb, skip, marks, hits);
  for (int p : hits) marks[p] = 0;
  std::sort(hits.begin(), hits.end());
}

}  // namespace

void CollisionChecker::collidingPlacements(const GroupConfiguration& q,
                                           const PlacementSet& placements, std::vector<int>& hits,
                                           const HeldObject* held,
                                           const std::vector<char>* skip) const {
  Scratch& s = place(*impl_, q, held);
  const PlacementSet::Impl& set = *placements.impl_;
  s.marks.resize(std::max(s.marks.size(), set.placements.size()), 0);
  bodyHits(*impl_, s, set, held, skip, s.marks, hits);
}

void CollisionChecker::collidingPlacements(const GroupConfiguration& q,
                                           const PlacementSet& placements,
                                           const std::vector<const HeldObject*>& bodies,
                                           const std::vector<const std::vector<PlacementCandidate>*>& candidates,
                                           std::vector<std::vector<int>>& hits) const {
  if (candidates.size() != bodies.size())
    throw Error(ErrorKind::InvalidArgument, "CollisionChecker::collidingPlacements",
                "one candidate list per body is needed");
  const Scratch& s = place(*impl_, q, nullptr);
  const PlacementSet::Impl& set = *placements.impl_;
  hits.resize(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    hits[b].clear();
    const HeldObject* held = bodies[b];
    const HeldPlacement at = held ? placeHeld(*impl_, s, *held) : HeldPlacement();
    for (const PlacementCandidate& candidate : *candidates[b]) {
      const int p = candidate.placement;
      const PlacementSet::Placement& placement = set.placements.at(static_cast<std::size_t>(p));
      const geometry::Aabb& box = set.aabbs[static_cast<std::size_t>(p)];
      bool hit = false;
      if (held) {
        hit = at.aabb.overlaps(box) && collide(held->shape, at.X_WO, placement.shape, placement.X_WO);
      } else {
        for (int i = 0; i < impl_->movingCount && !hit; ++i) {
          const int link = impl_->shapes[i].aabbEntry;
          if (link < 32 && !(candidate.links >> link & 1u)) continue;
          hit = s.shapeAabbs[i].overlaps(box) &&
                collide(impl_->shapes[i].shape, s.shapePoses[i], placement.shape, placement.X_WO);
        }
      }
      if (hit) hits[b].push_back(p);
    }
  }
}

void CollisionChecker::heldObjectsCollide(const GroupConfiguration& q,
                                          const std::vector<const HeldObject*>& held,
                                          std::vector<char>& collides) const {
  const Scratch& s = place(*impl_, q, nullptr);
  collides.assign(held.size(), 0);
  for (std::size_t h = 0; h < held.size(); ++h) {
    if (held[h]) collides[h] = heldCollides(*impl_, s, *held[h], placeHeld(*impl_, s, *held[h]));
  }
}

HeldObject CollisionChecker::hold(const PreparedShape& shape, const Eigen::Isometry3d& X_GO) const {
  const Impl& impl = *impl_;
  HeldObject held{shape, X_GO, nullptr};
  if (impl.wristJoint < 0) return held;
  const robot::Joint& joint = impl.group->model().joint(impl.wristJoint);
  // Turning about the joint's axis u (through the joint frame's origin), the held object's outer
  // capsule stays within the cylinder about u that holds its turn: radius its farthest end's
  // distance from u plus its radius, along u its ends' span grown by its radius.
  const PreparedShape::Capsule& outer = shape.outerCapsule();
  if (outer.radius < 0.0) return held;
  const Eigen::Isometry3d X_JO = impl.X_JT * X_GO;
  const Eigen::Vector3d u = joint.axis.normalized();
  const Eigen::Vector3d ends[2] = {X_JO * outer.a, X_JO * outer.b};
  double radius = 0.0, low = ends[0].dot(u), high = low;
  for (const Eigen::Vector3d& p : ends) {
    radius = std::max(radius, (p - p.dot(u) * u).norm());
    low = std::min(low, p.dot(u));
    high = std::max(high, p.dot(u));
  }
  radius += outer.radius;
  low -= outer.radius;
  high += outer.radius;
  const PreparedShape turn(geometry::Shape::cylinder(radius, high - low));
  Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();
  X_JC.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), u).toRotationMatrix();
  X_JC.translation() = 0.5 * (low + high) * u;
  const Eigen::Isometry3d X_LC = joint.X_PJ * X_JC;  // in the parent link's frame
  auto targets = std::make_shared<std::vector<int>>();
  for (int t : impl.heldTargets) {
    const RobotShape& target = impl.shapes[static_cast<std::size_t>(t)];
    if (target.link == joint.parentLink && !collide(turn, X_LC, target.shape, target.X_LS))
      continue;
    targets->push_back(t);
  }
  held.targets = std::move(targets);
  return held;
}

bool CollisionChecker::heldRegionMayCollide(const HeldObject& held,
                                            const geometry::Aabb& heldRegion,
                                            const std::vector<geometry::Aabb>& linkRegions) const {
  const Impl& impl = *impl_;
  if (linkRegions.size() != impl.aabbLinks.size())
    throw Error(ErrorKind::InvalidArgument, "CollisionChecker::heldRegionMayCollide",
                "one region per link of armAabbLinks() is needed");
  if (impl.obstacleTree.query(lifted(heldRegion), [](int) { return true; })) return true;
  for (int t : targetsOf(impl, held)) {
    const RobotShape& shape = impl.shapes[static_cast<std::size_t>(t)];
    const geometry::Aabb& region = t < impl.movingCount
                                       ? linkRegions[static_cast<std::size_t>(shape.aabbEntry)]
                                       : shape.aabb;
    if (heldRegion.overlaps(region)) return true;
  }
  return false;
}

void CollisionChecker::bodyAabbs(const GroupConfiguration& q,
                                 const std::vector<const HeldObject*>& bodies,
                                 std::vector<geometry::Aabb>& aabbs) const {
  const Scratch& s = place(*impl_, q, nullptr);
  const std::size_t links = impl_->aabbLinks.size();
  aabbs.clear();
  for (const HeldObject* held : bodies) {
    if (held) {
      aabbs.push_back(placeHeld(*impl_, s, *held).aabb);
      continue;
    }
    const std::size_t first = aabbs.size();
    aabbs.resize(first + links);
    for (int i = 0; i < impl_->movingCount; ++i)
      aabbs[first + static_cast<std::size_t>(impl_->shapes[i].aabbEntry)].extend(s.shapeAabbs[i]);
  }
}

void CollisionChecker::movingShapeAabbs(const GroupConfiguration& q,
                                        std::vector<geometry::Aabb>& aabbs) const {
  const Scratch& s = place(*impl_, q, nullptr);
  aabbs.assign(s.shapeAabbs.begin(), s.shapeAabbs.end());
}

void CollisionChecker::possibleContacts(const std::vector<geometry::Aabb>& regions,
                                        Contacts& contacts) const {
  const Impl& impl = *impl_;
  if (regions.size() != static_cast<std::size_t>(impl.movingCount))
    throw Error(ErrorKind::InvalidArgument, "CollisionChecker::possibleContacts",
                "one region per moving shape is needed");
  auto regionOf = [&](int shape) -> const geometry::Aabb& {
    return shape < impl.movingCount ? regions[static_cast<std::size_t>(shape)]
                                    : impl.shapes[static_cast<std::size_t>(shape)].aabb;
  };
  contacts.selfPairs.clear();
  contacts.obstacleShapes.clear();
  for (std::size_t p = 0; p < impl.selfPairs.size(); ++p) {
    const auto& [a, b] = impl.selfPairs[p];
    if (regionOf(a).overlaps(regionOf(b))) contacts.selfPairs.push_back(static_cast<int>(p));
  }
  for (int i = 0; i < impl.movingCount; ++i)
    if (impl.obstacleTree.query(regions[static_cast<std::size_t>(i)], [](int) { return true; }))
      contacts.obstacleShapes.push_back(i);
}

bool CollisionChecker::isValidAmong(const GroupConfiguration& q, const Contacts& contacts) const {
  const Impl& impl = *impl_;
  const Scratch& s = place(impl, q, nullptr);
  for (const int p : contacts.selfPairs) {
    const auto& [a, b] = impl.selfPairs[static_cast<std::size_t>(p)];
    if (pairCollides(impl, s, a, b)) return false;
  }
  for (const int i : contacts.obstacleShapes)
    if (hitsObstacle(impl, impl.shapes[i].shape, s.shapePoses[i], s.shapeAabbs[i])) return false;
  return true;
}

const CollisionChecker::Contacts& CollisionChecker::allContacts() const {
  return impl_->everything;
}

void CollisionChecker::sphereMayCollide(const GroupConfiguration* qs, std::size_t count,
                                        const Contacts& contacts, char* mayCollide) const {
  thread_local std::vector<const double*> values;
  values.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    checkSize(*impl_, qs[i]);
    values[i] = qs[i].data();
  }
  impl_->spheres.mayCollide(values.data(), count, impl_->selfPairs, contacts.selfPairs,
                            contacts.obstacleShapes, mayCollide);
}

void CollisionChecker::areValid(const GroupConfiguration* qs, std::size_t count,
                                char* valid) const {
  sphereMayCollide(qs, count, impl_->everything, valid);
  for (std::size_t i = 0; i < count; ++i)
    valid[i] = impl_->group->withinLimits(qs[i]) &&
               (!valid[i] || isValidAmong(qs[i], impl_->everything));
}

std::vector<geometry::Shape> CollisionChecker::movingShapes() const {
  std::vector<geometry::Shape> out;
  for (int i = 0; i < impl_->movingCount; ++i)
    out.push_back(impl_->shapes[static_cast<std::size_t>(i)].shape.shape());
  return out;
}

void CollisionChecker::armAabbs(const GroupConfiguration& q, std::vector<geometry::Aabb>& aabbs,
                                const HeldObject* held) const {
  const Scratch& s = place(*impl_, q, held);
  aabbs.assign(impl_->aabbLinks.size() + (held ? 1 : 0), geometry::Aabb());
  for (int i = 0; i < impl_->movingCount; ++i)
    aabbs[impl_->shapes[i].aabbEntry].extend(s.shapeAabbs[i]);
  if (held) aabbs.back() = s.held.aabb;
}

}  // namespace rearrange::collision
