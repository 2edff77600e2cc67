#pragma once
/// @file
/// Edge labels (docs/architecture.md, "Labels"): for an edge of a LabeledGraph and a motion mode,
/// the pool poses whose object, placed there, collides with the motion along the edge. Transit mode
/// is the empty arm (gripper); transfer mode is the arm holding an object of a type in a grasp, so
/// the held object sweeps along too. An edge may also be blocked outright in a mode, whatever
/// the objects (the held object would hit a static obstacle).
///
/// LabelSource is what the searches (mcr layer) read. CachedLabelSource does the caching every
/// implementation needs: labels are computed on first request per (edge, mode), for all poses at
/// once, and kept; poses appended to the pool later are labelled incrementally on the next
/// request. Implementations (the planar space's exact geometry, the arm's FCL checks) supply
/// only the three computations.
///
/// AdjacentLabels is what a search reads instead once every edge of a mode is labelled for every
/// pose (after the precomputation, or a disk cache load): the mode's labels copied into the
/// graph's adjacency order, so the labels of a vertex's edges lie side by side in memory. The
/// searches are memory-bound and a vertex's edges have scattered ids; reading them per edge
/// costs a cache miss for the entry and another for its poses (docs/architecture.md, "MCR
/// query").

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rearrange/core/error.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/roadmap/labeled_graph.hpp"
#include "rearrange/roadmap/span.hpp"

namespace rearrange::roadmap {

/// Transit (arm empty) or transfer (holding an object).
enum class MotionKind : std::uint8_t { Transit, Transfer };

/// The motion mode labels are computed for.
struct LabelMode {
  MotionKind kind = MotionKind::Transit;
  TypeId heldType = kInvalidId;  ///< transfer only: the held object's type
  /// Transfer only: the grasp holding it. The grasps of one class (world::GraspSet::graspClass():
  /// they hold a symmetric object in the same space) share labels, so a space with such classes
  /// names each mode by the first grasp of its class.
  GraspId grasp = kInvalidId;

  static LabelMode transit() { return LabelMode{}; }
  static LabelMode transfer(TypeId type, GraspId grasp) {
    return LabelMode{MotionKind::Transfer, type, grasp};
  }
  friend bool operator==(const LabelMode& a, const LabelMode& b) {
    return a.kind == b.kind && a.heldType == b.heldType && a.grasp == b.grasp;
  }
  friend bool operator!=(const LabelMode& a, const LabelMode& b) { return !(a == b); }
};

/// The labels of one edge in one mode.
struct EdgeLabels {
  bool blocked = false;  ///< the motion is invalid whatever the objects; `poses` is then empty
  Span<PoseId> poses;    ///< colliding poses, sorted ascending; valid while the source lives
};

/// @brief The labels of every edge of a graph in one mode, in the graph's adjacency order: slot
/// LabeledGraph::adjacencyBegin(v) + i holds the labels of v's i-th edge.
class AdjacentLabels {
 public:
  /// The labels of the edge in adjacency slot `slot`.
  EdgeLabels at(std::size_t slot) const {
    const Slot& s = slots_[slot];
    return EdgeLabels{s.blocked != 0, Span<PoseId>(poses_.data() + s.begin, s.size)};
  }
  std::size_t slotCount() const { return slots_.size(); }

  /// Lays out `labelsOf(edge)` (an EdgeLabels) for every slot of `graph`.
  template <typename LabelsOf>
  static std::unique_ptr<AdjacentLabels> build(const LabeledGraph& graph, LabelsOf&& labelsOf) {
    auto out = std::make_unique<AdjacentLabels>();
    out->slots_.reserve(graph.adjacencySlots());
    for (VertexId v = 0; v < static_cast<VertexId>(graph.vertexCount()); ++v)
      for (const Neighbor& n : graph.neighbors(v)) {
        const EdgeLabels labels = labelsOf(n.edge);
        out->slots_.push_back(Slot{static_cast<std::uint32_t>(out->poses_.size()),
                                   static_cast<std::uint32_t>(labels.poses.size()),
                                   labels.blocked ? 1u : 0u});
        out->poses_.insert(out->poses_.end(), labels.poses.begin(), labels.poses.end());
      }
    return out;
  }

