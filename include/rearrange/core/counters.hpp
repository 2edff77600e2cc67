#pragma once
/// @file
/// Work counters that searches, primitives and planners report as data (OMPL's planner
/// properties), never as log lines.

#include <cstdint>

namespace rearrange {

/// Work counters of a search: queries issued, states expanded, labels computed.
struct SearchCounters {
  std::uint64_t queries = 0;         ///< move queries (feasible or MCR) issued to the space
  std::uint64_t nodesExpanded = 0;   ///< graph-search states expanded
  std::uint64_t labelsComputed = 0;  ///< edge labels computed (not served from cache)

  SearchCounters& operator+=(const SearchCounters& o) {
    queries += o.queries;
    nodesExpanded += o.nodesExpanded;
    labelsComputed += o.labelsComputed;
    return *this;
  }
};

}  // namespace rearrange
