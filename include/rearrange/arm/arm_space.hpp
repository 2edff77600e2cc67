#pragma once
/// @file
/// ArmSpace: the ManipulationSpace of the 7-DOF arm (docs/architecture.md), on the arm roadmap.
///
/// Move queries are mcr::findMove on the roadmap's LabeledGraph with labels from
/// arm::ArmLabels (lazy, cached per edge and mode): transit-in from home to q(from, g), a
/// transfer layer per grasp g both poses have, transit-out from q(to, g) to home; the grasp is
/// part of the search. Moves carry the joint-space waypoints of their three segments: the
/// configurations of the graph vertices along the path (rad, group joint order), consecutive
/// waypoints joined by straight joint-space motions.
///
/// Geometry of the answers (arm/arm_world.hpp): roadmap edges are valid motions of the empty
/// arm against the static obstacles inflated by the planning margin, checked at states at most
/// resolution() apart in the workspace; labels test the same states against the resting objects
/// inflated by the margin. So a move whose labels miss a pose is clear of an object at that pose
/// at every intermediate state, not only at the checked ones.
///
/// Pose-level geometry is the pool's: posesOverlap() is world::PosePool::overlap() (placement
/// cylinders), poseDistance() the planar distance of the two placements (m). reachablePoses()
/// are the poses with a grasp vertex in the roadmap component of home.
///
/// ArmSpace::load() turns a scene file into a ready space: the arm's world (scene, robot,
/// checkers, grasp sets: arm::ArmWorld), then the roadmap (pose pool, grasp IK, C-space
/// roadmap) loaded from the disk cache or built and saved there, then the extra poses of the
/// options, then the labels saved in the cache. prepareLabels() then readies the labels a policy
/// asks for before planning (computing and saving them), saveComputedLabels() keeps what the
/// searches labelled: the label lifecycle is these three calls. The cache
/// (arm/roadmap_cache.hpp) is keyed by the scene, robot and mesh files' contents and every
/// option that changes the result; a missing, corrupt or mismatched file is reported through
/// the log (on stderr when no log is given) and the environment is rebuilt.
///
/// Not thread-safe (the label cache and the search buffers are members): one ArmSpace per thread.
///
/// Errors: queries throw Error(InvalidArgument) for pose ids out of range or a move from a pose
/// to itself, Error(Mismatch) for from and to of different types; moveLabels() throws
/// Error(InvalidArgument) for waypoints of the wrong size or a grasp out of range.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rearrange/arm/arm_labels.hpp"
#include "rearrange/arm/arm_roadmap.hpp"
#include "rearrange/arm/arm_world.hpp"
#include "rearrange/arm/roadmap_cache.hpp"
#include "rearrange/core/instance.hpp"
#include "rearrange/mcr/layered_search.hpp"
#include "rearrange/mcr/move_cache.hpp"
#include "rearrange/space/manipulation_space.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange {

/// How an ArmSpace was obtained.
struct ArmSpaceInfo {
  bool fromCache = false;             ///< the roadmap was loaded from the disk cache
  double seconds = 0.0;               ///< wall time to build or load it (and precompute labels)
  std::string cacheFile;              ///< the roadmap cache file (empty without a cache)
  std::size_t labelsLoaded = 0;       ///< (edge, mode) label entries read from the cache
};

/// What ArmSpace::load() builds: world, roadmap and cache options, the extra poses to add. Which
/// labels are computed before planning is ArmSpace::prepareLabels()'s policy.
struct ArmSpaceOptions {
  arm::ArmWorldOptions world;
  arm::ArmRoadmapOptions roadmap;
  bool useCache = true;
  /// Cache directory; empty: arm::RoadmapCache::defaultDirectory().
  std::string cacheDirectory;
  /// Poses added to the pool right after the roadmap, before the cached labels are loaded
  /// (a benchmark's goals): their labels are part of the environment's label cache, in a file
  /// keyed by them too. Each must be reachable (ArmSpace::addPose()).
  std::vector<std::pair<TypeId, Eigen::Isometry3d>> poses;
  /// Progress lines (building, loading, cache reports); null: cache reports go to stderr only.
  arm::ProgressLog log;
};