 private:
  struct Slot {
    std::uint32_t begin;
    std::uint32_t size : 31;
    std::uint32_t blocked : 1;
  };
  std::vector<Slot> slots_;
  std::vector<PoseId> poses_;
};

/// @brief The edge labels the searches read: for an edge and a motion mode, the pool poses whose
/// object collides with the motion.
class LabelSource {
 public:
  virtual ~LabelSource() = default;
  /// The labels of `edge` in `mode`. `termination` is the asking search's: a source that labels
  /// more than the edge on such a request (ArmLabels' bulk pass once its lazy bound is reached)
  /// stops that extra work when it says so.
  /// @throws Error(InvalidArgument) for an edge or mode the source does not know.
  virtual EdgeLabels labels(EdgeId edge, const LabelMode& mode, const Termination& termination) = 0;
  /// The labels of every edge of `graph` (the graph this source labels) in `mode`, laid out in
  /// its adjacency order, if every one is known without computing anything; nullptr otherwise.
  /// The same answers as labels(); valid until the source next changes in `mode` or a later
  /// call finds the pool or the graph grown (a search takes it for one query).
  virtual const AdjacentLabels* adjacentLabels(const LabeledGraph& graph, const LabelMode& mode) {
    (void)graph;
    (void)mode;
    return nullptr;
  }
  /// Number of (edge, mode) label computations done so far (not served from a cache).
  virtual std::uint64_t labelsComputed() const = 0;
};

/// A LabelSource that computes each (edge, mode) once and caches it. Transfer modes are indexed
/// by (type, grasp) with 0 <= type < typeCount and 0 <= grasp < graspCount.
class CachedLabelSource : public LabelSource {
 public:
  /// @throws Error(InvalidArgument) if typeCount or graspCount is zero.
  CachedLabelSource(std::size_t typeCount, std::size_t graspCount)
      : typeCount_(typeCount),
        graspCount_(graspCount),
        tables_(1 + typeCount * graspCount),
        views_(tables_.size()) {
    if (typeCount == 0 || graspCount == 0)
      throw Error(ErrorKind::InvalidArgument, "CachedLabelSource",
                  "needs at least one type and one grasp");
  }

  EdgeLabels labels(EdgeId edge, const LabelMode& mode, const Termination& termination) final {
    if (edge < 0 || static_cast<std::size_t>(edge) >= labeledEdgeCount())
      throw Error(ErrorKind::InvalidArgument, "CachedLabelSource::labels",
                  "edge " + std::to_string(edge) + " out of range [0, " +
                      std::to_string(labeledEdgeCount()) + ")");
    const std::size_t m = modeIndex(mode);
    const auto poses = static_cast<PoseId>(labeledPoseCount());
    if (static_cast<std::size_t>(edge) < tables_[m].size()) {
      const Entry& known = tables_[m][edge];
      if (known.covered >= 0 && (known.blocked || known.covered >= poses))
        return EdgeLabels{known.blocked, Span<PoseId>(known.data, known.size)};
    }
    beforeComputing(
        termination);  // may label much more; references into the tables are taken after
    std::vector<Entry>& table = tables_[m];
    if (static_cast<std::size_t>(edge) >= table.size()) table.resize(labeledEdgeCount());
    Entry& entry = table[edge];
    bool counted = false;
    if (entry.covered < 0) {
      counted = true;
      ++computed_;
      changed(mode);
      entry.blocked = motionBlocked(edge, mode);
      entry.covered = 0;
    }
    if (entry.covered < poses && !entry.blocked) {
      if (!counted) {
        ++computed_;
        changed(mode);
      }
      scratch_.assign(entry.data, entry.data + entry.size);
      computeLabels(edge, mode, entry.covered, poses, scratch_);
      if (scratch_.size() != entry.size) store(entry, scratch_);
      entry.covered = poses;
    }
    return EdgeLabels{entry.blocked, Span<PoseId>(entry.data, entry.size)};
  }

  std::uint64_t labelsComputed() const final { return computed_; }

