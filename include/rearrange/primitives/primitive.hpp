#pragma once
/// @file
/// Primitive: a local rearrangement planner between two arrangements. PickPlace, MRS (Alg. 1) and
/// FMRS (Alg. 2 and 4) implement it; the task planners (Alg. 3 and the arrangement PRM) call any of
/// them through this interface.

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/counters.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/space/manipulation_space.hpp"

namespace rearrange {

/// The answer of Primitive::extend.
struct ExtendResult {
  std::vector<Move> moves;  ///< executable from `from` in order; empty if nothing moved
  Arrangement reached;      ///< the arrangement after the moves (== `from` if none)
  bool complete = false;    ///< reached == to
  /// True iff the termination condition cut the search short (so an incomplete result is not a
  /// proof that no solution of this primitive exists).
  bool stopped = false;
  SearchCounters counters;
};

/// No bound on the moves of an extend call (Primitive::extendWithin()).
inline constexpr std::size_t kAnyMoveCount = std::numeric_limits<std::size_t>::max();

/// The state of one extend call of a primitive that executes its moves as it finds them (FMRS,
/// BufferAllocation): the arrangement reached, the moves, the work, and whether the termination
/// condition or the move budget stopped it.
struct ExtendRun {
  ExtendRun(const Arrangement& from, const Arrangement& to, const Termination& termination,
            std::size_t maxMoves = kAnyMoveCount)
      : target(to), termination(termination), maxMoves(maxMoves), current(from) {}

  const Arrangement& target;
  const Termination& termination;
  const std::size_t maxMoves;  ///< Primitive::extendWithin()'s budget
  Arrangement current;
  std::vector<Move> moves;
  SearchCounters counters;
  bool stopped = false;
  /// The moves made and one per object still away from its target exceed maxMoves: no result
  /// within the budget is left, so the call gives up (not a termination stop).
  bool overBudget = false;

  /// Before each query: false (and `stopped` or `overBudget` set) if the termination says stop
  /// or the budget cannot be kept any more, else counts one unit of work on the termination.
  bool startQuery() {
    if (termination.shouldStop()) {
      stopped = true;
      return false;
    }
    if (!withinBudget(0)) return false;
    termination.count();
    return true;
  }

  /// False (and `overBudget` set) if the moves made, `more` moves and one move per object still
  /// away from its target exceed maxMoves.
  bool withinBudget(std::size_t more) {
    if (maxMoves == kAnyMoveCount) return true;
    std::size_t needed = moves.size() + more;
    for (ObjectId o = 0; o < static_cast<ObjectId>(current.size()); ++o)
      needed += current[o] != target[o] ? 1 : 0;
    overBudget = overBudget || needed > maxMoves;
    return !overBudget;
  }

  /// Executes `move` (feasible in `current`).
  void apply(Move move) {
    current[move.object] = move.to;
    moves.push_back(std::move(move));
  }

  /// The answer of extend() from `from`: the moves and the arrangement reached if it is complete
  /// or `partial`, else no moves.
  ExtendResult result(const Arrangement& from, bool partial) {
    ExtendResult out;
    out.counters = counters;
    out.stopped = stopped;
    out.complete = current == target;
    if (out.complete || partial) {
      out.moves = std::move(moves);
      out.reached = current;
    } else {
      out.reached = from;
    }
    return out;
  }
};

/// @brief A local rearrangement planner between two arrangements, the extend step of the task
/// planners: extend() returns the moves it found from `from` towards `to` (all the way, or none,
/// in complete mode; as far as it gets in partial mode) within the termination condition.
class Primitive {
 public:
  virtual ~Primitive() = default;

  /// Short name used by the method registry ("pp", "mrs", "fmrs").
  virtual std::string name() const = 0;

  /// Moves objects from arrangement `from` towards `to`. With `partial` false the result is either
  /// complete or has no moves; with `partial` true it may stop part-way (best effort). Counts one
  /// unit of work per search node on `termination` and stops when it says so. Every returned
  /// move is feasible in the arrangement it is executed in.
  /// @throws Error (InvalidArgument) if `from` and `to` differ in size.
  ExtendResult extend(const Arrangement& from, const Arrangement& to, bool partial,
                      const Termination& termination) {
    return extendWithin(from, to, partial, termination, kAnyMoveCount);
  }

  /// As extend(), for a caller that has no use for a result of more than `maxMoves` moves (the
  /// plan improvement's joins): the primitive may give up as soon as it knows it cannot reach
  /// `to` within them, returning what it has (FMRS and BufferAllocation do: the moves made plus
  /// one per object still away from its target bound the rest; BufferAllocation also gives up
  /// on a round whose order already needs more).
  virtual ExtendResult extendWithin(const Arrangement& from, const Arrangement& to, bool partial,
                                    const Termination& termination, std::size_t maxMoves) = 0;
};

}  // namespace rearrange