/// @brief The ManipulationSpace of the arm: moves are searched on the cached arm roadmap with its
/// edge labels (docs/architecture.md, "Labels" and "MCR query").
class ArmSpace final : public ManipulationSpace {
 public:
  /// The ArmSpace of the scene at `scenePath` (see the file comment), as Scene::load gives a
  /// scene. Its info() tells whether the roadmap came from the cache and how long building or
  /// loading took. A cache directory that cannot be written is warned about once and otherwise
  /// ignored.
  /// @throws Error as arm::ArmWorld::load() and arm::buildArmRoadmap() do.
  static std::unique_ptr<ArmSpace> load(const std::string& scenePath,
                                        const ArmSpaceOptions& options = {});

  /// A space over `roadmap`, built (or loaded) for `armWorld` with `options`. `cache`, if given, is
  /// where the labels are saved and loaded, covering the edges and poses the roadmap has now.
  /// @throws Error(InvalidArgument) if roadmap is null or its graph has no home vertex.
  ArmSpace(std::shared_ptr<const arm::ArmWorld> armWorld, std::unique_ptr<arm::ArmRoadmap> roadmap,
           arm::ArmRoadmapOptions options, std::optional<arm::RoadmapCache> cache = std::nullopt);
  ~ArmSpace() override;
  ArmSpace(const ArmSpace&) = delete;
  ArmSpace& operator=(const ArmSpace&) = delete;

  // ManipulationSpace
  std::size_t poseCount() const override;
  TypeId poseType(PoseId pose) const override;
  const std::vector<PoseId>& reachablePoses(TypeId type) const override;
  bool posesOverlap(PoseId a, PoseId b) const override;
  double poseDistance(PoseId a, PoseId b) const override;
  Eigen::Vector2d posePosition(PoseId pose) const override;
  MoveResult findMove(const MoveQuery& query, const Termination& termination) override;
  /// Every straight segment between consecutive waypoints is checked as an edge would be, transit
  /// segments with the empty arm, the transfer segment holding the object of move.from's type in
  /// move.grasp. A segment joining two roadmap vertices along an edge that is not blocked in its
  /// mode (every segment of a move this space found) reads that edge's labels, computing them
  /// once if they are not cached yet; any other segment (a shortcut, a move read from a file) is
  /// checked geometrically.
  std::vector<PoseId> moveLabels(const Move& move, const std::vector<PoseId>& poses) override;
  bool motionClear(const Move& move, bool holding, const Eigen::VectorXd& qa,
                   const Eigen::VectorXd& qb, const std::vector<PoseId>& poses) override;

  /// The id of the pose of `type` at X_WO, adding it (with its grasp vertices, joined to the
  /// roadmap) if the pool does not have it. Cached labels are extended to it on their next use.
  /// @throws as arm::addRoadmapPose() (Unreachable, OffSurface, Overlap, InvalidArgument).
  PoseId addPose(TypeId type, const Eigen::Isometry3d& X_WO);
  /// The instance of `problem` in pose ids of this space, adding its poses as addPose() does.
  /// @throws Error(Mismatch) for a problem of another scene (different object types), and the
  ///         errors of addPose() (naming the problem file) for a pose that cannot be added;
  ///         Error(Unreachable) also for a pose whose grasps are not joined to home.
  Instance instance(const world::Problem& problem);

