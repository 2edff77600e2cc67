#pragma once
/// @file
/// Collision checking of a planning group (one arm) with FCL: self-collision with an
/// allowed-collision matrix, the arm against static obstacles (AABB-tree broad phase, then FCL),
/// the arm against objects at poses, an object held in the gripper, and a batch query giving the
/// placements of a PlacementSet that collide with the arm at one configuration (the roadmap's edge
/// labels). Robot links outside the group (torso, pedestal, the other arm) are obstacles through
/// the self-collision test; static obstacles are only tested against the links the group moves
/// (and the held object).
///
/// Frames: W is the robot's root frame, in which obstacles and placements are given; G is the
/// group's tip frame (the TCP). Lengths in metres, angles in radians.
///
/// Threads: every query is const and safe to call from several threads at once on one checker
/// (scratch space is per thread; the checker's data is immutable). Copies share their data.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/collision/allowed_collisions.hpp"
#include "rearrange/collision/placement_set.hpp"
#include "rearrange/collision/prepared_shape.hpp"
#include "rearrange/collision/sphere_model.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/robot/planning_group.hpp"

namespace rearrange::collision {

using robot::GroupConfiguration;

/// A held object is tested against the static obstacles lifted by this much (m) along world +z,
/// so that at a pick or place configuration the surface it stands on does not count as a
/// collision (the world layer tests resting objects the same way, with the same 1 mm).
inline constexpr double kHeldObjectLift = 1e-3;

/// A placement for CollisionChecker::collidingPlacements() to test, with the links to test it
/// against: bit i stands for link i of CollisionChecker::armAabbLinks() (a link from the 33rd on
/// is always tested).
struct PlacementCandidate {
  int placement = -1;
  std::uint32_t links = ~std::uint32_t{0};
};

/// @brief Collision queries of the planning group: self-collision, the static scene, objects at
/// poses and a held object, and batch labels over placement sets.
class CollisionChecker {
 public:
  /// @param group the planning group; its fixed configuration places the other links.
  /// @param obstacles static obstacles in W (named, for messages).
  /// @param allowed link pairs whose contact is ignored; pairs of adjacent links (joined by a
  /// joint,
  ///        looking through links without geometry) are always added.
  /// @throws Error(UnknownName, link) for a pair naming a link the robot does not have;
  ///         Error(InvalidArgument, obstacle name) for a bad obstacle shape.
  CollisionChecker(std::shared_ptr<const robot::PlanningGroup> group,
                   std::vector<geometry::PlacedShape> obstacles = {},
                   const AllowedCollisions& allowed = AllowedCollisions());

  const robot::PlanningGroup& group() const;
  const std::shared_ptr<const robot::PlanningGroup>& groupPtr() const;
  const std::vector<geometry::PlacedShape>& obstacles() const;
  /// The allowed pairs in use (the given ones plus the adjacent ones).
  const AllowedCollisions& allowedCollisions() const;
  /// Links rigidly attached to the tip (joined to it by fixed joints only): the gripper. A held
  /// object may touch them.
  const std::vector<int>& gripperLinks() const;

