#pragma once
/// @file
/// Feasibility of moves in an arrangement, shared by every primitive, the task planners and plan
/// post-processing. A move of object o is feasible in arrangement α iff α[o] is its `from`, its
/// `to` overlaps no other object's pose in α, and ManipulationSpace::moveLabels reports no
/// collision with the poses of the other objects in α.

#include <stdexcept>
#include <string>
#include <vector>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/counters.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/space/manipulation_space.hpp"

namespace rearrange {

/// The poses of every object but `object` in `arrangement`, in object order.
inline std::vector<PoseId> otherPoses(const Arrangement& arrangement, ObjectId object) {
  std::vector<PoseId> out;
  out.reserve(arrangement.size());
  for (ObjectId o = 0; o < static_cast<ObjectId>(arrangement.size()); ++o)
    if (o != object) out.push_back(arrangement[o]);
  return out;
}

/// True iff `object` placed at `pose` overlaps no other object's pose in `arrangement`.
inline bool poseFreeFor(const ManipulationSpace& space, const Arrangement& arrangement,
                        ObjectId object, PoseId pose) {
  for (ObjectId o = 0; o < static_cast<ObjectId>(arrangement.size()); ++o)
    if (o != object && space.posesOverlap(pose, arrangement[o])) return false;
  return true;
}

/// True iff `move`'s object is at its `from` in `arrangement` and its `to` overlaps no other
/// object there: the bookkeeping part of feasibility, without the motions.
inline bool moveFitsArrangement(const ManipulationSpace& space, const Move& move,
                                const Arrangement& arrangement) {
  return move.object >= 0 && static_cast<std::size_t>(move.object) < arrangement.size() &&
         arrangement[move.object] == move.from &&
         poseFreeFor(space, arrangement, move.object, move.to);
}

/// True iff `move` is feasible in `arrangement` (see the file comment).
inline bool isFeasibleIn(ManipulationSpace& space, const Move& move,
                         const Arrangement& arrangement) {
  if (!moveFitsArrangement(space, move, arrangement)) return false;
  return space.moveLabels(move, otherPoses(arrangement, move.object)).empty();
}

/// Checks an expectation of the algorithms: `move` is feasible in `arrangement`.
/// @throws std::logic_error naming `who` and the move if it is not (a bug in the space or in the
/// caller, never a property of the problem).
inline void requireFeasibleIn(ManipulationSpace& space, const Move& move,
                              const Arrangement& arrangement, const char* who) {
  if (!isFeasibleIn(space, move, arrangement))
    throw std::logic_error(std::string(who) + ": move of object " + std::to_string(move.object) +
                           " from pose " + std::to_string(move.from) + " to pose " +
                           std::to_string(move.to) + " is not feasible where it is executed");
}

/// Adds the work of one space query to `counters` (one query, plus the space's search counts).
inline void countQuery(SearchCounters& counters, const MoveResult& result) {
  counters.queries += 1;
  counters.nodesExpanded += result.counters.nodesExpanded;
  counters.labelsComputed += result.counters.labelsComputed;
}

/// The feasible query of `object`'s move from its pose in `arrangement` to `to`: the current
/// poses of all other objects hard (mRS's query; feasibleMoveIn() asks it).
inline MoveQuery feasibleQuery(const Arrangement& arrangement, ObjectId object, PoseId to) {
  MoveQuery query;
  query.object = object;
  query.from = arrangement[object];
  query.to = to;
  query.hard = otherPoses(arrangement, object);
  return query;
}

/// The shortest feasible move of `object` from its pose in `arrangement` to `to`, with the current
/// poses of all other objects as hard obstacles; found == false if `to` is occupied or no such
/// move exists. Counts the query on `counters` (not on `termination`: callers count their own
/// search nodes).
/// @throws std::logic_error if the space returns a move that is not feasible in `arrangement`.
inline MoveResult feasibleMoveIn(ManipulationSpace& space, const Arrangement& arrangement,
                                 ObjectId object, PoseId to, const Termination& termination,
                                 SearchCounters& counters) {
  if (!poseFreeFor(space, arrangement, object, to)) return MoveResult{};
  MoveResult result = space.findMove(feasibleQuery(arrangement, object, to), termination);
  countQuery(counters, result);
  if (result.found) requireFeasibleIn(space, result.move, arrangement, "findMove");
  return result;
}

/// Executes `moves` from `start` and returns the arrangement reached, checking the bookkeeping
/// of each move: its object is at its `from`, and its `to` overlaps no other object. The motions
/// are not checked again here (each came from a query that checked it, and the plan validator
/// replays the whole plan geometrically); this check runs inside the planners' time limit.
/// @throws std::logic_error naming `who` at the first move that breaks it.
inline Arrangement replayMoves(const ManipulationSpace& space, Arrangement start,
                               const std::vector<Move>& moves, const char* who) {
  for (std::size_t i = 0; i < moves.size(); ++i) {
    const Move& m = moves[i];
    if (!moveFitsArrangement(space, m, start))
      throw std::logic_error(std::string(who) + ": move " + std::to_string(i) +
                             " does not start where its object is or lands on another object");
    start[m.object] = m.to;
  }
  return start;
}

/// @throws Error (InvalidArgument) naming `who` if `from` and `to` differ in size.
inline void requireSameSize(const Arrangement& from, const Arrangement& to, const char* who) {
  if (from.size() != to.size())
    throw Error(ErrorKind::InvalidArgument, who,
                "arrangements of " + std::to_string(from.size()) + " and " +
                    std::to_string(to.size()) + " objects");
}

}  // namespace rearrange