  /// The fixed part of the environment: scene, robot, checkers, grasp sets, margins.
  const arm::ArmWorld& armWorld() const { return *armWorld_; }
  const std::shared_ptr<const arm::ArmWorld>& armWorldPtr() const { return armWorld_; }
  const robot::RobotModel& robotModel() const { return armWorld_->model(); }
  const robot::PlanningGroup& planningGroup() const { return armWorld_->group(); }
  /// The collision checker with the scene's obstacles as given (for validation and replays).
  const collision::CollisionChecker& collisionChecker() const { return armWorld_->exactChecker(); }
  const world::Scene& scene() const { return armWorld_->scene(); }
  const world::PosePool& posePool() const { return roadmap_->pool; }
  const world::GraspSet& graspSet(TypeId type) const { return armWorld_->graspSet(type); }
  /// q_home (rad).
  const Eigen::VectorXd& home() const { return armWorld_->home(); }
  /// The planner's interpolation resolution: no robot or held-object point moves more than this
  /// (m) between two states it checks (ArmWorld::motionSteps()). A replay that checks more states
  /// per segment than motionSteps() checks finer than the planner did.
  double resolution() const { return armWorld_->options().resolution; }
  /// Number of straight pieces the planner checks the motion qa -> qb in.
  int motionSteps(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb) const {
    return armWorld_->motionSteps(qa, qb);
  }
  /// q(pose, grasp) and its pre-grasp, or null if the pair has no grasp configuration.
  const arm::GraspConfiguration* graspConfiguration(PoseId pose, GraspId grasp) const;
  /// How many grasps of `kind` have grasp vertices at `pose` (IK solved with a clear approach;
  /// reachablePoses() further requires one of them to be connected to home). A move needs a grasp
  /// of one class at both ends (the same grasp, for a type without symmetry); top grasps pass
  /// over the neighbours, side grasps sweep the arm through them.
  int graspCount(PoseId pose, world::GraspKind kind) const {
    const world::GraspSet& grasps = armWorld_->graspSet(poseType(pose));
    int count = 0;
    for (const roadmap::GraspVertices& g : graph().graspsAt(pose))
      count += grasps.grasp(g.grasp).kind == kind ? 1 : 0;
    return count;
  }

  const arm::ArmRoadmap& roadmap() const { return *roadmap_; }
  const roadmap::LabeledGraph& graph() const { return roadmap_->graph; }
  arm::ArmLabels& labels() { return *labels_; }
  const arm::ArmRoadmapOptions& roadmapOptions() const { return options_; }
  /// The edges and poses the label cache covers: those the space had once load() added the
  /// options' poses (problem poses added later are cached in a file of their own).
  std::size_t baseEdgeCount() const { return baseEdges_; }
  PoseId basePoseCount() const { return basePoses_; }

  const ArmSpaceInfo& info() const { return info_; }

  /// True iff the environment's labels (the edges and poses the label cache covers) are known
  /// in every mode its own poses use: loaded from the cache or computed. (A mode only added
  /// poses use, a grasp class the environment's poses lack, is left to prepareLabels().)
  bool environmentLabelled() const;
  /// How prepareLabels() readies the labels of the poses added since the label cache was set (a
  /// problem's own poses, addPose()) and of the environment before the searches start.
  enum class LabelPolicy {
    /// Load what an earlier run saved of the added poses' labels and compute nothing: the
    /// searches label what they reach (every mode of an edge at once), up to about
    /// 1 / kLazyLabelShare of the edges, then every other edge at once (setLazyLabelLimit());
    /// saveComputedLabels() keeps it.
    OnRequest,
    /// Label the added poses on every edge already labelled, and the edges their grasp vertices
    /// brought, in every mode a search can ask for: loaded from the cache where a run with the
    /// same added poses saved them (arm::RoadmapCache::saveAddedLabels(), keyed by the
    /// environment and those poses), else computed on the roadmap options' threads and saved
    /// there. Base edges never labelled stay on request.
    AddedPoses,
    /// AddedPoses, and every label of the environment (the edges and poses the label cache
    /// covers, every mode a search can ask for) not cached yet, computed in the same pass (on a
    /// new scene, each edge is walked once for the environment's poses and the added ones
    /// together) and saved to the label cache: the files two passes would write, unless the
    /// added poses bring a mode the environment's poses lack (its base edges are labelled too
    /// then). Progress lines go to the log.
    Everything,
    /// AddedPoses where environmentLabelled() and at most as many poses were added as the
    /// environment has, else OnRequest: a cached environment costs a problem its own poses only,
    /// a new one (or a problem of more poses than its environment) no pass over edges no search
    /// reaches.
    Automatic,
  };
  /// OnRequest's bound: a share of the roadmap's edges (measured on the tabletop: the Bi-RRT
  /// over pick-and-place reaches 89 % of the edges, the monotone methods and their task
  /// planners 16 %).
  static constexpr std::size_t kLazyLabelShare = 3;
  /// What prepareLabels() did: the policy applied (never Automatic) and the (edge, mode) entries
  /// loaded from the cache, computed, and written to the environment's labels file.
  struct PreparedLabels {
    LabelPolicy policy = LabelPolicy::OnRequest;
    std::size_t loaded = 0;
    std::size_t computed = 0;
    std::size_t environmentSaved = 0;
  };
  /// Readies the labels as `policy` says (progress to `log`); its wall time is added to
  /// info().seconds, the environment's precomputation.
  PreparedLabels prepareLabels(LabelPolicy policy, const arm::ProgressLog& log = nullptr);
  /// Writes every label known now to the label cache, for labels the searches computed
  /// lazily: the environment's labels file (the base edges and poses; entries another process
  /// saved there since this one loaded it are kept) and, with poses or edges added, their file.
  /// Returns the entries written to the environment's file; 0 without a cache.
  std::size_t saveComputedLabels(const arm::ProgressLog& log = nullptr);
  /// Bounds the labelling on request (arm::ArmLabels::setLazyLimit(), on the roadmap
  /// options' threads): once the searches have computed `computed` labels, about one per edge,
  /// the next label a search asks for comes with every other edge in every mode, in one
  /// parallel pass that this query's termination condition can end early (the rest is then
  /// labelled on request), so a method that reaches most of the roadmap pays the parallel pass
  /// rather than edge after edge. 0 (the default): no bound.
  void setLazyLabelLimit(std::size_t computed, arm::ProgressLog log = nullptr) {
    labels_->setLazyLimit(computed, options_.threads, std::move(log));
  }

