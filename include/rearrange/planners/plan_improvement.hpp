#pragma once
/// @file
/// Plan improvement: after a first solution, fewer object moves and shorter arm motions for the
/// same rearrangement, within a time budget.
///
/// @par Short description
/// 1. Arrangement shortcuts. A plan of m moves passes the arrangements α_0 = αI, ..., α_m = αF.
///    Any pair i < j whose arrangements differ in fewer objects than j - i may be joined by
///    fewer moves: a partial-mode call of the shortcut primitive from α_i to α_j (the methods use
///    buffer allocation, which orders the differing objects for the fewest buffers and finds
///    those lazily: buffer_allocation.hpp); when it reaches α_j in fewer than j - i moves, those
///    replace moves i..j-1. (The complete mode, which parks nothing, joined almost no pair of the
///    shelf's plans: every long span is one cycle there.) Pairs are tried by the most moves
///    they could save, |diff(α_i, α_j)| being the fewest a join can take (ties: fewer differing
///    objects, then earlier i); a pair of arrangements is never tried twice; after a success
///    the pairs are recomputed on the new plan. Before the pairs, each time, the local
///    rewrites run, which cost a few feasible queries where a join is a whole buffer
///    allocation: postProcessPlan() (bring an object's moves together, merge and drop them),
///    reselectWaits() (where an object waits, chosen with the whole plan in view) and
///    removeDetours() (what made an object step aside from a pose and come back, run before it
///    got there). The phase ends when no pair shortens the plan. This is the shortcutting of
///    sampling-based motion planners applied to the path through arrangement space.
///    Shortcuts end in a local minimum that depends on the first solution: on the shelf at 12
///    objects plans of the same instance converged to 19-24 moves. So while the phase's budget
///    lasts, a caller that can draw solutions at random (a randomized planner with another seed)
///    is asked for one between the arrangements α_i and α_j of a random span of the best plan
///    (the whole plan among them); the plan with that span replaced is shortcut the same way and
///    kept if it has fewer moves (random restarts, local as in large-neighbourhood search). The
///    phase ends after `restartPatience` draws in a row that give no fewer moves, or once the
///    plan moves only the objects away from their goal, the fewest any plan can. (Splicing two
///    plans, OMPL's path hybridization, is not done: two plans of one instance share no
///    arrangement but the ends, and joins between near ones saved 0.07 moves at 12 objects.)
/// 2. Motion shortcuts. In each segment of each move, random pairs of waypoints are joined by a
///    straight joint-space motion when ManipulationSpace::motionClear() says it is valid with the
///    objects where they are during that move (the moved object's own pose too in the transits),
///    and the waypoints between are dropped (OMPL's PathSimplifier::reduceVertices); then random
///    points inside two edges are joined the same way, replacing the waypoints between
///    (PathSimplifier::shortcutPath). The first and last edge of a transfer and the approach edge
///    of each transit (the straight motions between grasp and pre-grasp) are kept.
/// 3. Transit joins. The transit-out of each move and the transit-in of the next are one path in
///    the same arrangement with the arm empty, through home; shortened as in phase 2 (the
///    retreat and approach edges kept), it goes from one place to the next pick without the
///    detour: the transit-out keeps the retreat edge, the next transit-in starts at its end. The
///    plan's arm then returns home only at the end (core/plan.hpp), and its moves no longer
///    compose in any order, which is why this phase is the last.
/// Every change keeps the plan executable from the same start to the same goal, so the plan
/// improved so far is returned whenever the termination condition says stop. The first phase
/// stops at `arrangementShare` of the budget (or of the time to the termination's deadline, if
/// that is shorter) so the others always get time.
///
/// @par External documentation
/// R. Geraerts, M. H. Overmars, "Creating High-quality Paths for Motion Planning", IJRR 2007
/// (shortcutting); I. A. Sucan, M. Moll, L. E. Kavraki, "The Open Motion Planning Library",
/// IEEE RAM 2012 (PathSimplifier).

#include <algorithm>
#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/counters.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/planners/plan_postprocess.hpp"
#include "rearrange/primitives/move_check.hpp"
#include "rearrange/primitives/primitive.hpp"