  /// True when q is within the joint limits and free of self-collision, of the static obstacles,
  /// and (if `held`) of contact between the held object and anything but the gripper.
  /// Movable objects are not considered (see collidesWithObject(), collidingPlacements()).
  bool isValid(const GroupConfiguration& q, const HeldObject* held = nullptr) const;
  /// Self-collision of the group's links with each other and with the robot's other links.
  bool inSelfCollision(const GroupConfiguration& q) const;
  /// The colliding link pairs that are not allowed, by name (for diagnostics), in the order of
  /// testedLinkPairs().
  std::vector<AllowedCollisions::Pair> selfCollisions(const GroupConfiguration& q) const;
  /// The link pairs self-collision is tested for (both with shapes, at least one moved by the
  /// group, not allowed), by name, each once, in link order; among them the pairs of one rigid
  /// body that are apart, which no configuration changes and so are never checked.
  std::vector<AllowedCollisions::Pair> testedLinkPairs() const;
  /// The group's links (and the held object, lifted by kHeldObjectLift) against the static
  /// obstacles; the held object also against the robot's non-gripper links.
  bool collidesWithObstacles(const GroupConfiguration& q, const HeldObject* held = nullptr) const;
  /// The group's links (gripper included) and the held object against `object` placed at X_WO.
  bool collidesWithObject(const GroupConfiguration& q, const PreparedShape& object,
                          const Eigen::Isometry3d& X_WO, const HeldObject* held = nullptr) const;
  /// Sets `hits` to the indices, ascending, of the placements of `placements` that collide with
  /// the group's links or the held object at q. AABBs prefilter, FCL decides. `hits` keeps its
  /// capacity, so a reused vector makes the call allocation-free. Placements i with a non-zero
  /// (*skip)[i] are not tested (e.g. those already found at earlier states of a motion); `skip`,
  /// if given, has one entry per placement.
  void collidingPlacements(const GroupConfiguration& q, const PlacementSet& placements,
                           std::vector<int>& hits, const HeldObject* held = nullptr,
                           const std::vector<char>* skip = nullptr) const;
  /// collidingPlacements() for several bodies at one configuration, with one forward kinematics,
  /// testing only given placements: body i is the group's links if bodies[i] is null, else the
  /// held object bodies[i] alone, and hits[i] is set to the placements of *candidates[i] (no
  /// repeats) body i collides with, in their order there. For the group's links a candidate
  /// names the links to test it against (PlacementCandidate::links); a held object ignores that.
  /// A motion's labelling knows the few placements its bodies may reach, and which of its links
  /// may reach each, so walking them beats the set's AABB tree. `candidates` has one entry per
  /// body; `hits` is resized and its vectors keep their capacity.
  void collidingPlacements(const GroupConfiguration& q, const PlacementSet& placements,
                           const std::vector<const HeldObject*>& bodies,
                           const std::vector<const std::vector<PlacementCandidate>*>& candidates,
                           std::vector<std::vector<int>>& hits) const;
  /// collidesWithObstacles() for several held objects at one configuration, with one forward
  /// kinematics, testing the held objects only (not the group's links): collides[i] is set for
  /// held[i] hitting a static obstacle or a non-gripper robot link (a null entry: 0).
  void heldObjectsCollide(const GroupConfiguration& q, const std::vector<const HeldObject*>& held,
                          std::vector<char>& collides) const;
  /// `shape` held by the tip at X_GO, prepared for this checker's tests: the shapes of the link
  /// the gripper turns on (the parent of the gripper's last joint) that the held object cannot
  /// reach at any angle of that joint (its turn about the joint's axis, bounded by a cylinder,
  /// misses them) are left out of its targets. An object held too close keeps every target.
  HeldObject hold(const PreparedShape& shape, const Eigen::Isometry3d& X_GO) const;
  /// Whether `held`, whose region (a box holding it at some states) is `heldRegion`, may touch at
  /// those states what heldObjectsCollide() tests it against: a static obstacle (lifted by
  /// kHeldObjectLift), a static robot shape among its targets, or a moving one whose link's region
  /// at those states is linkRegions[i] (one box per link of armAabbLinks(), as bodyAabbs() gives
  /// them). False means it touches none of them at any of those states.
  bool heldRegionMayCollide(const HeldObject& held, const geometry::Aabb& heldRegion,
                            const std::vector<geometry::Aabb>& linkRegions) const;
  /// The world AABBs at q of the bodies of `bodies` (as in collidingPlacements()), one after
  /// another: a null entry (the group's links) gives one box per link of armAabbLinks(), a held
  /// object one box. `aabbs` is resized.
  void bodyAabbs(const GroupConfiguration& q, const std::vector<const HeldObject*>& bodies,
                 std::vector<geometry::Aabb>& aabbs) const;

