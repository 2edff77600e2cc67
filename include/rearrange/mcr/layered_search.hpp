#pragma once
/// @file
/// LayeredSearch: the one best-first search behind every move query (docs/architecture.md, "MCR
/// query"), on a roadmap::LabeledGraph labelled by a roadmap::LabelSource (mcr/layered_query.hpp).
///
/// The search runs over layered states (layer, vertex). Each layer is a copy of the graph with
/// its own label mode (transit, or transfer of a type in a grasp class) and its own class of hard
/// poses; a transition moves a path from (layer, v) to (toLayer, v) at no cost, and a state with
/// an outgoing transition ends its layer's segment there (the path does not go on within that
/// layer). Grasp vertices are entered only as a transition or the goal, so paths never pass
/// through the grasp vertices of other poses. Single-segment queries use one layer
/// (mcr/path_search.hpp); the whole move uses transit-in, one transfer layer per grasp, and
/// transit-out (mcr/move_search.hpp).
///
/// Strategies (the paper's MCR search, after Hauser's minimum constraint removal):
/// - Feasible: A* with hard constraints only: edges whose labels hit a hard pose of the layer's
///   class, or that are blocked, are forbidden; the shortest remaining path is returned.
/// - Greedy: each state keeps the single best (|labels ∩ P|, length) reached so far.
/// - Exact: each state keeps every non-dominated (labels ∩ P, length): a label set S with length
///   g dominates (S', g') iff S ⊆ S' and g <= g'. The first goal popped minimises |labels ∩ P|,
///   then length.
/// The open list is ordered lexicographically by (a lower bound of the final |labels ∩ P|,
/// length + heuristic). The count bound is the label's count raised by the edges every way on
/// from its layer must take: an end vertex of a segment with a single edge (a grasp vertex and
/// its approach) is reached, and the next segment left, over that edge, so a completion through
/// that end holds its labels. Per layer, the union of those forced labels along each sequence of
/// segment ends to the goal is a set D; the bound of labels S is min over D of |S ∪ D|, never
/// above the count of any completion. Without it every state of a layer reachable with fewer
/// labels than the answer is expanded first (an empty arm's whole transit layer, typically). The
/// distance heuristic is the graph's distance lower bound (Euclidean and landmark,
/// LabeledGraph::distanceLowerBound) to the nearest segment end plus the remaining layers' lower
/// bounds; where a layer's ends are all grasp vertices of one pose, it is at least the graph's
/// exact distance to that pose (LabeledGraph::distancesToPose) plus the least of those bounds at
/// the ends. Both are admissible and consistent, so is their maximum. The pose bound is what
/// keeps a transit to an object from expanding a shell of states around home: a landmark bound
/// towards a vertex that is not a landmark barely tells the states at one distance from home
/// apart. labels ∩ P is a bitset over P's indices; hard poses are a membership array over the pool.
///
/// The start layer from its ends (on by default; Feasible and Greedy): when the start layer's
/// segment ends are transitions (a move's transit-in, from home to the object's grasps), that
/// layer is searched backwards, one single-layer search from each end to the start, and the
/// query goes on from those ends with each way's labels and length. Counting first, a search
/// from home expands every state of the open space it can reach with fewer labels than the
/// answer before it enters the clutter around the object; from a grasp vertex the search leaves
/// the clutter at once and heads home (the transit-out is searched that way already). Feasible
/// keeps its answer (each end's way is a shortest one). Greedy keeps one label per state in
/// either direction, so its answers are of the same kind but may differ. Exact searches
/// forwards: from the ends it would need every non-dominated way of each.
///
/// Exact keeps each state's labels in chunks of contiguous records, so the dominance scans
/// stay in cache. Buffers (per-state arrays, label records and chunks, label-set words, the
/// heap) are members reused by every query: keep one LayeredSearch per thread and pass it to the
/// queries. The termination condition is checked every kTerminationInterval expansions and after
/// every edge label computed (a label source computes each on first use, at a far higher cost).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "rearrange/core/error.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/mcr/layered_query.hpp"
#include "rearrange/roadmap/label_source.hpp"
#include "rearrange/roadmap/labeled_graph.hpp"

