#pragma once
/// @file
/// PickPlace: the single pick-and-place primitive.
///
/// @par Short description
/// Moves one object from its pose in `from` to its pose in `to` with a feasible query (the current
/// poses of all other objects are hard obstacles). Complete mode: succeeds iff exactly one object
/// differs and its move is feasible. Partial mode: moves the first object, in ascending object id
/// order, whose move to its target is feasible; complete iff that was the only differing object.
/// One unit of work is counted per query.
///
/// @par External documentation
/// A. Krontiris, K. E. Bekris, "Efficiently Solving General Rearrangement Tasks: A Fast Extension
/// Primitive for an Incremental Sampling-Based Planner", ICRA 2016: the "p&p" primitive of the
/// Bi-RRT experiments (Sec. V).

#include <string>

#include "rearrange/primitives/move_check.hpp"
#include "rearrange/primitives/primitive.hpp"

namespace rearrange {

/// @brief The single pick-and-place primitive: one feasible move of one object to its target
/// (see the file comment for complete and partial mode).
class PickPlace : public Primitive {
 public:
  /// The space must outlive this primitive.
  explicit PickPlace(ManipulationSpace& space) : space_(space) {}

  std::string name() const override { return "pp"; }

  /// @throws Error (InvalidArgument) if `from` and `to` differ in size.
  /// @throws std::logic_error if the space returns an infeasible move.
  /// This primitive does not use the move budget.
  ExtendResult extendWithin(const Arrangement& from, const Arrangement& to, bool partial,
                            const Termination& termination, std::size_t /*maxMoves*/) override {
    requireSameSize(from, to, "PickPlace::extend");
    ExtendResult out;
    out.reached = from;
    const std::vector<ObjectId> differing = from.differingObjects(to);
    if (differing.empty()) {
      out.complete = true;
      return out;
    }
    if (!partial && differing.size() != 1) return out;
    for (ObjectId o : differing) {
      if (termination.shouldStop()) {
        out.stopped = true;
        return out;
      }
      termination.count();
      MoveResult r = feasibleMoveIn(space_, from, o, to[o], termination, out.counters);
      if (!r.found) continue;
      out.moves.push_back(std::move(r.move));
      out.reached[o] = to[o];
      out.complete = differing.size() == 1;
      return out;
    }
    return out;
  }

 private:
  ManipulationSpace& space_;
};

}  // namespace rearrange
