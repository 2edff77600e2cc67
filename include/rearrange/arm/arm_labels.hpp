#pragma once
/// @file
/// ArmLabels: the arm's edge labels (docs/architecture.md, "Labels"), a CachedLabelSource computed
/// lazily per (edge, mode) for every pool pose at once.
///
/// For an edge qa -> qb and a mode (transit: the empty arm; transfer: the arm holding an object of
/// type t in grasp g, attached at X_GO = X_OG^-1, ArmWorld::heldObject()):
///   - blocked (transfer only) iff the motion is invalid with the held object: it hits a static
///     obstacle or the robot at a checked state (ArmWorld::motionValid()). The approach edges of
///     the (pose, grasp) pairs of type t and grasp g are never blocked: the object rests on its
///     support there, and the roadmap build checked them holding it (arm_roadmap.hpp);
///   - labels: the poses whose resting object (inflated by the margin, ArmWorld::restingShape())
///     collides with the arm or the held object at a checked state.
/// One interpolation pass at ArmWorld::motionSteps() gives the arm's (and held object's) AABB at
/// every state and their union, the swept AABB of the edge; a uniform grid over the poses' AABBs
/// picks the candidate poses the swept AABB overlaps, and only the states whose AABB overlaps a
/// candidate go to the CollisionChecker's batch query for those candidates alone (AABBs, then the
/// narrow phase). Most edges are far from every pose and cost the interpolation pass alone.
///
/// Poses added to the pool later (problem poses) are labelled incrementally on the next request;
/// edges added to the graph later are labelled on first request. The region an edge sweeps (the
/// union of its inflated interval AABBs) is kept per (edge, mode), so labelling new poses costs
/// nothing for the edges whose region they are outside of (most of them).
///
/// Threads: the label source itself is not thread-safe (one per thread of searches), but
/// motionLabels() is const and precompute() runs it on several threads, then stores the results.

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "rearrange/arm/arm_roadmap.hpp"
#include "rearrange/arm/arm_world.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/roadmap/label_source.hpp"
#include "rearrange/roadmap/labeled_graph.hpp"
#include "rearrange/world/pose_pool.hpp"

namespace rearrange::arm {

/// One cached (edge, mode) entry, for the disk cache.
struct LabelRecord {
  EdgeId edge = kInvalidId;
  roadmap::LabelMode mode;
  bool blocked = false;
  std::vector<PoseId> poses;
  geometry::Aabb swept;  ///< the region the motion sweeps (empty if blocked or unknown)
};

/// @brief The arm's edge labels: for each (edge, mode) the pool poses whose resting object the
/// motion hits, computed lazily or in bulk (precompute()) and cached (see the file comment).
class ArmLabels final : public roadmap::CachedLabelSource {
 public:
  /// Labels of the edges of `graph` against the poses of `pool`. The arm world, graph and pool must
  /// outlive this; the graph and pool may grow.
  ArmLabels(std::shared_ptr<const arm::ArmWorld> armWorld, const roadmap::LabeledGraph& graph,
            const world::PosePool& pool);
  ~ArmLabels() override;

  /// The poses in [firstPose, endPose), ascending, whose resting object collides with the
  /// straight joint-space motion qa -> qb in `mode`, computed geometrically (no cache). If
  /// `swept` is given it is set to a box holding every point of the arm (and held object) along
  /// the motion: a pose whose resting object's AABB misses it is not a label. Thread-safe while
  /// the pool does not grow.
  /// @throws Error(InvalidArgument) for a configuration of the wrong size, a mode of an unknown
  ///         type or grasp, or a pose range outside the pool.
  std::vector<PoseId> motionLabels(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                                   const roadmap::LabelMode& mode, PoseId firstPose, PoseId endPose,
                                   geometry::Aabb* swept = nullptr) const;
  /// motionLabels() in several modes at once, with one forward kinematics per state for all:
  /// labels[i] (and (*swept)[i]) for modes[i]. A transfer mode costs the arm's pass once plus
  /// its held object's, so labelling all modes of an edge costs little more than one.
  void motionLabels(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                    const std::vector<roadmap::LabelMode>& modes, PoseId firstPose, PoseId endPose,
                    std::vector<std::vector<PoseId>>& labels,
                    std::vector<geometry::Aabb>* swept = nullptr) const;
  /// True iff `edge` is blocked in `mode` (see the file comment); computed, not cached.
  /// Thread-safe.
  bool edgeBlocked(EdgeId edge, const roadmap::LabelMode& mode) const;
  /// edgeBlocked() in several modes at once (one forward kinematics per state for all):
  /// blocked[i] for modes[i].
  void blockedModes(EdgeId edge, const std::vector<roadmap::LabelMode>& modes,
                    std::vector<char>& blocked) const;

  /// Computes, on `threads` threads, the labels of every edge not cached yet (or not for every
  /// pool pose: then for the poses missing) in transit mode and, if `transfer`, in the transfer
  /// mode of every (type, grasp) that some pool pose has grasp vertices for. Edges before
  /// `computeFrom` are only extended where cached (to poses added since), not computed anew.
  /// A `termination` that says stop, asked between chunks of edges, ends the pass early (what it
  /// left is labelled on request). Returns the number of (edge, mode) pairs computed.
  std::size_t precompute(bool transfer, int threads, const ProgressLog& log = nullptr,
                         std::size_t computeFrom = 0,
                         const Termination& termination = Termination::never());

