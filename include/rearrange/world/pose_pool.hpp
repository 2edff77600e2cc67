#pragma once
/// @file
/// PosePool: the finite set of candidate placements of an environment (docs/architecture.md). Each
/// entry is an object type, a placement X_WO (z on a support surface, yaw only) and the support
/// region it rests on. PoseIds index the pool; they are deterministic for a given scene, seed and
/// sequence of addPose() calls.
///
/// generate() lays, on every support region and for every object type, a dense grid (spacing
/// PosePoolParams::gridSpacing, centred in the region, at the region's yaw) followed by
/// PosePoolParams::randomSamples seeded random draws (uniform position, the region's yaw too:
/// objects stand upright with grasps spread around them, so a pose's yaw only renumbers which
/// grasp faces the robot; for a type without symmetry a move keeps its grasp, and poses of
/// different yaws would share few reachable grasps and could not be moved between), keeping the
/// placements whose footprint lies in the region shrunk by its margin, that touch no static
/// obstacle and, when a reachability test is given, that it accepts. addPose() adds the poses a
/// problem names.
///
/// Pose-pose overlap (upright placement cylinders intersecting, Scene::objectsOverlap()) is
/// precomputed as sorted neighbour lists, found through a spatial hash on (x, y), so building the
/// pool costs O(n) overlap tests per pose neighbourhood, not O(n²).

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <unordered_map>
#include <vector>

#include "rearrange/core/ids.hpp"
#include "rearrange/geometry/shape.hpp"
#include "rearrange/world/scene.hpp"

namespace rearrange::world {

/// One candidate placement.
struct PoseEntry {
  TypeId type = kInvalidId;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< object frame O in the world
  int region = -1;      ///< index of the support region in Scene::regions
  geometry::Aabb aabb;  ///< world AABB of the object's collision shape at X_WO
};

/// @brief The finite set of candidate object placements of an environment, indexed by PoseId.
class PosePool {
 public:
  /// Decides whether an object of a type at X_WO can be grasped (a higher layer's IK test).
  using ReachableFn = std::function<bool(TypeId type, const Eigen::Isometry3d& X_WO)>;

  /// Two placements of a type closer than this (m) and kYawMatchTolerance (rad) are the same pose.
  static constexpr double kPositionMatchTolerance = 1e-4;
  static constexpr double kYawMatchTolerance = 1e-3;
  /// generate() refuses parameters that would make more candidates than this. Each candidate of
  /// an arm scene costs a grasp IK (about 60 ms on two threads: 20 000 take about 20 minutes;
  /// the bundled scenes have at most a few hundred); 2 000 000 asked for more than a day.
  static constexpr std::size_t kMaxCandidates = 20'000;

  /// An empty pool for `scene`.
  /// @throws Error(InvalidArgument) if scene is null or has no object type.
  explicit PosePool(std::shared_ptr<const Scene> scene);

  /// The pool of `scene` per scene->posePool: grid and random poses on every region for every
  /// type, each inside the region with its margin, clear of static obstacles and, if `reachable`
  /// is set, accepted by it. Random draws come from an Rng seeded with the pool seed.
  /// The obstacle and reachability tests run on `threads` threads (the calling one included):
  /// with threads > 1, `reachable` is called concurrently and must be safe for that. The pool
  /// does not depend on `threads` as long as `reachable` depends only on its arguments.
  /// @throws Error(InvalidArgument) for a grid spacing that would make more than kMaxCandidates;
  ///         whatever `reachable` throws.
  static PosePool generate(std::shared_ptr<const Scene> scene, const ReachableFn& reachable = {},
                           unsigned threads = 1);

  /// The id of the pose of `type` at X_WO: an existing pose matching within the tolerances, or a
  /// new one. Problem poses not in the pool are added this way.
  /// @throws Error(InvalidArgument, "pose", ...) for an unknown type or an X_WO that is not a
  ///         finite placement (a rotation other than yaw); Error(OffSurface, "pose", ...) if it
  ///         rests on no support region; Error(Overlap, "pose", ...) if it touches a static
  ///         obstacle.
  PoseId addPose(TypeId type, const Eigen::Isometry3d& X_WO);
  /// The existing pose matching (type, X_WO) within the tolerances, or kInvalidId.
  PoseId findPose(TypeId type, const Eigen::Isometry3d& X_WO) const;

  const Scene& scene() const { return *scene_; }
  const std::shared_ptr<const Scene>& scenePtr() const { return scene_; }

  std::size_t size() const { return entries_.size(); }
  /// The entry of pose `id`.
  /// @throws Error(InvalidArgument) for an id out of range.
  const PoseEntry& entry(PoseId id) const;
  TypeId type(PoseId id) const { return entry(id).type; }
  const Eigen::Isometry3d& X_WO(PoseId id) const { return entry(id).X_WO; }
  int region(PoseId id) const { return entry(id).region; }
  const geometry::Aabb& aabb(PoseId id) const { return entry(id).aabb; }

  /// The poses of `type`, ascending.
  /// @throws Error(InvalidArgument) for an unknown type.
  const std::vector<PoseId>& posesOfType(TypeId type) const;
  /// The poses whose objects overlap an object at pose `id` (any type), ascending, without `id`.
  const std::vector<PoseId>& overlapping(PoseId id) const;
  /// True iff objects at poses a and b overlap (a pose overlaps itself).
  bool overlap(PoseId a, PoseId b) const;

 private:
  using CellKey = std::uint64_t;
  /// Key of the hash cell (dx, dy) cells away from the one holding xy.
  CellKey cellKey(const Eigen::Vector2d& xy, int dx, int dy) const;
  /// Calls visit(id) for every pose in the 3 x 3 cells around xy.
  template <typename Visit>
  void forEachNear(const Eigen::Vector2d& xy, Visit visit) const;
  /// Appends a checked pose and links its overlaps.
  PoseId append(TypeId type, const Eigen::Isometry3d& X_WO, int region);

  std::shared_ptr<const Scene> scene_;
  double cellSize_ = 0.0;
  std::vector<PoseEntry> entries_;
  std::vector<std::vector<PoseId>> overlaps_;
  std::vector<std::vector<PoseId>> byType_;
  std::unordered_map<CellKey, std::vector<PoseId>> cells_;
};

}  // namespace rearrange::world
