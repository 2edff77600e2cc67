#pragma once
/// @file
/// Single-segment searches on a labeled graph: A* with hard constraints (Strategy::Feasible),
/// greedy MCR and exact MCR (Strategy::Greedy, Strategy::Exact) between two vertices, all edges
/// in one label mode. A one-layer LayeredSearch (see mcr/layered_search.hpp for the algorithms).

#include <vector>

#include "rearrange/core/counters.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/mcr/layered_search.hpp"
#include "rearrange/roadmap/label_source.hpp"
#include "rearrange/roadmap/labeled_graph.hpp"

namespace rearrange::mcr {

/// @brief A single-segment query: a path from `start` to `goal` in one label mode.
struct PathQuery {
  VertexId start = kInvalidId;
  VertexId goal = kInvalidId;
  roadmap::LabelMode mode;   ///< label mode of every edge
  std::vector<PoseId> hard;  ///< poses no edge of the path may touch
  std::vector<PoseId> soft;  ///< P, whose hits are minimised (ignored by Strategy::Feasible)
};

/// @brief The answer to a PathQuery: the path's vertices and edges, its labels ∩ P and length.
struct PathResult : SearchOutcome {
  std::vector<VertexId> vertices;  ///< start to goal
  std::vector<EdgeId> edges;       ///< edges[i] joins vertices[i] and vertices[i + 1]
};

/// Searches a path from query.start to query.goal with `strategy`, reusing `search`'s buffers.
/// @throws Error(InvalidArgument) as LayeredSearch::search does.
inline PathResult findPath(LayeredSearch& search, const roadmap::LabeledGraph& graph,
                           roadmap::LabelSource& source, const PathQuery& query, Strategy strategy,
                           const Termination& termination = Termination::never()) {
  LayeredQuery layered;
  layered.layers.push_back(SearchLayer{query.mode, 0});
  layered.start = query.start;
  layered.goal = query.goal;
  layered.hard.reserve(query.hard.size());
  for (PoseId p : query.hard) layered.hard.push_back(HardPose{p, 0xFF});
  layered.soft = query.soft;
  LayeredResult r = search.search(graph, source, layered, strategy, termination);
  PathResult out;
  static_cast<SearchOutcome&>(out) = std::move(static_cast<SearchOutcome&>(r));
  for (const PathStep& s : r.steps) {
    if (s.edge != kInvalidId) out.edges.push_back(s.edge);
    out.vertices.push_back(s.vertex);
  }
  return out;
}

}  // namespace rearrange::mcr