namespace rearrange {

/// The improvement budget the CLI (`solve`, `bench`) and the Python module give a first solution
/// by default (always within the time limit): on the shelf at 12 objects the arrangement
/// shortcuts converged in 2.5 to 25 s (benchmarks/RESULTS.md), on smaller problems in well
/// under a second.
constexpr double kDefaultImproveSeconds = 30.0;

/// Settings of improvePlan().
struct ImproveOptions {
  double seconds = 0.0;  ///< the time budget (0: no improvement)
  /// Share of the budget after which the arrangement shortcuts stop, in [0, 1].
  double arrangementShare = 0.7;
  /// Motion shortcuts: a segment stops after this many failed attempts in a row per waypoint.
  double motionAttemptsPerWaypoint = 4.0;
  /// Random restarts end after this many draws in a row that, shortcut, give no fewer moves
  /// than the best plan.
  std::size_t restartPatience = 40;
};

/// Another solution from one arrangement to another within the termination condition, or none
/// (a deterministic planner, or none found in time).
using DrawSolution = std::function<std::optional<Plan>(const Arrangement& from,
                                                       const Arrangement& to, const Termination&)>;

/// What improvePlan() did.
struct ImproveReport {
  std::uint64_t shortcutsTried = 0;  ///< arrangement pairs given to the shortcut primitive
  std::uint64_t shortcutsTaken = 0;  ///< of those, the ones that shortened the plan
  std::uint64_t motionChecks = 0;    ///< straight motions checked for motion shortcuts
  std::uint64_t waypointsRemoved = 0;
  std::uint64_t restarts = 0;       ///< spans drawn again (random restarts)
  std::uint64_t restartsTaken = 0;  ///< of those, the ones that gave fewer moves
  SearchCounters counters;  ///< the queries of the shortcut primitive and of postProcessPlan
};

/// Phase 1 of the file comment on `moves` (executable from `start`): the local rewrites and the
/// arrangement shortcuts, until none applies or `termination` says stop.
inline void shortcutArrangements(ManipulationSpace& space, Primitive& shortcut,
                                 const Arrangement& start, std::vector<Move>& moves,
                                 const Termination& termination, ImproveReport& report) {
  // Pairs tried, by the ids of their arrangements: each arrangement is hashed once per round,
  // not once per pair.
  std::unordered_map<Arrangement, std::size_t, ArrangementHash> ids;
  std::set<std::pair<std::size_t, std::size_t>> tried;
  while (!termination.shouldStop()) {
    moves = postProcessPlan(space, start, Plan{moves}, report.counters, termination).moves;
    reselectWaits(space, start, moves, termination, report.counters);
    removeDetours(space, start, moves, termination, report.counters);
    const std::vector<Arrangement> at = planArrangements(start, moves);
    std::vector<std::size_t> id;
    for (const Arrangement& a : at) id.push_back(ids.emplace(a, ids.size()).first->second);
    // (moves saved, differing objects, i, j), best first.
    std::vector<std::tuple<std::size_t, std::size_t, std::size_t, std::size_t>> pairs;
    for (std::size_t i = 0; i < at.size(); ++i)
      for (std::size_t j = i + 2; j < at.size(); ++j) {
        const std::size_t differing = at[i].differingObjects(at[j]).size();
        if (differing < j - i && !tried.count({id[i], id[j]}))
          pairs.emplace_back(j - i - differing, differing, i, j);
      }
    std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) {
      return std::make_tuple(std::get<0>(b), std::get<1>(a), std::get<2>(a)) <
             std::make_tuple(std::get<0>(a), std::get<1>(b), std::get<2>(b));
    });
    bool shortened = false;
    for (const auto& [saved, differing, i, j] : pairs) {
      if (termination.shouldStop()) return;
      tried.insert({id[i], id[j]});
      ++report.shortcutsTried;
      // A join of j - i moves or more saves nothing: the primitive may give up there.
      ExtendResult r = shortcut.extendWithin(at[i], at[j], true, termination, j - i - 1);
      report.counters += r.counters;
      if (r.reached != at[j] || r.moves.size() >= j - i) continue;
      moves.erase(moves.begin() + static_cast<std::ptrdiff_t>(i),
                  moves.begin() + static_cast<std::ptrdiff_t>(j));
      moves.insert(moves.begin() + static_cast<std::ptrdiff_t>(i), r.moves.begin(),
                   r.moves.end());
      ++report.shortcutsTaken;
      shortened = true;
      break;
    }
    if (!shortened) return;
  }
}

