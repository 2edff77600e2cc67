#pragma once
/// @file
/// The whole-move search of docs/architecture.md ("MCR query"): one search over the layered graph
///   transit-in  (home -> q(from, g), arm empty),
///   transfer c  (q(from, g) -> q(to, g'), holding an object of heldType in grasp g; one layer per
///                grasp class c that both poses have, g and g' of class c),
///   transit-out (q(to, g') -> home, arm empty),
/// so the grasp is part of the search state and the union of the three segments' labels is
/// minimised jointly (Strategy::Greedy / Exact), or the shortest move avoiding the hard poses is
/// found (Strategy::Feasible, the feasible query). The moved object's own pose `from` is a hard
/// obstacle for transit-in and `to` for transit-out; during transfer `from` is not an obstacle
/// (the object is carried from there), even if it is listed in `hard`. Paths never pass through
/// grasp vertices of other poses. A grasp class is one grasp (g' = g) unless the query names
/// classes: grasps of an axisymmetric object that differ by a rotation about its axis hold it in
/// the same space, so one transfer layer, labelled in the class's mode, starts at every grasp
/// vertex of `from` of the class and ends at every one of `to` (a regrasp). Both the arm and the
/// planar space answer move queries with this function; they supply only the graph and the labels.

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/core/counters.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/mcr/layered_search.hpp"
#include "rearrange/roadmap/label_source.hpp"
#include "rearrange/roadmap/labeled_graph.hpp"

namespace rearrange::mcr {

/// A move of `object` from pose `from` to pose `to`: the one request every layer passes on, from
/// the primitives through ManipulationSpace to findMove().
struct MoveQuery {
  ObjectId object = kInvalidId;
  PoseId from = kInvalidId;
  PoseId to = kInvalidId;
  /// Poses whose objects the move must not touch (the current poses of the other objects).
  std::vector<PoseId> hard;
  /// Poses whose collisions an MCR query counts and minimises (αI and αF of the others).
  /// Ignored by Strategy::Feasible.
  std::vector<PoseId> soft;
  /// Feasible: the shortest move avoiding `hard`; Greedy or Exact: the move minimising
  /// |labels ∩ soft|, then length, avoiding `hard`.
  Strategy strategy = Strategy::Feasible;