namespace rearrange::mcr {

/// @brief A* over (layer, vertex) states with hard poses, minimising the labels ∩ P greedily or
/// exactly or finding the shortest feasible path (Strategy). Keeps its buffers between queries,
/// so one instance serves every query of a thread; not thread-safe.
class LayeredSearch {
 public:
  static constexpr std::uint64_t kTerminationInterval = 256;

  /// Whether the distance heuristic also uses the graph's per-pose distances
  /// (LabeledGraph::distancesToPose; on by default). Both ways are admissible and consistent,
  /// so Feasible and Exact answers keep their length and labels; off, the search is the one
  /// with landmark bounds alone (for comparisons).
  void setPoseDistanceBounds(bool on) { poseDistanceBounds_ = on; }
  /// Whether Feasible and Greedy search a start layer that ends in transitions backwards, from
  /// those ends to the start (see the file comment; on by default). Off, every query is searched
  /// forwards from its start (for comparisons).
  void setStartLayerFromItsEnds(bool on) { startLayerFromItsEnds_ = on; }

  /// Runs `query` on `graph` with labels from `source`.
  /// @throws Error(InvalidArgument) if the graph is not finalized, the query has no layer, a
  ///         layer, vertex or hard class is out of range, or a transition does not go to a
  ///         later layer or repeats a state.
  LayeredResult search(const roadmap::LabeledGraph& graph, roadmap::LabelSource& source,
                       const LayeredQuery& query, Strategy strategy,
                       const Termination& termination) {
    const std::uint64_t labelsBefore = source.labelsComputed();
    LayeredResult result;
    if (startLayerFromItsEnds_ && strategy != Strategy::Exact && endsInTransitions(query)) {
      // Whether any segment end can be reached (not when every approach to the goal is hard) is
      // known before any way is searched.
      if (anEndReachable(graph, source, query, strategy, termination)) {
        const std::vector<Way> ways =
            startLayerWays(graph, source, query, strategy, termination, result);
        if (!result.stopped) pass(graph, source, query, strategy, termination, result, &ways);
      }
    } else {
      pass(graph, source, query, strategy, termination, result, nullptr);
    }
    result.counters.queries = 1;
    result.counters.labelsComputed = source.labelsComputed() - labelsBefore;
    return result;
  }

 private:
  static constexpr int kNoExit = -2;
  static constexpr int kGoalExit = -1;
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  struct StateInfo {
    std::uint32_t stamp = 0;
    std::int32_t slot = -1;  ///< Greedy: the best label; Exact: first chunk of the state's labels
    std::int32_t exit = kNoExit;
    bool closed = false;
    bool hasHeuristic = false;
    double heuristic = 0.0;
  };
  struct Label {
    std::int32_t state;
    std::int32_t parent;
    std::int32_t set;    ///< index of the label set (words set * words_ ..)
    std::int32_t count;  ///< |set|
    EdgeId edge;
    double g;
    bool dead;
  };
  /// Exact: a state's labels live in chunks of contiguous records (cache-friendly dominance
  /// scans); the record repeats what the scan compares, with the first word of the label set.
  struct Record {
    std::int32_t label;  ///< -1 once dominated
    std::int32_t count;
    double g;
    std::uint64_t word0;
  };
  static constexpr int kChunkRecords = 8;
  struct Chunk {
    Record records[kChunkRecords];
    std::int32_t next;
    std::int32_t size;
  };
  struct HeapEntry {
    std::int32_t count;  ///< the lower bound of the final count
    double f;
    std::int32_t label;
  };
  struct HeapGreater {
    bool operator()(const HeapEntry& a, const HeapEntry& b) const {
      if (a.count != b.count) return a.count > b.count;
      if (a.f != b.f) return a.f > b.f;
      return a.label > b.label;
    }
  };
  struct Exit {
    VertexId vertex;
    double value;  ///< lower bound on the cost from this exit to the goal
  };
  /// A way through the start layer found backwards: from the transition's vertex to the start.
  struct Way {
    LayerTransition transition;
    LayeredResult path;
  };

  /// True iff the start layer has transitions and not the goal: its ways end at those.
  static bool endsInTransitions(const LayeredQuery& query) {
    if (query.goalLayer == query.startLayer) return false;
    for (const LayerTransition& t : query.transitions)
      if (t.layer == query.startLayer) return true;
    return false;
  }

