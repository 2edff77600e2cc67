#pragma once
/// @file
/// Plan post-processing: fewer object moves for the same rearrangement.
///
/// Repeated until nothing changes, from the first move on:
/// - a later move of the same object is brought next to an earlier one when it is feasible
///   there and every move in between stays feasible with that object at its new pose;
/// - two consecutive moves of one object become one: a new feasible query from the first `from`
///   to the last `to` in the arrangement at that point (the originals stay if none exists);
/// - moves that put an object back where it was (from == to, or two consecutive moves that
///   return it) are dropped.
/// Every change is checked with ManipulationSpace::moveLabels against the poses of the other
/// objects, so the result is executable from the same start and reaches the same arrangement.
/// This is the post-processing of the paper's authors for every method but mRS (whose plans
/// move each object once already), without their final re-planning of each segment.
/// The plan is executable after every change, so when the termination condition says stop the
/// plan shortened so far is returned: a planner's solution stays within its time limit.

#include <algorithm>
#include <string>
#include <vector>

#include "rearrange/core/counters.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/primitives/move_check.hpp"

namespace rearrange {

/// The shortened plan; merge queries are added to `counters`. Stops early (see the file comment)
/// when `termination` says so.
/// @throws Error (InvalidArgument) if `plan` is not executable from `start`.
/// @throws std::logic_error if the space returns an infeasible move.
inline Plan postProcessPlan(ManipulationSpace& space, const Arrangement& start, const Plan& plan,
                            SearchCounters& counters,
                            const Termination& termination = Termination::never()) {
  std::vector<Move> moves = plan.moves;
  {
    // Bookkeeping only: the plan's motions come from queries that checked them, and every
    // change below is checked geometrically.
    Arrangement a = start;
    for (std::size_t i = 0; i < moves.size(); ++i) {
      const Move& m = moves[i];
      if (!moveFitsArrangement(space, m, a))
        throw Error(ErrorKind::InvalidArgument, "plan",
                    "move " + std::to_string(i) + " does not start where its object is or lands "
                    "on another object");
      a[m.object] = m.to;
    }
  }

  // True iff moves[j] (the next move of moves[i]'s object) can run right after moves[i], with
  // `after` the arrangement after moves[i].
  // Each check replays a motion geometrically, so a long plan stops here too when told to.
  const auto canBringForward = [&](std::size_t i, std::size_t j, Arrangement after) {
    if (!isFeasibleIn(space, moves[j], after)) return false;
    after[moves[j].object] = moves[j].to;
    for (std::size_t k = i + 1; k < j; ++k) {
      if (termination.shouldStop() || !isFeasibleIn(space, moves[k], after)) return false;
      after[moves[k].object] = moves[k].to;
    }
    return true;
  };

  bool changed = true;
  while (changed) {
    changed = false;
    Arrangement a = start;  // before moves[i]
    for (std::size_t i = 0; i < moves.size();) {
      if (termination.shouldStop()) return Plan{std::move(moves)};
      if (moves[i].from == moves[i].to) {
        moves.erase(moves.begin() + i);
        changed = true;
        continue;
      }
      const ObjectId o = moves[i].object;
      Arrangement after = a;
      after[o] = moves[i].to;
      std::size_t j = i + 1;
      while (j < moves.size() && moves[j].object != o) ++j;
      if (j < moves.size() && j > i + 1 && canBringForward(i, j, after)) {
        std::rotate(moves.begin() + i + 1, moves.begin() + j, moves.begin() + j + 1);
        changed = true;
      }
      if (i + 1 < moves.size() && moves[i + 1].object == o) {
        if (moves[i + 1].to == moves[i].from) {
          moves.erase(moves.begin() + i, moves.begin() + i + 2);
          changed = true;
          continue;
        }
        MoveResult merged =
            feasibleMoveIn(space, a, o, moves[i + 1].to, termination, counters);
        if (merged.found) {
          moves[i] = std::move(merged.move);
          moves.erase(moves.begin() + i + 1);
          changed = true;
          continue;
        }
      }
      a = std::move(after);
      ++i;
    }
  }
  return Plan{std::move(moves)};
}

}  // namespace rearrange
