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
#include <iterator>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/counters.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/primitives/move_check.hpp"

namespace rearrange {

/// The arrangements a plan passes: α_0 = start, α_i after moves[i - 1].
inline std::vector<Arrangement> planArrangements(const Arrangement& start,
                                                 const std::vector<Move>& moves) {
  std::vector<Arrangement> out{start};
  out.reserve(moves.size() + 1);
  for (const Move& m : moves) {
    out.push_back(out.back());
    out.back()[m.object] = m.to;
  }
  return out;
}

/// The index of the next move of moves[i]'s object after i, moves.size() if there is none.
inline std::size_t nextMoveOfObject(const std::vector<Move>& moves, std::size_t i) {
  std::size_t j = i + 1;
  while (j < moves.size() && moves[j].object != moves[i].object) ++j;
  return j;
}

/// The index of the last move of moves[i]'s object before i, moves.size() if there is none.
inline std::size_t previousMoveOfObject(const std::vector<Move>& moves, std::size_t i) {
  for (std::size_t j = i; j-- > 0;)
    if (moves[j].object == moves[i].object) return j;
  return moves.size();
}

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
      const std::size_t j = nextMoveOfObject(moves, i);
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

/// Settings of reselectWaits().
struct WaitReselection {
  std::size_t candidates = 32;  ///< wait poses tried per stretch
  std::size_t replans = 8;      ///< moves in between that may be planned again around one
};

/// Fewer moves by choosing where an object waits, with the whole plan in view (a lazy buffer
/// choice sees only the moves still to come in its own call). For an object's moves a < c in
/// `moves` (executable from `start`) with at most one move b of it in between, one pose q where
/// it waits from a to c replaces what it does in between: b goes, and so does a if q is where
/// the object comes from, or c if q is where it goes next. With b, q is any reachable pose of
/// its type (two buffers become one); without b, q is a's `from` (it stays until c) or c's `to`
/// (it goes there at a). q must overlap no other object from a to c; the moves in between that
/// touch it (ManipulationSpace::moveLabels), at most `settings.replans`, are planned again with
/// the object at q, and the moves to and from q are new ones, all by feasible queries (the other
/// objects hard). Candidates are tried by the fewest moves touching them, then the shortest way
/// from a's `from` through q to c's `to`, at most `settings.candidates`. Repeated until nothing
/// applies or `termination` says stop; queries are added to `counters`. True iff it changed
/// `moves`.
inline bool reselectWaits(ManipulationSpace& space, const Arrangement& start,
                          std::vector<Move>& moves, const Termination& termination,
                          SearchCounters& counters, const WaitReselection& settings = {}) {
  std::vector<Arrangement> at;  // at[t]: before moves[t]
  // Tries the stretch a..c (b: the move in between, or c), true iff it shortened `moves`.
  const auto shorten = [&](std::size_t a, std::size_t b, std::size_t c) {
    const ObjectId o = moves[a].object;
    const PoseId from = moves[a].from, to = moves[c].to;
    std::vector<PoseId> waits;  // free from a to c, sorted
    const auto freeThroughout = [&](PoseId q) {
      for (std::size_t t = a; t <= c; ++t)
        if (!poseFreeFor(space, at[t], o, q)) return false;
      return true;
    };
    if (b != c) {
      for (PoseId q : space.reachablePoses(space.poseType(from)))
        if (freeThroughout(q)) waits.push_back(q);
    } else {
      for (PoseId q : {from, to})
        if (freeThroughout(q)) waits.push_back(q);
    }
    std::sort(waits.begin(), waits.end());
    waits.erase(std::unique(waits.begin(), waits.end()), waits.end());  // from may equal to
    std::vector<std::vector<std::size_t>> touching(waits.size());  // moves touching waits[i]
    for (std::size_t k = a + 1; k < c && !waits.empty(); ++k) {
      if (termination.shouldStop()) return false;
      if (k == b) continue;
      for (PoseId q : space.moveLabels(moves[k], waits))
        touching[static_cast<std::size_t>(std::lower_bound(waits.begin(), waits.end(), q) -
                                          waits.begin())]
            .push_back(k);
    }
    std::vector<std::tuple<std::size_t, double, std::size_t>> ranked;  // (touching, way, i)
    for (std::size_t i = 0; i < waits.size(); ++i)
      if (touching[i].size() <= settings.replans)
        ranked.emplace_back(touching[i].size(),
                            space.poseDistance(from, waits[i]) + space.poseDistance(waits[i], to),
                            i);
    std::sort(ranked.begin(), ranked.end());
    if (ranked.size() > settings.candidates) ranked.resize(settings.candidates);
    for (const auto& [count, way, i] : ranked) {
      if (termination.shouldStop()) return false;
      const PoseId q = waits[i];
      std::vector<Move> replaced;  // the new moves a, touching[i]..., c (none where dropped)
      const auto plan = [&](std::size_t k, Arrangement in, PoseId target) {
        if (k != a) in[o] = q;
        MoveResult r = feasibleMoveIn(space, in, moves[k].object, target, termination, counters);
        if (r.found) replaced.push_back(std::move(r.move));
        return r.found;
      };
      bool feasible = q == from || plan(a, at[a], q);
      for (std::size_t k : touching[i])
        if (feasible) feasible = plan(k, at[k], moves[k].to);
      if (feasible && q != to) feasible = plan(c, at[c], to);
      if (!feasible) continue;
      // Written from the back, so that the indices before stay put.
      std::size_t next = replaced.size();
      if (q != to) moves[c] = std::move(replaced[--next]);
      else moves.erase(moves.begin() + static_cast<std::ptrdiff_t>(c));
      for (auto k = touching[i].rbegin(); k != touching[i].rend(); ++k)
        moves[*k] = std::move(replaced[--next]);
      if (b != c) moves.erase(moves.begin() + static_cast<std::ptrdiff_t>(b));
      if (q != from) moves[a] = std::move(replaced[--next]);
      else moves.erase(moves.begin() + static_cast<std::ptrdiff_t>(a));
      return true;
    }
    return false;
  };
  bool changed = false;
  for (bool again = true; again && !termination.shouldStop();) {
    again = false;
    at = planArrangements(start, moves);
    for (std::size_t a = 0; a < moves.size() && !again; ++a) {
      const std::size_t b = nextMoveOfObject(moves, a);
      if (b >= moves.size()) continue;
      const std::size_t c = nextMoveOfObject(moves, b);
      again = (c < moves.size() && shorten(a, b, c)) || shorten(a, b, b);
    }
    changed = changed || again;
  }
  return changed;
}

/// Fewer moves by running earlier what made an object step aside. An object o that leaves a
/// pose g (move i) and comes back to it (move j, its next) makes way for the moves in between
/// that touch g (ManipulationSpace::moveLabels) or land on it. Those moves, in their order, are
/// run instead before o reached g (its move a before i), at the latest position p <= a where
/// the plan stays executable: each of them and each move from p to j is feasible where it now
/// runs, or else is planned again there by a feasible query (the other objects hard); then o
/// stays at g and moves i and j go, two moves fewer. At most `latest` positions are tried per
/// detour; if none works, o's move a waits instead until those moves have run (o stays where
/// it was, checked the same way). Repeated until no detour goes or `termination` says stop;
/// queries are added to `counters`. True iff it changed `moves` (executable from `start`).
inline bool removeDetours(ManipulationSpace& space, const Arrangement& start,
                          std::vector<Move>& moves, const Termination& termination,
                          SearchCounters& counters, std::size_t latest = 8) {
  // Replaces moves[first..last] by the moves `order` (indices into them) run from at[first],
  // each as it is if feasible there, else planned again; false (nothing changed) if one can be
  // neither.
  const auto rewrite = [&](const std::vector<Arrangement>& at, std::size_t first,
                           std::size_t last, const std::vector<std::size_t>& order) {
    Arrangement now = at[first];
    std::vector<Move> out;
    for (std::size_t k : order) {
      if (termination.shouldStop()) return false;
      if (isFeasibleIn(space, moves[k], now)) {
        out.push_back(moves[k]);
      } else {
        if (now[moves[k].object] != moves[k].from) return false;
        MoveResult again =
            feasibleMoveIn(space, now, moves[k].object, moves[k].to, termination, counters);
        if (!again.found) return false;
        out.push_back(std::move(again.move));
      }
      now[out.back().object] = out.back().to;
    }
    moves.erase(moves.begin() + static_cast<std::ptrdiff_t>(first),
                moves.begin() + static_cast<std::ptrdiff_t>(last + 1));
    moves.insert(moves.begin() + static_cast<std::ptrdiff_t>(first), out.begin(), out.end());
    return true;
  };
  // Tries the detour moves[i], moves[j] of one object; true iff it went.
  const auto remove = [&](const std::vector<Arrangement>& at, std::size_t i, std::size_t j) {
    const PoseId g = moves[i].from;
    const std::size_t a = previousMoveOfObject(moves, i);  // the object's move onto g
    if (a == moves.size()) return false;  // at g from the start: nothing to run before
    std::vector<std::size_t> early, stay;  // the moves in between that need g, and the rest
    for (std::size_t k = i + 1; k < j; ++k) {
      const bool needsG = space.posesOverlap(moves[k].to, g) ||
                          !space.moveLabels(moves[k], {g}).empty();
      (needsG ? early : stay).push_back(k);
    }
    if (early.empty()) return false;
    // From p: the early moves, then moves p..i-1, i+1..j-1 but the early ones (o stays at g).
    for (std::size_t tried = 0, p = a + 1; p-- > 0 && tried < latest; ++tried) {
      std::vector<std::size_t> order = early;
      for (std::size_t k = p; k < i; ++k) order.push_back(k);
      order.insert(order.end(), stay.begin(), stay.end());
      if (rewrite(at, p, j, order)) return true;
    }
    // From a: moves a+1..i-1, the early moves, o's move onto g, then the rest.
    std::vector<std::size_t> order;
    for (std::size_t k = a + 1; k < i; ++k) order.push_back(k);
    order.insert(order.end(), early.begin(), early.end());
    order.push_back(a);
    order.insert(order.end(), stay.begin(), stay.end());
    return rewrite(at, a, j, order);
  };
  bool changed = false;
  for (bool again = true; again && !termination.shouldStop();) {
    again = false;
    const std::vector<Arrangement> at = planArrangements(start, moves);
    for (std::size_t i = 0; i < moves.size() && !again; ++i) {
      const std::size_t j = nextMoveOfObject(moves, i);
      again = j < moves.size() && moves[j].to == moves[i].from && remove(at, i, j);
    }
    changed = changed || again;
  }
  return changed;
}

}  // namespace rearrange
