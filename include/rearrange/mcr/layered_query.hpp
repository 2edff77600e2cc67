#pragma once
/// @file
/// The question and the answer of mcr::LayeredSearch (mcr/layered_search.hpp): the layers of a
/// search (label mode, hard class), the transitions between them, start and goal states, hard and
/// soft poses, the strategy, and the path found with its labels.

#include <cstdint>
#include <vector>

#include "rearrange/core/counters.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/roadmap/label_source.hpp"

namespace rearrange::mcr {

/// What a search minimises (mcr/layered_search.hpp).
enum class Strategy : std::uint8_t { Feasible, Greedy, Exact };

/// "feasible", "greedy" or "exact".
inline const char* strategyName(Strategy strategy) {
  switch (strategy) {
    case Strategy::Feasible:
      return "feasible";
    case Strategy::Greedy:
      return "greedy";
    case Strategy::Exact:
      return "exact";
  }
  return "?";
}

/// One layer of the search: the label mode of its edges and which hard poses apply to it.
struct SearchLayer {
  roadmap::LabelMode mode;
  int hardClass =
      0;  ///< 0..7: a HardPose applies to this layer iff bit hardClass of its classes is set
};

/// A zero-cost switch from (layer, vertex) to (toLayer, vertex); toLayer > layer.
struct LayerTransition {
  int layer = 0;
  VertexId vertex = kInvalidId;
  int toLayer = 0;
};

/// A pose that no path may touch in the layers whose hard class is in `classes` (a bitmask).
struct HardPose {
  PoseId pose = kInvalidId;
  std::uint8_t classes = 0xFF;
};

/// @brief One search over a layered graph: the layers (label mode, hard class), the transitions
/// between them, start and goal states, and the hard and soft poses.
struct LayeredQuery {
  std::vector<SearchLayer> layers;
  std::vector<LayerTransition> transitions;
  int startLayer = 0;
  VertexId start = kInvalidId;
  int goalLayer = 0;
  VertexId goal = kInvalidId;
  std::vector<HardPose> hard;
  std::vector<PoseId> soft;  ///< P; ignored by Strategy::Feasible
};

/// One state of a found path and the edge that reached it (kInvalidId at the start and after a
/// transition).
struct PathStep {
  int layer = 0;
  VertexId vertex = kInvalidId;
  EdgeId edge = kInvalidId;
};

/// What every search of the MCR layer answers besides its path (LayeredResult, PathResult,
/// MoveResult): declared once, so that a search's answer passes up whole.
struct SearchOutcome {
  bool found = false;
  bool stopped = false;        ///< the termination condition ended the search
  std::vector<PoseId> labels;  ///< the soft poses the path collides with, sorted ascending
  double length = 0.0;         ///< sum of edge costs
  SearchCounters counters;     ///< queries = 1, states expanded, labels computed meanwhile
};

/// @brief The answer of LayeredSearch::search: the path's states and its labels ∩ P.
struct LayeredResult : SearchOutcome {
  std::vector<PathStep> steps;  ///< start to goal; a transition repeats the vertex
};

}  // namespace rearrange::mcr