  /// What a motion may touch over some of its states, for isValidAmong(): the self-collision
  /// pairs and the moving shapes against static obstacles that are worth testing there.
  struct Contacts {
    std::vector<int> selfPairs;       ///< indices of the checker's self-collision pairs
    std::vector<int> obstacleShapes;  ///< moving shapes to test against the obstacles
    bool empty() const { return selfPairs.empty() && obstacleShapes.empty(); }
  };
  /// The world AABB of each moving robot shape at q. `aabbs` is resized.
  void movingShapeAabbs(const GroupConfiguration& q, std::vector<geometry::Aabb>& aabbs) const;
  /// Sets `contacts` to what may touch while moving shape i stays in regions[i] (a box holding it
  /// at some states): the self pairs whose regions overlap (a static shape's region is its box)
  /// and the shapes whose region meets an obstacle's box. Nothing else can collide there.
  void possibleContacts(const std::vector<geometry::Aabb>& regions, Contacts& contacts) const;
  /// isValid() at q (without the held object and the joint limits, which a motion between valid
  /// ends keeps) testing only `contacts`, from possibleContacts() over regions that hold q.
  bool isValidAmong(const GroupConfiguration& q, const Contacts& contacts) const;

  /// Every self pair and every moving shape against the obstacles: what isValid() tests (besides
  /// the limits and a held object), as isValidAmong() and sphereMayCollide() take it.
  const Contacts& allContacts() const;
  /// The broad phase of isValidAmong() for `count` configurations at once (kSphereLanes per
  /// batch), on the conservative sphere model of the moving shapes (collision/sphere_model.hpp)
  /// against the static robot shapes and the obstacles as primitives: mayCollide[i] = 0 when at
  /// qs[i] the spheres of no pair and no shape of `contacts` meet, so that isValidAmong(qs[i],
  /// contacts) holds; 1 when some meet and the exact test must decide.
  void sphereMayCollide(const GroupConfiguration* qs, std::size_t count, const Contacts& contacts,
                        char* mayCollide) const;
  /// isValid() (without a held object) for `count` configurations: the limits, the sphere broad
  /// phase, and the exact test only where spheres meet. The same answers, faster where most states
  /// are clear.
  void areValid(const GroupConfiguration* qs, std::size_t count, char* valid) const;
  /// The moving robot shapes (those whose world AABBs movingShapeAabbs() gives, in that order),
  /// in their own frames: what the sphere model covers.
  std::vector<geometry::Shape> movingShapes() const;

  /// World AABBs at q of each link of armAabbLinks() (the union of its shapes), followed by the
  /// held object's if `held`. `aabbs` is resized.
  void armAabbs(const GroupConfiguration& q, std::vector<geometry::Aabb>& aabbs,
                const HeldObject* held = nullptr) const;
  /// The moving links with collision geometry, in the order armAabbs() reports them.
  const std::vector<int>& armAabbLinks() const;

  struct Impl;  ///< internal

 private:
  std::shared_ptr<const Impl> impl_;
};

/// An allowed-collision matrix computed as MoveIt's setup assistant does: the adjacent pairs,
/// plus every pair (at least one link moved by the group) that collided in none, or in all, of
/// `samples` configurations drawn uniformly within the limits. Pairs of links both outside the
/// group never change and are never tested. Deterministic for a given rng state.
/// @param group the planning group whose links are tested.
/// @param samples configurations drawn (>= 1).
/// @param rng the draws' generator.
/// @param reasons if not null, receives why each pair is allowed (keys as in
///        AllowedCollisions::pairs()), in MoveIt's words: "Adjacent", "Never" or "Always".
AllowedCollisions computeAllowedCollisions(
    const std::shared_ptr<const robot::PlanningGroup>& group, int samples, Rng& rng,
    std::map<AllowedCollisions::Pair, std::string>* reasons = nullptr);

}  // namespace rearrange::collision