/// Shortens waypoints lo..hi of `path` (a segment of `move`, the arm holding move.object if
/// `holding`, objects resting at `poses`) as phase 2 of the file comment says, drawing from `rng`;
/// true iff it changed the path.
inline bool shortenPath(ManipulationSpace& space, const Move& move, bool holding, JointPath& path,
                        std::size_t lo, std::size_t hi, const std::vector<PoseId>& poses,
                        Rng& rng, const ImproveOptions& options, const Termination& termination,
                        ImproveReport& report) {
  const double patience = options.motionAttemptsPerWaypoint * static_cast<double>(path.size());
  bool changed = false;
  for (double failures = 0; failures < patience && hi >= lo + 2;) {
    if (termination.shouldStop()) return changed;
    std::size_t i = lo + rng.index(hi - lo + 1), j = lo + rng.index(hi - lo + 1);
    if (i > j) std::swap(i, j);
    if (j < i + 2) continue;
    ++report.motionChecks;
    if (!space.motionClear(move, holding, path[i], path[j], poses)) {
      failures += 1;
      continue;
    }
    path.erase(path.begin() + static_cast<std::ptrdiff_t>(i + 1),
               path.begin() + static_cast<std::ptrdiff_t>(j));
    report.waypointsRemoved += j - i - 1;
    hi -= j - i - 1;
    failures = 0;
    changed = true;
  }
  // Then points inside edges i -> i+1 and j -> j+1 (OMPL's shortcutPath): the corners
  // between them go even where no two waypoints see each other.
  for (double failures = 0; failures < patience && hi >= lo + 3;) {
    if (termination.shouldStop()) return changed;
    std::size_t i = lo + rng.index(hi - lo), j = lo + rng.index(hi - lo);
    if (i > j) std::swap(i, j);
    if (j < i + 2) {
      failures += 1;
      continue;
    }
    const Eigen::VectorXd a = path[i] + rng.uniform01() * (path[i + 1] - path[i]);
    const Eigen::VectorXd b = path[j] + rng.uniform01() * (path[j + 1] - path[j]);
    ++report.motionChecks;
    if (!space.motionClear(move, holding, a, b, poses)) {
      failures += 1;
      continue;
    }
    path.erase(path.begin() + static_cast<std::ptrdiff_t>(i + 1),
               path.begin() + static_cast<std::ptrdiff_t>(j + 1));
    path.insert(path.begin() + static_cast<std::ptrdiff_t>(i + 1), {a, b});
    report.waypointsRemoved += j - i - 2;
    hi -= j - i - 2;
    failures = 0;
    changed = true;
  }
  return changed;
}

/// Phase 2 of the file comment on `moves` (executable from `start`), drawing from `rng`.
inline void shortcutMotions(ManipulationSpace& space, const Arrangement& start,
                            std::vector<Move>& moves, Rng& rng, const ImproveOptions& options,
                            const Termination& termination, ImproveReport& report) {
  Arrangement at = start;
  for (Move& move : moves) {
    std::vector<PoseId> poses = otherPoses(at, move.object);
    const auto shorten = [&](JointPath& path, bool holding, std::size_t lo, std::size_t hi) {
      shortenPath(space, move, holding, path, lo, hi, poses, rng, options, termination, report);
    };
    // A segment's approach edges are kept.
    poses.push_back(move.from);
    if (move.transitIn.size() >= 3) shorten(move.transitIn, false, 0, move.transitIn.size() - 2);
    poses.pop_back();
    if (move.transfer.size() >= 4) shorten(move.transfer, true, 1, move.transfer.size() - 2);
    poses.push_back(move.to);
    if (move.transitOut.size() >= 3) shorten(move.transitOut, false, 1, move.transitOut.size() - 1);
    at[move.object] = move.to;
  }
}