  /// False if no way through the layers reaches the goal past the edges it must take
  /// (forcedSets()).
  bool anEndReachable(const roadmap::LabeledGraph& graph, roadmap::LabelSource& source,
                      const LayeredQuery& query, Strategy strategy,
                      const Termination& termination) {
    bool reachable = false;
    prepared(graph, source, query, strategy,
             [&] { reachable = forcedSets(graph, source, query, termination); });
    return reachable;
  }

  /// One single-layer search per transition out of the start layer, from its vertex back to the
  /// start; the ways found. Sets result.stopped (and counts the expansions) if one is stopped.
  std::vector<Way> startLayerWays(const roadmap::LabeledGraph& graph, roadmap::LabelSource& source,
                                  const LayeredQuery& query, Strategy strategy,
                                  const Termination& termination, LayeredResult& result) {
    LayeredQuery back;  // anEndReachable() has checked the query's layers and states
    back.layers.push_back(query.layers[static_cast<std::size_t>(query.startLayer)]);
    back.goal = query.start;
    back.hard = query.hard;
    back.soft = query.soft;
    std::vector<Way> ways;
    for (const LayerTransition& t : query.transitions) {
      if (t.layer != query.startLayer) continue;
      back.start = t.vertex;
      Way way{t, {}};
      pass(graph, source, back, strategy, termination, way.path, nullptr);
      result.counters.nodesExpanded += way.path.counters.nodesExpanded;
      if (way.path.stopped) {
        result.stopped = true;
        break;
      }
      if (way.path.found) ways.push_back(std::move(way));
    }
    return ways;
  }

  void setup(const roadmap::LabeledGraph& graph, roadmap::LabelSource& source,
             const LayeredQuery& query, Strategy strategy) {
    const char* where = "LayeredSearch";
    if (!graph.finalized())
      throw Error(ErrorKind::InvalidArgument, where, "the graph is not finalized");
    const int layerCount = static_cast<int>(query.layers.size());
    if (layerCount == 0) throw Error(ErrorKind::InvalidArgument, where, "the query has no layer");
    const auto vertexCount = static_cast<VertexId>(graph.vertexCount());
    auto checkState = [&](int layer, VertexId v, const char* what) {
      if (layer < 0 || layer >= layerCount || v < 0 || v >= vertexCount)
        throw Error(ErrorKind::InvalidArgument, where,
                    std::string(what) + " (layer " + std::to_string(layer) + ", vertex " +
                        std::to_string(v) + ") out of range");
    };
    checkState(query.startLayer, query.start, "start");
    checkState(query.goalLayer, query.goal, "goal");
    for (const SearchLayer& layer : query.layers)
      if (layer.hardClass < 0 || layer.hardClass > 7)
        throw Error(ErrorKind::InvalidArgument, where,
                    "hard class " + std::to_string(layer.hardClass) + " out of range [0, 7]");

    // Layers whose mode is labelled throughout read their labels in adjacency order. Asked
    // before the pose maps are filled: the source may throw (an unknown mode).
    layerLabels_.clear();
    for (const SearchLayer& layer : query.layers)
      layerLabels_.push_back(source.adjacentLabels(graph, layer.mode));

    vertexCount_ = vertexCount;
    const std::size_t stateCount =
        static_cast<std::size_t>(layerCount) * static_cast<std::size_t>(vertexCount);
    if (states_.size() < stateCount) states_.resize(stateCount);
    if (++stamp_ == 0) {
      for (StateInfo& s : states_) s.stamp = 0;
      stamp_ = 1;
    }

    // Segment ends.
    touch(stateOf(query.goalLayer, query.goal)).exit = kGoalExit;
    for (const LayerTransition& t : query.transitions) {
      checkState(t.layer, t.vertex, "transition");
      if (t.toLayer <= t.layer || t.toLayer >= layerCount)
        throw Error(ErrorKind::InvalidArgument, where,
                    "transition from layer " + std::to_string(t.layer) + " to layer " +
                        std::to_string(t.toLayer) + " (must go to a later layer)");
      StateInfo& s = touch(stateOf(t.layer, t.vertex));
      if (s.exit != kNoExit)
        throw Error(ErrorKind::InvalidArgument, where,
                    "two segment ends at (layer " + std::to_string(t.layer) + ", vertex " +
                        std::to_string(t.vertex) + ")");
      s.exit = t.toLayer;
    }

    // Heuristic: per layer, its segment ends with a lower bound of the cost from there to the
    // goal. Transitions go to later layers, so layers are done from the last one back.
    exitBegin_.assign(static_cast<std::size_t>(layerCount) + 1, 0);
    for (const LayerTransition& t : query.transitions)
      ++exitBegin_[static_cast<std::size_t>(t.layer) + 1];
    ++exitBegin_[static_cast<std::size_t>(query.goalLayer) + 1];
    for (int l = 0; l < layerCount; ++l) exitBegin_[l + 1] += exitBegin_[l];
    exits_.resize(exitBegin_.back());
    exitFill_.assign(exitBegin_.begin(), exitBegin_.end() - 1);
    exits_[exitFill_[query.goalLayer]++] = Exit{query.goal, 0.0};
    layerField_.assign(static_cast<std::size_t>(layerCount), nullptr);
    layerFieldValue_.assign(static_cast<std::size_t>(layerCount), 0.0);
    for (int l = layerCount - 1; l >= 0; --l) {
      for (const LayerTransition& t : query.transitions)
        if (t.layer == l)
          exits_[exitFill_[l]++] = Exit{t.vertex, heuristic(graph, t.toLayer, t.vertex)};
      if (poseDistanceBounds_) poseField(graph, l);
    }

    // Pose maps.
    PoseId maxPose = -1;
    for (const HardPose& h : query.hard) maxPose = std::max(maxPose, h.pose);
    if (strategy != Strategy::Feasible)
      for (PoseId p : query.soft) maxPose = std::max(maxPose, p);
    if (maxPose >= 0 && static_cast<std::size_t>(maxPose) >= hardMask_.size()) {
      hardMask_.resize(static_cast<std::size_t>(maxPose) + 1, 0);
      softIndex_.resize(static_cast<std::size_t>(maxPose) + 1, -1);
    }
    for (const HardPose& h : query.hard)
      if (h.pose >= 0) hardMask_[h.pose] |= h.classes;
    softPoses_.clear();
    if (strategy != Strategy::Feasible)
      for (PoseId p : query.soft)
        if (p >= 0 && softIndex_[p] < 0) {
          softIndex_[p] = static_cast<std::int32_t>(softPoses_.size());
          softPoses_.push_back(p);
        }
    words_ = (softPoses_.size() + 63) / 64;
    edgeSet_.assign(words_, 0);

    labels_.clear();
    chunks_.clear();
    sets_.assign(words_, 0);  // set 0: the empty set
    heap_.clear();
  }