  /// This query with `s` as its strategy.
  MoveQuery with(Strategy s) const {
    MoveQuery q = *this;
    q.strategy = s;
    return q;
  }
};

/// The answer to a MoveQuery.
struct MoveResult : SearchOutcome {
  Move move;  ///< object, from, to, both grasps and the waypoints, when found
};

/// Hard classes of the three kinds of layer.
inline constexpr int kTransitInClass = 0;
inline constexpr int kTransferClass = 1;
inline constexpr int kTransitOutClass = 2;

/// Searches the move of `query` for an object of `heldType` (which selects the transfer labels)
/// whose grasps fall in the classes `graspClass` (world::GraspSet::graspClasses(), by grasp id;
/// empty: every grasp is its own class, no regrasp), and returns it with the configurations of
/// its path's vertices as waypoints. The caller has checked the query's poses.
/// @throws Error(InvalidArgument) if the graph has no home vertex or from == to, and as
///         LayeredSearch::search does.
inline MoveResult findMove(LayeredSearch& search, const roadmap::LabeledGraph& graph,
                           roadmap::LabelSource& source, const MoveQuery& query, TypeId heldType,
                           const std::vector<GraspId>& graspClass,
                           const Termination& termination = Termination::never()) {
  if (graph.home() == kInvalidId)
    throw Error(ErrorKind::InvalidArgument, "findMove", "the graph has no home vertex");
  if (query.from == query.to)
    throw Error(ErrorKind::InvalidArgument, "findMove",
                "a move from pose " + std::to_string(query.from) + " to itself");
  MoveResult out;
  out.counters.queries = 1;

  // The grasp classes both poses have, each a transfer layer entered at every grasp vertex of
  // `from` of the class and left at every one of `to`.
  const auto classOf = [&](GraspId g) {
    if (graspClass.empty()) return g;
    if (g < 0 || static_cast<std::size_t>(g) >= graspClass.size())
      throw Error(ErrorKind::InvalidArgument, "findMove",
                  "grasp " + std::to_string(g) + " has no class (" +
                      std::to_string(graspClass.size()) + " are named)");
    return graspClass[static_cast<std::size_t>(g)];
  };
  const roadmap::Span<roadmap::GraspVertices> atFrom = graph.graspsAt(query.from);
  const roadmap::Span<roadmap::GraspVertices> atTo = graph.graspsAt(query.to);
  std::vector<GraspId> classes;  // one per transfer layer
  for (const roadmap::GraspVertices& g : atFrom) {
    const GraspId c = classOf(g.grasp);
    if (std::find(classes.begin(), classes.end(), c) != classes.end()) continue;
    for (const roadmap::GraspVertices& h : atTo)
      if (classOf(h.grasp) == c) {
        classes.push_back(c);
        break;
      }
  }
  if (classes.empty()) return out;

  const int outLayer = static_cast<int>(classes.size()) + 1;
  const auto layerOf = [&](GraspId g) {
    const auto at = std::find(classes.begin(), classes.end(), classOf(g));
    return at == classes.end() ? -1 : static_cast<int>(at - classes.begin()) + 1;
  };
  LayeredQuery layered;
  layered.layers.push_back(SearchLayer{roadmap::LabelMode::transit(), kTransitInClass});
  for (GraspId c : classes)
    layered.layers.push_back(
        SearchLayer{roadmap::LabelMode::transfer(heldType, c), kTransferClass});
  for (const roadmap::GraspVertices& g : atFrom)
    if (const int layer = layerOf(g.grasp); layer > 0)
      layered.transitions.push_back(LayerTransition{0, g.vertex, layer});
  for (const roadmap::GraspVertices& h : atTo)
    if (const int layer = layerOf(h.grasp); layer > 0)
      layered.transitions.push_back(LayerTransition{layer, h.vertex, outLayer});
  layered.layers.push_back(SearchLayer{roadmap::LabelMode::transit(), kTransitOutClass});
  layered.startLayer = 0;
  layered.start = graph.home();
  layered.goalLayer = outLayer;
  layered.goal = graph.home();

  constexpr auto all = static_cast<std::uint8_t>(1u << kTransitInClass | 1u << kTransferClass |
                                                 1u << kTransitOutClass);
  layered.hard.reserve(query.hard.size() + 2);
  for (PoseId p : query.hard)
    layered.hard.push_back(HardPose{
        p, p == query.from ? static_cast<std::uint8_t>(all & ~(1u << kTransferClass)) : all});
  layered.hard.push_back(HardPose{query.from, 1u << kTransitInClass});
  layered.hard.push_back(HardPose{query.to, 1u << kTransitOutClass});
  layered.soft = query.soft;

  LayeredResult r = search.search(graph, source, layered, query.strategy, termination);
  static_cast<SearchOutcome&>(out) = std::move(static_cast<SearchOutcome&>(r));
  if (!r.found) return out;
  Move& move = out.move;
  move.object = query.object;
  move.from = query.from;
  move.to = query.to;
  VertexId pick = kInvalidId, place = kInvalidId;  // the transfer's ends
  for (const PathStep& s : r.steps) {
    JointPath* segment = &move.transfer;
    if (s.layer == 0) {
      segment = &move.transitIn;
    } else if (s.layer == outLayer) {
      segment = &move.transitOut;
    } else {
      if (pick == kInvalidId) pick = s.vertex;
      place = s.vertex;
    }
    segment->emplace_back(graph.configuration(s.vertex));
  }
  move.grasp = graph.vertexGrasp(pick);
  move.placeGrasp = graph.vertexGrasp(place);
  return out;
}

}  // namespace rearrange::mcr