/// Phase 3 of the file comment on `moves` (executable from `start`), drawing from `rng`: the
/// transit between two moves no longer returns home.
inline void joinTransits(ManipulationSpace& space, const Arrangement& start,
                         std::vector<Move>& moves, Rng& rng, const ImproveOptions& options,
                         const Termination& termination, ImproveReport& report) {
  Arrangement at = start;
  for (std::size_t m = 0; m + 1 < moves.size(); ++m) {
    Move& before = moves[m];
    Move& after = moves[m + 1];
    at[before.object] = before.to;
    if (termination.shouldStop()) return;
    if (before.transitOut.size() < 2 || after.transitIn.size() < 2) continue;
    // One path in the arrangement between the moves, the arm empty: its first edge (the retreat
    // from the place) and its last (the approach to the pick) are kept.
    JointPath path = before.transitOut;
    path.insert(path.end(), after.transitIn.begin() + 1, after.transitIn.end());
    if (!shortenPath(space, before, false, path, 1, path.size() - 2, otherPoses(at, kInvalidId),
                     rng, options, termination, report))
      continue;
    before.transitOut.assign(path.begin(), path.begin() + 2);
    after.transitIn.assign(path.begin() + 1, path.end());
  }
}

/// Phase 1 with its random restarts: `moves` shortcut, then while `termination` allows, random
/// spans of it drawn again by `draw` (the spans from `rng`) and the result shortcut the same way;
/// `moves` becomes the plan of fewest moves.
inline void shortcutWithRestarts(ManipulationSpace& space, Primitive& shortcut,
                                 const Arrangement& start, std::vector<Move>& moves,
                                 const DrawSolution& draw, Rng& rng, const ImproveOptions& options,
                                 const Termination& termination, ImproveReport& report) {
  shortcutArrangements(space, shortcut, start, moves, termination, report);
  if (!draw) return;
  std::vector<Arrangement> at = planArrangements(start, moves);
  // No plan moves fewer objects than those away from their goal.
  const std::size_t fewest = start.differingObjects(at.back()).size();
  for (std::size_t fruitless = 0; fruitless < options.restartPatience &&
                                  moves.size() > fewest && !termination.shouldStop();) {
    // Moves i..j-1 drawn again: i uniform, then j uniform past i + 1 (the whole plan included).
    std::size_t i = 0, j = moves.size();
    if (moves.size() >= 3) {
      i = rng.index(moves.size() - 2);
      j = i + 2 + rng.index(moves.size() - i - 1);
    }
    const std::optional<Plan> span = draw(at[i], at[j], termination);
    ++report.restarts;
    if (!span) {
      ++fruitless;
      continue;
    }
    std::vector<Move> other(moves.begin(), moves.begin() + static_cast<std::ptrdiff_t>(i));
    other.insert(other.end(), span->moves.begin(), span->moves.end());
    other.insert(other.end(), moves.begin() + static_cast<std::ptrdiff_t>(j), moves.end());
    shortcutArrangements(space, shortcut, start, other, termination, report);
    if (other.size() < moves.size()) {
      moves = std::move(other);
      at = planArrangements(start, moves);
      ++report.restartsTaken;
      fruitless = 0;
    } else {
      ++fruitless;
    }
  }
}

/// `plan` (executable from `start`) improved as the file comment says within
/// `termination` and options.seconds, the arrangement shortcuts made by `shortcut` (in partial
/// mode) and restarted from the solutions `draw` gives (none if empty), the restarts' spans and
/// the motion shortcuts drawing from `rng`. What was done is added to `report`.
/// @throws Error (InvalidArgument) if `plan` is not executable from `start`.
inline Plan improvePlan(ManipulationSpace& space, Primitive& shortcut, const Arrangement& start,
                        const Plan& plan, Rng& rng, const ImproveOptions& options,
                        const Termination& termination, ImproveReport& report,
                        const DrawSolution& draw = {}) {
  std::vector<Move> moves = plan.moves;
  if (options.seconds <= 0.0 || moves.empty()) return Plan{std::move(moves)};
  // The shares are of the time there is: with a deadline before the budget ends, the motion
  // phases would otherwise get only what the arrangement phase leaves of it.
  const double seconds = std::min(options.seconds, termination.remainingSeconds());
  const Termination budget = termination.withTimeLimit(seconds);
  shortcutWithRestarts(space, shortcut, start, moves, draw, rng, options,
                       budget.withTimeLimit(options.arrangementShare * seconds), report);
  shortcutMotions(space, start, moves, rng, options, budget, report);
  joinTransits(space, start, moves, rng, options, budget, report);
  return Plan{std::move(moves)};
}

}  // namespace rearrange
