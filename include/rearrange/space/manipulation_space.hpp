#pragma once
/// @file
/// ManipulationSpace: the one interface the rearrangement primitives call. It answers move
/// queries (feasible and minimum-constraint-removal) over a fixed pose pool, and pose-level
/// geometry (overlap, distance). ArmSpace implements it on the arm roadmap; PlanarSpace on a disc
/// gripper in the plane, for fast exact tests.
///
/// Contract of a move (docs/architecture.md): transit home -> q(from, g) with the arm empty,
/// transfer q(from, g) -> q(to, g') holding the object in grasp g, transit q(to, g') -> home, where
/// g' = g unless the object is axisymmetric and g' is of g's grasp class (a regrasp). The
/// moved object's own pose is a hard obstacle for its transits; during transfer it is carried. The
/// grasp is part of the search, so the labels of the three segments are minimised jointly.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "rearrange/core/counters.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/mcr/move_search.hpp"

namespace rearrange {

// The move request and answer are the search's own (mcr/move_search.hpp): one pair travels from
// the primitives to the search.
using mcr::MoveQuery;
using mcr::MoveResult;

/// @brief The one interface the primitives and planners call: feasible and MCR move queries, labels
/// and pose geometry. ArmSpace and PlanarSpace implement it.
class ManipulationSpace {
 public:
  virtual ~ManipulationSpace() = default;

  /// Number of poses in the pool; valid PoseIds are 0..poseCount()-1.
  virtual std::size_t poseCount() const = 0;
  /// The object type a pose is for.
  virtual TypeId poseType(PoseId pose) const = 0;
  /// The poses of a type that some grasp reaches (candidates for sampling).
  virtual const std::vector<PoseId>& reachablePoses(TypeId type) const = 0;
  /// True iff objects placed at a and b would overlap (symmetric; a pose overlaps itself).
  virtual bool posesOverlap(PoseId a, PoseId b) const = 0;
  /// Distance between two placements (metres, planar position), used by arrangement distance.
  virtual double poseDistance(PoseId a, PoseId b) const = 0;
  /// Planar position of a pose (for nearest-neighbour structures).
  virtual Eigen::Vector2d posePosition(PoseId pose) const = 0;

  /// The move `query` asks for (MoveQuery::strategy): with Strategy::Feasible the shortest move
  /// whose labels against `query.hard` are empty, else the move minimising
  /// |labels ∩ query.soft|, then length, never touching query.hard; found == false if none.
  virtual MoveResult findMove(const MoveQuery& query, const Termination& termination) = 0;
  /// The poses among `poses` that collide with the move (sorted ascending).
  virtual std::vector<PoseId> moveLabels(const Move& move, const std::vector<PoseId>& poses) = 0;
  /// True iff the straight motion qa -> qb is a valid motion of `move`'s arm (the arm holding
  /// move.object in move.grasp if `holding`, else empty): within the joint limits, free of
  /// self-collision and of the static obstacles, and clear of an object resting at each of
  /// `poses`, with the same margins as the answers of findMove(), and valid where the plan
  /// validator will check it (a long straight motion is not a roadmap edge). Used to shorten a
  /// move's segments (planners/plan_improvement.hpp).
  virtual bool motionClear(const Move& move, bool holding, const Eigen::VectorXd& qa,
                           const Eigen::VectorXd& qb, const std::vector<PoseId>& poses) = 0;

  /// The reverse of a move is a valid move (from and to swapped, segments reversed).
  Move reverse(const Move& move) const { return move.reversed(); }
};

}  // namespace rearrange
