#pragma once
/// @file
/// MRS: the monotone rearrangement solver (backtracking search over object orders).
///
/// @par Short description
/// Depth-first search forward in time over the orders in which the objects not yet at their
/// targets are moved, each at most once, straight to its target. At each search node every
/// remaining object is tried in ascending id order: a feasible shortest-path query moves it with
/// the current poses of all other objects as hard obstacles; on success the search recurses, on
/// failure of the whole branch it backtracks. Objects already at their target get no move. The
/// search is complete for monotone instances (given complete queries). Partial mode returns the
/// deepest move sequence found. One unit of work is counted per search node (one query).
///
/// Option `skipVisitedStates`: in a monotone search the arrangement after a branch depends only
/// on the set of objects moved, so a set already explored (and failed) through another order can
/// be skipped. The moves returned are the same as without it (complete and partial), with
/// O(2^k k) instead of O(k! k) queries in the worst case. Off by default, as in the reference
/// algorithm.
///
/// @par External documentation
/// A. Krontiris, K. E. Bekris, "Efficiently Solving General Rearrangement Tasks: A Fast Extension
/// Primitive for an Incremental Sampling-Based Planner", ICRA 2016: Alg. 1 (mRS) and Sec. III-D
/// (partial mRS); after M. Stilman, J.-U. Schamburek, J. Kuffner, T. Asfour, "Manipulation
/// Planning Among Movable Obstacles", ICRA 2007.

#include <algorithm>
#include <string>
#include <unordered_set>
#include <vector>

#include "rearrange/primitives/move_check.hpp"
#include "rearrange/primitives/primitive.hpp"

namespace rearrange {

/// @brief Settings of MRS (see the file comment for `skipVisitedStates`).
struct MrsOptions {
  bool skipVisitedStates = false;  ///< skip sets of moved objects already explored
};

/// @brief The monotone rearrangement solver (Alg. 1): a backtracking search over the orders in
/// which the objects move straight to their targets, each with a feasible query.
class MRS : public Primitive {
 public:
  /// The space must outlive this primitive.
  explicit MRS(ManipulationSpace& space, MrsOptions options = {})
      : space_(space), options_(options) {}

  std::string name() const override { return "mrs"; }

  /// @throws Error (InvalidArgument) if `from` and `to` differ in size.
  /// @throws std::logic_error if the space returns an infeasible move.
  /// This primitive does not use the move budget.
  ExtendResult extendWithin(const Arrangement& from, const Arrangement& to, bool partial,
                            const Termination& termination, std::size_t /*maxMoves*/) override {
    requireSameSize(from, to, "MRS::extend");
    Search s{to, termination, from, from.differingObjects(to), {}, {}, {}, false, {}};
    const bool solved = search(s);
    ExtendResult out;
    out.counters = s.counters;
    out.stopped = s.stopped;
    out.complete = solved;
    if (solved) {
      out.moves = std::move(s.sequence);
    } else if (partial) {
      out.moves = std::move(s.deepest);
    }
    out.reached = from;
    for (const Move& m : out.moves) out.reached[m.object] = m.to;
    return out;
  }

 private:
  struct Search {
    const Arrangement& to;
    const Termination& termination;
    Arrangement current;
    std::vector<ObjectId> remaining;  ///< objects not at their target, ascending
    std::vector<Move> sequence;       ///< moves of the current branch
    std::vector<Move> deepest;        ///< longest sequence seen
    SearchCounters counters;
    bool stopped;
    std::unordered_set<std::vector<bool>> visited;  ///< remaining-object sets explored
  };

  // Alg. 1 for every choice of the next object; true once all remaining objects are placed.
  bool search(Search& s) {
    if (s.remaining.empty()) return true;
    const std::vector<ObjectId> candidates = s.remaining;
    for (ObjectId o : candidates) {
      std::vector<bool> next;
      if (options_.skipVisitedStates) {
        next = stateAfter(s, o);
        if (s.visited.count(next)) continue;
      }
      if (s.termination.shouldStop()) {
        s.stopped = true;
        return false;
      }
      s.termination.count();
      MoveResult r = feasibleMoveIn(space_, s.current, o, s.to[o], s.termination, s.counters);
      if (!r.found) continue;
      if (options_.skipVisitedStates) s.visited.insert(std::move(next));
      const PoseId before = s.current[o];
      s.current[o] = s.to[o];
      s.remaining.erase(std::find(s.remaining.begin(), s.remaining.end(), o));
      s.sequence.push_back(std::move(r.move));
      if (s.sequence.size() > s.deepest.size()) s.deepest = s.sequence;
      if (search(s)) return true;
      if (s.stopped) return false;
      s.sequence.pop_back();
      s.remaining.insert(std::lower_bound(s.remaining.begin(), s.remaining.end(), o), o);
      s.current[o] = before;
    }
    return false;
  }

  // Membership of each object among the remaining ones once `o` is placed.
  static std::vector<bool> stateAfter(const Search& s, ObjectId o) {
    std::vector<bool> key(s.current.size(), false);
    for (ObjectId r : s.remaining) key[r] = r != o;
    return key;
  }

  ManipulationSpace& space_;
  MrsOptions options_;
};

}  // namespace rearrange