  /// Built on the first call after the mode's last change; a mode with an edge still to label
  /// is looked at again only after it changed (while a mode is labelled lazily, a query's first
  /// call scans its table up to the first edge not labelled: cheap next to labelling one).
  const AdjacentLabels* adjacentLabels(const LabeledGraph& graph, const LabelMode& mode) final {
    View& view = views_[modeIndex(mode)];
    const auto poses = static_cast<PoseId>(labeledPoseCount());
    const std::size_t edges = labeledEdgeCount();
    if (!graph.finalized() || graph.edgeCount() != edges) return nullptr;
    if (view.looked && view.graph == &graph && view.poses == poses && view.edges == edges)
      return view.labels.get();
    view = View{true, &graph, poses, edges, nullptr};
    const std::vector<Entry>& table = tables_[modeIndex(mode)];
    if (table.size() < edges) return nullptr;
    for (std::size_t e = 0; e < edges; ++e)
      if (table[e].covered < 0 || (!table[e].blocked && table[e].covered < poses)) return nullptr;
    view.labels = AdjacentLabels::build(graph, [&](EdgeId e) {
      return EdgeLabels{table[e].blocked, Span<PoseId>(table[e].data, table[e].size)};
    });
    return view.labels.get();
  }

  /// Forgets every cached label (e.g. after the geometry changed).
  void clearCache() {
    for (View& v : views_) v = View{};
    for (std::vector<Entry>& t : tables_) t.clear();
    blocks_.clear();
    blockFill_ = blockSize_ = 0;
  }

  /// What the cache holds for (edge, mode), computing nothing: the labels of poses [0, covered),
  /// with `covered` set to -1 (and nothing returned) if the pair was never computed.
  /// @throws Error(InvalidArgument) for a mode out of range.
  EdgeLabels cached(EdgeId edge, const LabelMode& mode, PoseId& covered) const {
    const std::vector<Entry>& table = tables_[modeIndex(mode)];
    covered = -1;
    if (edge < 0 || static_cast<std::size_t>(edge) >= table.size()) return {};
    const Entry& entry = table[edge];
    covered = entry.covered;
    return EdgeLabels{entry.blocked, Span<PoseId>(entry.data, entry.size)};
  }

  /// Stores labels computed elsewhere (on other threads, or read from a disk cache) for
  /// (edge, mode): `labels` are the poses among [0, covered) that collide, ascending (ignored if
  /// `blocked`). Replaces what was cached; not counted by labelsComputed(). Poses from `covered`
  /// on are labelled on the next request.
  /// @throws Error(InvalidArgument) for an edge or mode out of range or a negative `covered`.
  void preload(EdgeId edge, const LabelMode& mode, bool blocked, const std::vector<PoseId>& labels,
               PoseId covered) {
    if (edge < 0 || static_cast<std::size_t>(edge) >= labeledEdgeCount() || covered < 0)
      throw Error(ErrorKind::InvalidArgument, "CachedLabelSource::preload",
                  "edge " + std::to_string(edge) + " or coverage " + std::to_string(covered) +
                      " out of range");
    std::vector<Entry>& table = tables_[modeIndex(mode)];
    if (static_cast<std::size_t>(edge) >= table.size()) table.resize(labeledEdgeCount());
    changed(mode);
    Entry& entry = table[edge];
    entry = Entry{};
    entry.blocked = blocked;
    entry.covered = covered;
    if (!blocked && !labels.empty()) store(entry, labels);
  }

  /// Extends what the cache holds for (edge, mode) from poses [0, from) to [0, covered) with
  /// `more`, the poses among [from, covered) that collide, ascending: labels of added poses
  /// computed elsewhere. Returns false, changing nothing, unless the pair is cached covering
  /// exactly [0, from) (or is blocked, which stays so). Not counted by labelsComputed().
  bool extend(EdgeId edge, const LabelMode& mode, PoseId from, const std::vector<PoseId>& more,
              PoseId covered) {
    std::vector<Entry>& table = tables_[modeIndex(mode)];
    if (edge < 0 || static_cast<std::size_t>(edge) >= table.size()) return false;
    Entry& entry = table[edge];
    if (entry.covered < 0 || (!entry.blocked && entry.covered != from) || covered < from)
      return false;
    changed(mode);
    entry.covered = std::max(entry.covered, covered);
    if (entry.blocked || more.empty()) return true;
    scratch_.assign(entry.data, entry.data + entry.size);
    scratch_.insert(scratch_.end(), more.begin(), more.end());
    store(entry, scratch_);
    return true;
  }