  /// The search, from the start or (`ways`) from the ends of the start layer's ways.
  void pass(const roadmap::LabeledGraph& graph, roadmap::LabelSource& source,
            const LayeredQuery& query, Strategy strategy, const Termination& termination,
            LayeredResult& result, const std::vector<Way>* ways) {
    prepared(graph, source, query, strategy,
             [&] { run(graph, source, query, strategy, termination, result, ways); });
  }

  /// Runs `work` on `query` set up; the pose maps and layer views are cleared afterwards
  /// whatever happens.
  template <typename Work>
  void prepared(const roadmap::LabeledGraph& graph, roadmap::LabelSource& source,
                const LayeredQuery& query, Strategy strategy, Work&& work) {
    setup(graph, source, query, strategy);
    try {
      work();
    } catch (...) {
      resetPoseMaps(query);
      throw;
    }
    resetPoseMaps(query);
  }

  void resetPoseMaps(const LayeredQuery& query) {
    layerLabels_.clear();  // valid only while the query runs
    for (const HardPose& h : query.hard)
      if (h.pose >= 0) hardMask_[h.pose] = 0;
    for (PoseId p : softPoses_) softIndex_[p] = -1;
  }

  void run(const roadmap::LabeledGraph& graph, roadmap::LabelSource& source,
           const LayeredQuery& query, Strategy strategy, const Termination& termination,
           LayeredResult& result, const std::vector<Way>* ways) {
    const bool exact = strategy == Strategy::Exact;
    if (!forcedSets(graph, source, query, termination)) return;  // no segment end can be reached
    if (ways) {
      for (const Way& way : *ways) seed(graph, query, way);
    } else {
      relax(stateOf(query.startLayer, query.start), -1, kInvalidId, 0, 0, 0.0,
            heuristic(graph, query.startLayer, query.start), exact);
    }
    std::uint64_t expanded = 0;
    std::uint64_t labelsSeen = source.labelsComputed();
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), HeapGreater());
      const std::int32_t id = heap_.back().label;
      heap_.pop_back();
      if (labels_[id].dead) continue;
      const std::int32_t state = labels_[id].state;
      StateInfo& info = states_[state];
      if (!exact) {
        if (info.closed) continue;
        info.closed = true;
      }
      if (++expanded % kTerminationInterval == 0 && termination.shouldStop()) {
        result.stopped = true;
        break;
      }
      const int layer = static_cast<int>(state / vertexCount_);
      const VertexId v = static_cast<VertexId>(state % vertexCount_);
      if (info.exit == kGoalExit) {
        reconstruct(id, result);
        break;
      }
      const Label parent = labels_[id];
      if (info.exit >= 0) {
        relax(stateOf(info.exit, v), id, kInvalidId, parent.set, parent.count, parent.g,
              heuristic(graph, info.exit, v), exact);
        continue;
      }
      const roadmap::LabelMode& mode = query.layers[layer].mode;
      const auto classBit = static_cast<std::uint8_t>(1u << query.layers[layer].hardClass);
      const roadmap::AdjacentLabels* adjacent = layerLabels_[static_cast<std::size_t>(layer)];
      const roadmap::Span<roadmap::Neighbor> neighbors = graph.neighbors(v);
      const std::size_t firstSlot = graph.adjacencyBegin(v);
      for (std::size_t i = 0; i < neighbors.size(); ++i) {
        const roadmap::Neighbor& n = neighbors[i];
        const std::int32_t child = stateOf(layer, n.vertex);
        StateInfo& childInfo = touch(child);
        if (childInfo.exit == kNoExit && graph.kind(n.vertex) == roadmap::VertexKind::Grasp)
          continue;
        if (!exact && childInfo.closed) continue;
        const double h = heuristic(graph, layer, n.vertex);
        if (h == kInf) continue;
        roadmap::EdgeLabels edgeLabels;
        if (adjacent) {
          edgeLabels = adjacent->at(firstSlot + i);
        } else {
          edgeLabels = source.labels(n.edge, mode, termination);
          // An edge's first labels cost far more than many expansions (collision checks along
          // it), so the limit is checked after each one as well.
          if (source.labelsComputed() != labelsSeen) {
            labelsSeen = source.labelsComputed();
            if (termination.shouldStop()) {
              result.stopped = true;
              result.counters.nodesExpanded += expanded;
              return;
            }
          }
        }
        if (edgeLabels.blocked) continue;
        bool forbidden = false, soft = false;
        for (PoseId p : edgeLabels.poses) {
          if (static_cast<std::size_t>(p) >= hardMask_.size()) continue;
          if (hardMask_[p] & classBit) {
            forbidden = true;
            break;
          }
          const std::int32_t bit = softIndex_[p];
          if (bit >= 0) {
            if (!soft) std::fill(edgeSet_.begin(), edgeSet_.end(), 0);
            soft = true;
            edgeSet_[bit >> 6] |= std::uint64_t{1} << (bit & 63);
          }
        }
        if (forbidden) continue;
        std::int32_t set = parent.set, count = parent.count;
        if (soft) {
          const std::uint64_t* ps = setWords(parent.set);
          count = 0;
          for (std::size_t w = 0; w < words_; ++w) {
            edgeSet_[w] |= ps[w];
            count += popcount(edgeSet_[w]);
          }
          if (count != parent.count) set = -1;  // a new set, held in edgeSet_
        }
        relax(child, id, n.edge, set, count, parent.g + graph.edgeCost(n.edge), h, exact);
      }
    }
    result.counters.nodesExpanded += expanded;
  }

  /// Queues the state after `way`'s transition with the way's labels and length; the way's
  /// states, start first, become its chain of parents (never queued), so the path found reads
  /// from the start.
  void seed(const roadmap::LabeledGraph& graph, const LayeredQuery& query, const Way& way) {
    const std::vector<PathStep>& back = way.path.steps;  // the transition's vertex first
    std::int32_t parent = -1;
    for (std::size_t i = back.size(); i-- > 0;) {
      const EdgeId edge = i + 1 < back.size() ? back[i + 1].edge : kInvalidId;
      labels_.push_back(
          Label{stateOf(query.startLayer, back[i].vertex), parent, 0, 0, edge, 0.0, true});
      parent = static_cast<std::int32_t>(labels_.size() - 1);
    }
    std::fill(edgeSet_.begin(), edgeSet_.end(), 0);
    for (PoseId p : way.path.labels) {
      const std::int32_t bit = softIndex_[p];
      edgeSet_[bit >> 6] |= std::uint64_t{1} << (bit & 63);
    }
    const LayerTransition& t = way.transition;
    relax(stateOf(t.toLayer, t.vertex), parent, kInvalidId, way.path.labels.empty() ? 0 : -1,
          static_cast<std::int32_t>(way.path.labels.size()), way.path.length,
          heuristic(graph, t.toLayer, t.vertex), false);
  }

  /// Adds to `set` the soft labels of the edge a path must take in `layer` to arrive at `v`
  /// (`arriving`) or to leave it: v's only edge, unless v has several or the path may be at v in
  /// the layer without it (v is an entry of the layer, for arriving, or an end of its segment,
  /// for leaving). False if that edge is blocked or hits a hard pose of the layer.
  bool forcedEdge(const roadmap::LabeledGraph& graph, roadmap::LabelSource& source,
                  const LayeredQuery& query, int layer, VertexId v, bool arriving,
                  const Termination& termination, std::vector<std::uint64_t>& set) {
    const roadmap::Span<roadmap::Neighbor> adjacent = graph.neighbors(v);
    if (adjacent.size() != 1) return true;
    if (arriving ? isEntry(query, layer, v) : states_[stateOf(layer, v)].exit != kNoExit)
      return true;
    const roadmap::EdgeLabels labels =
        source.labels(adjacent[0].edge, query.layers[layer].mode, termination);
    if (labels.blocked) return false;
    const auto classBit = static_cast<std::uint8_t>(1u << query.layers[layer].hardClass);
    for (PoseId p : labels.poses) {
      if (static_cast<std::size_t>(p) >= hardMask_.size()) continue;
      if (hardMask_[p] & classBit) return false;
      if (const std::int32_t bit = softIndex_[p]; bit >= 0)
        set[bit >> 6] |= std::uint64_t{1} << (bit & 63);
    }
    return true;
  }

  /// True iff a path may be in `layer` at v without an edge of that layer: the start, or the
  /// end of a transition into the layer.
  static bool isEntry(const LayeredQuery& query, int layer, VertexId v) {
    if (layer == query.startLayer && v == query.start) return true;
    for (const LayerTransition& t : query.transitions)
      if (t.toLayer == layer && t.vertex == v) return true;
    return false;
  }

  /// Fills forced_ (see the file comment): per layer, the label sets D of the ways to the goal,
  /// none a superset of another. False if the start's layer has no way to the goal open.
  bool forcedSets(const roadmap::LabeledGraph& graph, roadmap::LabelSource& source,
                  const LayeredQuery& query, const Termination& termination) {
    const int layerCount = static_cast<int>(query.layers.size());
    forced_.assign(static_cast<std::size_t>(layerCount), {});
    std::vector<std::uint64_t> through(words_);
    auto add = [&](std::vector<std::vector<std::uint64_t>>& sets,
                   const std::vector<std::uint64_t>& d) {
      for (const auto& other : sets)
        if (subset(other.data(), d.data())) return;
      sets.erase(std::remove_if(sets.begin(), sets.end(),
                                [&](const std::vector<std::uint64_t>& other) {
                                  return subset(d.data(), other.data());
                                }),
                 sets.end());
      sets.push_back(d);
    };
    // Transitions go to later layers: from the last layer back.
    for (int l = layerCount - 1; l >= 0; --l) {
      std::vector<std::vector<std::uint64_t>>& sets = forced_[static_cast<std::size_t>(l)];
      if (l == query.goalLayer) {
        std::fill(through.begin(), through.end(), 0);
        if (forcedEdge(graph, source, query, l, query.goal, true, termination, through))
          add(sets, through);
      }
      for (const LayerTransition& t : query.transitions) {
        if (t.layer != l) continue;
        std::fill(through.begin(), through.end(), 0);
        // The edge into t.vertex in this layer, and the one out of it in the next.
        if (!forcedEdge(graph, source, query, l, t.vertex, true, termination, through) ||
            !forcedEdge(graph, source, query, t.toLayer, t.vertex, false, termination, through))
          continue;
        for (const std::vector<std::uint64_t>& next :
             forced_[static_cast<std::size_t>(t.toLayer)]) {
          std::vector<std::uint64_t> d = through;
          for (std::size_t w = 0; w < words_; ++w) d[w] |= next[w];
          add(sets, d);
        }
      }
    }
    return !forced_[static_cast<std::size_t>(query.startLayer)].empty();
  }

  /// The lower bound of the final count of labels `set` in `layer` (see the file comment).
  std::int32_t countBound(int layer, const std::uint64_t* set, std::int32_t count) const {
    const auto& sets = forced_[static_cast<std::size_t>(layer)];
    std::int32_t best = std::numeric_limits<std::int32_t>::max();
    if (words_ == 0) return sets.empty() ? best : count;
    for (const std::vector<std::uint64_t>& d : sets) {
      std::int32_t c = 0;
      for (std::size_t w = 0; w < words_; ++w) c += popcount(set[w] | d[w]);
      best = std::min(best, c);
    }
    return best;
  }

  /// Offers a label (set index, or -1 for the set in edgeSet_) at `state`.
  void relax(std::int32_t state, std::int32_t parent, EdgeId edge, std::int32_t set,
             std::int32_t count, double g, double h, bool exact) {
    StateInfo& info = touch(state);
    const std::uint64_t* cand = set >= 0 ? setWords(set) : edgeSet_.data();
    const std::uint64_t cand0 = words_ > 0 ? cand[0] : 0;
    if (!exact) {
      if (info.slot >= 0) {
        Label& best = labels_[info.slot];
        if (best.count < count || (best.count == count && best.g <= g)) return;
        best.dead = true;
      }
    } else {
      for (std::int32_t c = info.slot; c >= 0; c = chunks_[c].next) {
        Chunk& chunk = chunks_[c];
        for (int i = 0; i < chunk.size; ++i) {
          Record& other = chunk.records[i];
          if (other.label < 0) continue;
          // word0 decides the subset test when the sets have one word.
          if (other.count <= count && other.g <= g && !(other.word0 & ~cand0) &&
              (words_ <= 1 || subset(setWords(labels_[other.label].set), cand)))
            return;
          if (count <= other.count && g <= other.g && !(cand0 & ~other.word0) &&
              (words_ <= 1 || subset(cand, setWords(labels_[other.label].set)))) {
            labels_[other.label].dead = true;
            other.label = -1;
          }
        }
      }
    }
    if (set < 0) {
      set = static_cast<std::int32_t>(sets_.size() / std::max<std::size_t>(words_, 1));
      sets_.insert(sets_.end(), edgeSet_.begin(), edgeSet_.end());
    }
    const auto id = static_cast<std::int32_t>(labels_.size());
    labels_.push_back(Label{state, parent, set, count, edge, g, false});
    if (!exact) {
      info.slot = id;
    } else {
      if (info.slot < 0 || chunks_[info.slot].size == kChunkRecords) {
        chunks_.push_back(Chunk{{}, info.slot, 0});
        info.slot = static_cast<std::int32_t>(chunks_.size() - 1);
      }
      Chunk& chunk = chunks_[info.slot];
      chunk.records[chunk.size++] = Record{id, count, g, cand0};
    }
    // A layer with no way to the goal has no sets: its states are not queued.
    const std::int32_t bound = countBound(static_cast<int>(state / vertexCount_), cand, count);
    if (bound == std::numeric_limits<std::int32_t>::max()) return;
    heap_.push_back(HeapEntry{bound, g + h, id});
    std::push_heap(heap_.begin(), heap_.end(), HeapGreater());
  }

  void reconstruct(std::int32_t id, LayeredResult& result) const {
    const Label& goal = labels_[id];
    result.found = true;
    result.length = goal.g;
    for (std::int32_t l = id; l >= 0; l = labels_[l].parent) {
      const Label& label = labels_[l];
      result.steps.push_back(PathStep{static_cast<int>(label.state / vertexCount_),
                                      static_cast<VertexId>(label.state % vertexCount_),
                                      label.edge});
    }
    std::reverse(result.steps.begin(), result.steps.end());
    const std::uint64_t* words = setWords(goal.set);
    for (std::size_t i = 0; i < softPoses_.size(); ++i)
      if (words[i >> 6] >> (i & 63) & 1u) result.labels.push_back(softPoses_[i]);
    std::sort(result.labels.begin(), result.labels.end());
  }

  /// If every segment end of `layer` is a grasp vertex of one pose (a move's transit to its
  /// object, its transfer to the goal), the pose's distances and the least cost on from those
  /// ends become the layer's second bound (see the file comment).
  void poseField(const roadmap::LabeledGraph& graph, int layer) {
    const std::size_t begin = exitBegin_[layer], end = exitBegin_[layer + 1];
    if (begin == end || graph.kind(exits_[begin].vertex) != roadmap::VertexKind::Grasp) return;
    const PoseId pose = graph.vertexPose(exits_[begin].vertex);
    double least = kInf;
    for (std::size_t e = begin; e < end; ++e) {
      if (graph.kind(exits_[e].vertex) != roadmap::VertexKind::Grasp ||
          graph.vertexPose(exits_[e].vertex) != pose)
        return;
      least = std::min(least, exits_[e].value);
    }
    layerField_[static_cast<std::size_t>(layer)] = graph.distancesToPose(pose);
    layerFieldValue_[static_cast<std::size_t>(layer)] = least;
  }

  /// Lower bound on the cost from (layer, v) to the goal; infinite if the layer has no end.
  double heuristic(const roadmap::LabeledGraph& graph, int layer, VertexId v) {
    StateInfo& info = touch(stateOf(layer, v));
    if (!info.hasHeuristic) {
      double best = kInf;
      for (std::size_t e = exitBegin_[layer]; e < exitBegin_[layer + 1]; ++e)
        best = std::min(best, graph.distanceLowerBound(v, exits_[e].vertex) + exits_[e].value);
      if (const std::vector<double>* field = layerField_[static_cast<std::size_t>(layer)])
        best = std::max(best, (*field)[static_cast<std::size_t>(v)] +
                                  layerFieldValue_[static_cast<std::size_t>(layer)]);
      info.heuristic = best;
      info.hasHeuristic = true;
    }
    return info.heuristic;
  }

  std::int32_t stateOf(int layer, VertexId v) const {
    return static_cast<std::int32_t>(layer) * vertexCount_ + v;
  }

  /// The state's info, reset first if this query has not touched it yet.
  StateInfo& touch(std::int32_t state) {
    StateInfo& s = states_[state];
    if (s.stamp != stamp_) s = StateInfo{stamp_, -1, kNoExit, false, false, 0.0};
    return s;
  }

  const std::uint64_t* setWords(std::int32_t set) const {
    return sets_.data() + static_cast<std::size_t>(set) * words_;
  }
  bool subset(const std::uint64_t* a, const std::uint64_t* b) const {
    for (std::size_t w = 0; w < words_; ++w)
      if (a[w] & ~b[w]) return false;
    return true;
  }
  static std::int32_t popcount(std::uint64_t x) { return __builtin_popcountll(x); }

  std::int32_t vertexCount_ = 0;
  std::uint32_t stamp_ = 0;
  std::vector<StateInfo> states_;
  std::vector<Exit> exits_;
  std::vector<std::size_t> exitBegin_, exitFill_;
  bool poseDistanceBounds_ = true;
  bool startLayerFromItsEnds_ = true;
  /// Per layer, the distances to the pose of its segment ends, or nullptr (poseField()), and
  /// the least cost on from those ends.
  std::vector<const std::vector<double>*> layerField_;
  std::vector<double> layerFieldValue_;
  std::vector<std::uint8_t> hardMask_;
  std::vector<std::int32_t> softIndex_;
  std::vector<PoseId> softPoses_;
  std::size_t words_ = 0;
  std::vector<std::uint64_t> edgeSet_;
  std::vector<Label> labels_;
  std::vector<Chunk> chunks_;
  std::vector<std::uint64_t> sets_;
  std::vector<HeapEntry> heap_;
  /// Per layer of the query, its labels in adjacency order, or nullptr: read from the source.
  std::vector<const roadmap::AdjacentLabels*> layerLabels_;
  /// Per layer, the forced label sets D of its ways to the goal (words_ words each).
  std::vector<std::vector<std::vector<std::uint64_t>>> forced_;
};

}  // namespace rearrange::mcr
