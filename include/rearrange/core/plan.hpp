#pragma once
/// @file
/// A plan is a sequence of moves. A move transfers one object from one pose to another:
/// transit home -> q(from, grasp) with the arm empty, transfer q(from, grasp) -> q(to, placeGrasp)
/// holding the object in `grasp`, transit q(to, placeGrasp) -> home. placeGrasp differs from
/// grasp only for an axisymmetric object regrasped within a grasp class (world::GraspSet). Every
/// move a planner finds starts and ends at home, so moves compose in any order. A finished plan
/// may join the transit between two moves: a transit-out ends where the next move's transit-in
/// starts, not at home (the arm goes from one place to the next pick; the last phase of
/// planners/plan_improvement.hpp). Only the first transit-in must start, and the last
/// transit-out end, at home. Waypoints are joint-space configurations of the planning group (for
/// the planar test space, the gripper's (x, y)).

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "rearrange/core/ids.hpp"

namespace rearrange {

/// A joint-space path: consecutive waypoints joined by straight lines in joint space.
using JointPath = std::vector<Eigen::VectorXd>;

/// One transfer of one object, with the arm motions that do it.
struct Move {
  ObjectId object = kInvalidId;
  PoseId from = kInvalidId;
  PoseId to = kInvalidId;
  GraspId grasp = kInvalidId;       ///< the grasp at `from`, holding the object in transfer
  GraspId placeGrasp = kInvalidId;  ///< the grasp at `to`
  JointPath transitIn;   ///< home (or the previous transit-out's end) -> q(from, grasp), arm empty
  JointPath transfer;    ///< q(from, grasp) -> q(to, placeGrasp), holding `object`
  JointPath transitOut;  ///< q(to, placeGrasp) -> home (or the next transit-in's start), arm empty

  /// The same move backwards: from and to (and their grasps) swapped, segments reversed and
  /// swapped. Valid whenever this move is and starts and ends at home (the motions are the
  /// same, run backwards); a joined move's reverse would start where its transit-out ended.
  Move reversed() const {
    Move r;
    r.object = object;
    r.from = to;
    r.to = from;
    r.grasp = placeGrasp;
    r.placeGrasp = grasp;
    r.transitIn.assign(transitOut.rbegin(), transitOut.rend());
    r.transfer.assign(transfer.rbegin(), transfer.rend());
    r.transitOut.assign(transitIn.rbegin(), transitIn.rend());
    return r;
  }
};

/// The moves of a rearrangement, in execution order.
struct Plan {
  std::vector<Move> moves;

  void append(const std::vector<Move>& more) {
    moves.insert(moves.end(), more.begin(), more.end());
  }
};

}  // namespace rearrange
