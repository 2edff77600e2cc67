#pragma once
/// @file
/// The constraints of a problem's start and the move count they imply.
///
/// startConstraints(): for every object not at its goal, fmRS's query of Alg. 2 (FMRS::mcrQuery:
/// its minimum-constraint-removal move from start to goal, the objects that stay put hard, the
/// start and goal poses of the other moving objects soft), and the constraint graph of those
/// moves. `rearrange explain` prints it, the benchmark records the reference below.
///
/// moveReference(): if every object keeps that move, a plan moves each displaced object once and
/// each object of a feedback vertex set of the graph once more (to a buffer and on), so
/// displaced + |minimum feedback vertex set| moves is a lower bound for the plans made of those
/// moves. It is not a bound for every plan: other paths may touch fewer poses (a plan can beat
/// it), and a buffer may not exist (a plan may need more).

#include <vector>

#include "rearrange/core/instance.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/primitives/constraint_graph.hpp"
#include "rearrange/primitives/fmrs.hpp"

namespace rearrange {

/// fmRS's first MCR moves of a problem and their constraint graph (the file comment).
struct StartConstraints {
  std::vector<ObjectId> objects;  ///< the objects not at their goal, ascending
  /// objects[i]'s MCR move; found false if there is none or blockers[i] >= 0.
  std::vector<MoveResult> moves;
  /// An object that stays put on objects[i]'s goal (so no move was asked for), else -1.
  std::vector<ObjectId> blockers;
  ConstraintGraph graph{{}};  ///< Definition 1 over the moves found
  /// True iff every object has its move (the reference then counts every constraint).
  bool allFound() const {
    for (const MoveResult& m : moves)
      if (!m.found) return false;
    return true;
  }
};

/// The move count the start's constraints imply (the file comment).
struct MoveReference {
  std::size_t displaced = 0;   ///< objects not at their goal
  FeedbackVertexSet buffered;  ///< the objects that must go to a buffer first
  /// displaced + the feedback set's lower bound (its size when exact).
  std::size_t moves() const { return displaced + buffered.lowerBound; }
};

/// The start's constraints of `instance` in `space`, the MCR queries searched with `strategy`.
/// A termination that says stop leaves the queries not yet asked unfound.
inline StartConstraints startConstraints(ManipulationSpace& space, const Instance& instance,
                                         mcr::Strategy strategy = mcr::Strategy::Greedy,
                                         const Termination& termination = Termination::never()) {
  StartConstraints out;
  out.objects = instance.start.differingObjects(instance.goal);
  const auto count = static_cast<ObjectId>(instance.objectCount());
  for (std::size_t i = 0; i < out.objects.size(); ++i) {
    const ObjectId object = out.objects[i];
    const MoveQuery query =
        FMRS::mcrQuery(object, out.objects, instance.start, instance.goal, strategy);
    ObjectId blocker = -1;  // fmRS's target check
    for (ObjectId other = 0; other < count; ++other)
      if (other != object && instance.goal[other] == instance.start[other] &&
          space.posesOverlap(query.to, instance.start[other]))
        blocker = other;
    out.blockers.push_back(blocker);
    out.moves.push_back(blocker < 0 && !termination.shouldStop()
                            ? space.findMove(query, termination)
                            : MoveResult{});
  }
  out.graph = FMRS::constraintGraph(out.objects, out.moves, instance.start, instance.goal);
  return out;
}

/// The reference move count of `constraints` (the file comment).
inline MoveReference moveReference(const StartConstraints& constraints) {
  return MoveReference{constraints.objects.size(), constraints.graph.minimumFeedbackVertexSet()};
}

}  // namespace rearrange