  /// The cached entries of edges [edgeBegin, edgeEnd) that cover poses [0, poseEnd) (or are
  /// blocked), restricted to poses [poseBegin, poseEnd): what the disk cache keeps of a run (the
  /// environment's own edges and poses with poseBegin = 0, the labels of poses added to it with
  /// poseBegin > 0).
  std::vector<LabelRecord> records(std::size_t edgeBegin, std::size_t edgeEnd, PoseId poseBegin,
                                   PoseId poseEnd) const;
  /// True iff every edge of [0, edgeEnd) is cached in `mode` covering poses [0, poses) or
  /// blocked.
  bool covers(const roadmap::LabelMode& mode, std::size_t edgeEnd, PoseId poses) const;
  /// Stores records read from the disk cache; each covers poses [0, covered). With
  /// `missingOnly`, a record of an (edge, mode) cached already is left out.
  /// @throws Error(InvalidArgument) for a record of an edge or mode out of range.
  void load(const std::vector<LabelRecord>& records, PoseId covered, bool missingOnly = false);

  /// Every label mode: transit, then transfer of each type in each of its grasp classes (named by
  /// their first grasp, world::GraspSet::graspClass(); one per grasp for a type without symmetry).
  std::vector<roadmap::LabelMode> modes() const;
  /// Transit and the transfer modes of the (type, grasp class) pairs some pool pose has grasp
  /// vertices for: the modes a search can ask for.
  const std::vector<roadmap::LabelMode>& usedModes() const;

  /// Bounds the labelling on request: once `computed` labels were computed so
  /// (labelsComputed(), about one per edge: a label computed on request labels the edge's
  /// other modes along, uncounted), the next request labels every edge in every used mode not
  /// labelled yet, in one precompute() on `threads` threads (progress to `log`), so a search
  /// that reaches most of the roadmap pays the parallel pass rather than edge after edge. The
  /// pass stops early when the termination of the request that started it says so
  /// (LabelSource::labels()); the rest is then labelled on request. 0 (the default): no bound.
  void setLazyLimit(std::size_t computed, int threads, ProgressLog log = nullptr) {
    lazyLimit_ = computed;
    lazyThreads_ = threads;
    lazyLog_ = std::move(log);
  }

 protected:
  std::size_t labeledEdgeCount() const override { return graph_.edgeCount(); }
  std::size_t labeledPoseCount() const override { return pool_.size(); }
  bool motionBlocked(EdgeId edge, const roadmap::LabelMode& mode) override;
  void computeLabels(EdgeId edge, const roadmap::LabelMode& mode, PoseId firstPose, PoseId endPose,
                     std::vector<PoseId>& labels) override;
  void beforeComputing(const Termination& termination) override;

 private:
  struct Index;
  /// The labelling of one (edge, mode): what the cache held (`covered` -1: nothing), then the
  /// result.
  struct ModeWork {
    roadmap::LabelMode mode;
    PoseId covered = -1;
    bool blocked = false;
    std::vector<PoseId> poses;
    geometry::Aabb swept;
  };
  /// The modes of `modes` whose labels of `edge` do not cover poses [0, endPose) yet.
  std::vector<ModeWork> pendingModes(EdgeId edge, const std::vector<roadmap::LabelMode>& modes,
                                     PoseId endPose);
  /// Labels `edge` in the modes of `work` up to endPose, sharing passes. Thread-safe.
  void labelEdge(EdgeId edge, std::vector<ModeWork>& work, PoseId endPose) const;
  /// Stores the results of labelEdge() in the cache.
  void store(EdgeId edge, const std::vector<ModeWork>& work, PoseId endPose);
  /// The index of poses [first, pool size): the whole pool's for first = 0, else one of the
  /// poses added since `first` (one such index is kept); rebuilt when the pool has grown.
  /// Thread-safe.
  std::shared_ptr<const Index> index(PoseId first) const;
  /// Index of a mode in swept_.
  std::size_t modeSlot(const roadmap::LabelMode& mode) const;
  /// The swept region kept for (edge, mode) (empty: not known yet).
  geometry::Aabb& sweptRegion(EdgeId edge, const roadmap::LabelMode& mode);

  std::shared_ptr<const arm::ArmWorld> armWorld_;
  const roadmap::LabeledGraph& graph_;
  const world::PosePool& pool_;
  mutable std::mutex indexMutex_;
  mutable std::shared_ptr<const Index> index_, addedIndex_;
  /// Per mode (transit, then type x grasp), per edge: the swept region.
  std::vector<std::vector<geometry::Aabb>> swept_;
  mutable std::vector<roadmap::LabelMode> usedModes_;
  mutable std::pair<std::size_t, std::size_t> usedModesFor_{0, 0};  ///< (poses, vertices)
  std::size_t lazyLimit_ = 0;
  int lazyThreads_ = 1;
  ProgressLog lazyLog_;
};

}  // namespace rearrange::arm
