#pragma once
/// @file
/// The move query both roadmap-backed spaces (ArmSpace, PlanarSpace) answer the same way: the
/// whole-move search of mcr::findMove() on their labeled graph, its vertices turned into the
/// move's joint-space waypoints.

#include <vector>

#include "rearrange/core/termination.hpp"
#include "rearrange/mcr/move_search.hpp"
#include "rearrange/roadmap/label_source.hpp"
#include "rearrange/roadmap/labeled_graph.hpp"
#include "rearrange/space/manipulation_space.hpp"

namespace rearrange {

/// Searches the move of `query` (an object of `heldType` whose grasps fall in the classes
/// `graspClass`, as mcr::MoveSearchQuery::graspClass; the caller has checked its poses) with
/// `strategy` and returns it with the configurations of the path's vertices as waypoints.
/// @throws Error as mcr::findMove() does.
MoveResult searchRoadmapMove(mcr::LayeredSearch& search, const roadmap::LabeledGraph& graph,
                             roadmap::LabelSource& labels, const MoveQuery& query, TypeId heldType,
                             const std::vector<GraspId>& graspClass, mcr::Strategy strategy,
                             const Termination& termination);

}  // namespace rearrange