 protected:
  /// Edges 0..labeledEdgeCount()-1 may be asked for.
  virtual std::size_t labeledEdgeCount() const = 0;
  /// Poses 0..labeledPoseCount()-1 are labelled.
  virtual std::size_t labeledPoseCount() const = 0;
  /// True iff the motion along `edge` in `mode` is invalid whatever the objects.
  virtual bool motionBlocked(EdgeId edge, const LabelMode& mode) = 0;
  /// Appends to `labels`, in increasing order, the poses in [firstPose, endPose) that collide
  /// with the motion along `edge` in `mode`. `labels` holds the labels of the poses before
  /// firstPose already.
  virtual void computeLabels(EdgeId edge, const LabelMode& mode, PoseId firstPose, PoseId endPose,
                             std::vector<PoseId>& labels) = 0;
  /// Called by labels() before it computes anything: an implementation may store labels in bulk
  /// here (preload()), e.g. every edge at once once many were asked for one by one, stopping
  /// when `termination` (the request's) says so. Labels it stores in a mode with an adjacency
  /// view drop that view, as any change does.
  virtual void beforeComputing(const Termination& termination) { (void)termination; }

 private:
  struct Entry {
    const PoseId* data = nullptr;
    std::uint32_t size = 0;
    PoseId covered = -1;  ///< poses [0, covered) are labelled; -1: not computed yet
    bool blocked = false;
  };

  std::size_t modeIndex(const LabelMode& mode) const {
    if (mode.kind == MotionKind::Transit) return 0;
    if (mode.heldType < 0 || static_cast<std::size_t>(mode.heldType) >= typeCount_ ||
        mode.grasp < 0 || static_cast<std::size_t>(mode.grasp) >= graspCount_)
      throw Error(ErrorKind::InvalidArgument, "CachedLabelSource::labels",
                  "transfer mode (type " + std::to_string(mode.heldType) + ", grasp " +
                      std::to_string(mode.grasp) + ") out of range");
    return 1 + static_cast<std::size_t>(mode.heldType) * graspCount_ +
           static_cast<std::size_t>(mode.grasp);
  }

  /// What adjacentLabels() built (or found incomplete) for a mode, and for which graph, pose
  /// count and edge count.
  struct View {
    bool looked = false;
    const LabeledGraph* graph = nullptr;
    PoseId poses = 0;
    std::size_t edges = 0;
    std::unique_ptr<AdjacentLabels> labels;
  };

  /// The mode's cached labels change: its adjacency view is out of date.
  void changed(const LabelMode& mode) { views_[modeIndex(mode)] = View{}; }

  /// Copies `labels` into block storage that never moves, so spans stay valid.
  void store(Entry& entry, const std::vector<PoseId>& labels) {
    if (blockFill_ + labels.size() > blockSize_) {
      blockSize_ = std::max<std::size_t>(kBlockSize, labels.size());
      blocks_.push_back(std::make_unique<PoseId[]>(blockSize_));
      blockFill_ = 0;
    }
    PoseId* out = blocks_.back().get() + blockFill_;
    std::copy(labels.begin(), labels.end(), out);
    blockFill_ += labels.size();
    entry.data = out;
    entry.size = static_cast<std::uint32_t>(labels.size());
  }

  static constexpr std::size_t kBlockSize = std::size_t{1} << 16;

  std::size_t typeCount_;
  std::size_t graspCount_;
  std::vector<std::vector<Entry>> tables_;  ///< per mode, per edge
  std::vector<View> views_;                 ///< per mode
  std::vector<std::unique_ptr<PoseId[]>> blocks_;
  std::size_t blockFill_ = 0;
  std::size_t blockSize_ = 0;
  std::vector<PoseId> scratch_;
  std::uint64_t computed_ = 0;
};

}  // namespace rearrange::roadmap
