#pragma once
/// @file
/// TaskPlanner: the interface every method of the benchmark implements (mRS and fmRS alone via
/// Direct, the arrangement PRM, Bi-RRT), in OMPL's manner: solve(termination), clear(), a status,
/// and planner data as plain values.

#include <cstdint>
#include <string>
#include <vector>

#include "rearrange/core/instance.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/core/termination.hpp"

namespace rearrange {

/// How a solve ended (OMPL's PlannerStatus).
enum class PlannerStatus {
  ExactSolution,  ///< plan() takes αI to αF
  Timeout,        ///< the termination condition stopped the search
  Failure,        ///< the method gave up (e.g. a monotone solver on a non-monotone instance)
  InvalidStart,   ///< αI is not a valid arrangement
  InvalidGoal,    ///< αF is not a valid arrangement
};

inline const char* toString(PlannerStatus s) {
  switch (s) {
    case PlannerStatus::ExactSolution: return "exact solution";
    case PlannerStatus::Timeout: return "timeout";
    case PlannerStatus::Failure: return "failure";
    case PlannerStatus::InvalidStart: return "invalid start";
    case PlannerStatus::InvalidGoal: return "invalid goal";
  }
  return "unknown";
}

/// Statistics of the last solve (OMPL's planner data and properties, as values).
struct PlannerData {
  std::uint64_t iterations = 0;
  std::uint64_t startTreeSize = 0;   ///< Bi-RRT start tree / PRM vertices
  std::uint64_t goalTreeSize = 0;    ///< Bi-RRT goal tree (0 for others)
  std::uint64_t primitiveCalls = 0;
  double primitiveSeconds = 0.0;     ///< wall time spent inside primitive calls
  std::uint64_t queries = 0;         ///< move queries issued by the primitives
  std::uint64_t nodesExpanded = 0;   ///< graph-search states expanded by those queries
  /// The first solution, before plan improvement (planners/plan_improvement.hpp): the wall time
  /// solve() took to find it and its moves; equal to the final plan's without improvement.
  double firstSolutionSeconds = 0.0;
  std::uint64_t firstSolutionMoves = 0;
  double improveSeconds = 0.0;          ///< wall time of the improvement
  std::uint64_t shortcutsTaken = 0;     ///< arrangement shortcuts that shortened the plan
  std::uint64_t waypointsRemoved = 0;   ///< by motion shortcuts
};

/// One counter of PlannerData under the name the benchmark's reports give it (bench/reporters.hpp:
/// a column of runs.csv and the OMPL log, a field of runs.json). A counter added to PlannerData
/// and listed here is recorded, written and read back everywhere.
struct PlannerCounter {
  const char* name;                      ///< e.g. "nodes_expanded"
  std::uint64_t PlannerData::*value;     ///< the field it names
};

/// The counters of PlannerData the benchmark reports, in their column order.
inline const std::vector<PlannerCounter>& plannerCounters() {
  static const std::vector<PlannerCounter> counters = {
      {"primitive_calls", &PlannerData::primitiveCalls},
      {"iterations", &PlannerData::iterations},
      {"start_tree_size", &PlannerData::startTreeSize},
      {"goal_tree_size", &PlannerData::goalTreeSize},
      {"queries", &PlannerData::queries},
      {"nodes_expanded", &PlannerData::nodesExpanded},
  };
  return counters;
}

/// @brief The interface of every task planner: solve(termination) from the start to the goal
/// arrangement, with statistics as data.
class TaskPlanner {
 public:
  virtual ~TaskPlanner() = default;

  /// Method name as the benchmark reports it, e.g. "birrt-fmrs".
  virtual std::string name() const = 0;
  /// Plans from instance.start to instance.goal until solved or `termination` says stop.
  virtual PlannerStatus solve(const Instance& instance, const Termination& termination) = 0;
  /// Forgets everything from previous solves (trees, roadmap, plan, data).
  virtual void clear() = 0;
  /// The plan found by the last solve (empty unless it returned ExactSolution).
  virtual const Plan& plan() const = 0;
  /// Statistics of the last solve.
  virtual PlannerData data() const = 0;
};

}  // namespace rearrange
