#pragma once
/// @file
/// One benchmark run as data: what was solved, by which method, and what it cost. Every reporter
/// (table, CSV, JSON, summary, OMPL log) reads these and nothing else.

#include <cstdint>
#include <string>
#include <vector>

#include "rearrange/planners/task_planner.hpp"

namespace rearrange::bench {

/// RunRecord::status of a run its work limit stopped (the planner itself reports a timeout).
inline constexpr char kWorkLimitStatus[] = "work limit";

/// Every RunRecord::status a run may hold: the planner statuses and kWorkLimitStatus.
inline std::vector<std::string> runStatusNames() {
  std::vector<std::string> names{kWorkLimitStatus};
  for (PlannerStatus s : {PlannerStatus::ExactSolution, PlannerStatus::Timeout,
                          PlannerStatus::Failure, PlannerStatus::InvalidStart,
                          PlannerStatus::InvalidGoal})
    names.push_back(toString(s));
  return names;
}

/// One benchmark run: environment, k, method, seed, outcome, times, counters and plan quality.
struct RunRecord {
  std::string env;            ///< "tabletop", "shelf", "beer"
  int objects = 0;            ///< k
  std::string method;         ///< method name, e.g. "birrt-fmrs"
  std::string mcr;            ///< "greedy" or "exact" if the method uses MCR (usesMcr), else ""
  int run = 0;                ///< index of the instance within its (env, k) cell
  std::uint64_t seed = 0;     ///< seed of the instance and of the method
  bool solved = false;        ///< the method returned a plan AND the validator accepted it
  bool valid = false;         ///< the validator accepted the plan (false if there was none)
  std::string status;         ///< planner status ("exact solution", "timeout", ...)
  std::string invalidReason;  ///< the validator's first violation, for returned plans it rejected
  double seconds = 0.0;       ///< wall time of solve() to the final plan, precomputation excluded
  double timeLimit = 0.0;     ///< the limit the run was given (0 = none)
  double overrun = 0.0;       ///< max(0, seconds - timeLimit)
  int moves = 0;              ///< object moves in the final plan
  /// The move count the start's constraints imply (primitives/move_reference.hpp): objects not at
  /// their goal plus a minimum feedback vertex set of fmRS's first constraint graph.
  int movesReference = 0;
  bool movesReferenceExact = true;  ///< the feedback vertex set is a minimum one
  /// Seconds of arm motion of the final plan, timed within the velocity and acceleration limits
  /// (0 without a plan, or in an environment without a robot to time).
  double duration = 0.0;
  /// The planner's statistics as it reported them (TaskPlanner::data()): its counters
  /// (plannerCounters()), the seconds inside primitive calls, and the first solution's wall time
  /// (the paper's measure; `seconds` without improvement) and moves (0 without a plan).
  PlannerData planner;
  std::string planDigest;  ///< hash of the plan's moves (object, from, to, grasp), "" if none

  /// True when a plan was returned but the validator rejected it: reported loudly.
  bool invalidPlan() const { return status == "exact solution" && !valid; }
};

/// One aggregated (env, method, MCR strategy, k) cell, per docs/benchmarks.md's protocol.
struct CellSummary {
  std::string env;
  std::string method;
  std::string mcr;  ///< as RunRecord::mcr
  int objects = 0;
  int runs = 0;
  int solved = 0;
  double successRatio = 0.0;
  double meanSeconds = 0.0;    ///< over all runs, failures counted at the time they stopped
  double medianSeconds = 0.0;  ///< over all runs
  double meanMoves = 0.0;      ///< over solved runs (NaN if none)
  double meanFirstMoves = 0.0; ///< of the first solutions, over solved runs (NaN if none)
  double meanReference = 0.0;  ///< RunRecord::movesReference over solved runs (NaN if none)
  double meanDuration = 0.0;   ///< RunRecord::duration over solved runs (NaN if none)
  double maxOverrun = 0.0;

  /// The method as tables and plots name it: with " [exact]" when its MCR queries were exact
  /// (greedy is the default and adds nothing).
  std::string label() const { return mcr == "exact" ? method + " [exact]" : method; }
};

/// Groups records by (env, method, mcr, k), in first-seen order of env and of (method, mcr),
/// ascending k.
std::vector<CellSummary> summarize(const std::vector<RunRecord>& records);

}  // namespace rearrange::bench