 private:
  /// Makes `cache` the label cache, covering the edges and poses the space has now (poses added
  /// to the environment, e.g. a benchmark's goals, then belong to it; the cache's key must say
  /// so: arm::RoadmapCache::labelsKey()).
  void setLabelCache(std::optional<arm::RoadmapCache> cache);
  /// Writes the labels computed so far (for the edges and poses the label cache covers) to it.
  /// Returns the number of entries written; 0 without a cache or when the cache file cannot be
  /// written (warned once: the cache is an optimisation).
  std::size_t saveLabels() const;
  /// Loads the labels saved in the cache. Returns the number of entries loaded.
  std::size_t loadLabels();
  void checkPose(PoseId pose, const char* where) const;
  /// The labelling of prepareLabels() for `policy` (not Automatic), without the lazy bound.
  PreparedLabels labelPoses(LabelPolicy policy, const arm::ProgressLog& log);
  /// True iff poses or edges were added since the label cache was set.
  bool posesAdded() const;
  /// The cache of the added poses' labels (keyed by the environment and those poses), if the
  /// space has a label cache and posesAdded().
  std::optional<arm::RoadmapCache> addedPoseCache(const arm::ProgressLog& log) const;
  /// Recomputes reachable_ (poses with a grasp vertex in home's component).
  void updateReachable();
  /// The roadmap vertex whose configuration is exactly `q`, kInvalidId if none.
  VertexId vertexAt(const Eigen::VectorXd& q);

  std::shared_ptr<const arm::ArmWorld> armWorld_;
  std::unique_ptr<arm::ArmRoadmap> roadmap_;
  arm::ArmRoadmapOptions options_;
  std::optional<arm::RoadmapCache> cache_;
  std::unique_ptr<arm::ArmLabels> labels_;
  mcr::LayeredSearch search_;
  mcr::MoveCache answers_;  ///< cleared by addPose()
  std::vector<std::vector<PoseId>> reachable_;
  std::vector<char> poseReachable_;
  /// The roadmap's vertices by a hash of their configuration, for the first indexedVertices_.
  std::unordered_multimap<std::size_t, VertexId> vertexByConfiguration_;
  std::size_t indexedVertices_ = 0;
  std::size_t baseEdges_ = 0;
  PoseId basePoses_ = 0;
  /// The modes the environment's own poses use (ArmLabels::usedModes() when the label cache
  /// was set).
  std::vector<roadmap::LabelMode> baseModes_;
  ArmSpaceInfo info_;
};

}  // namespace rearrange
