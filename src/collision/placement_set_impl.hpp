#pragma once
/// @file
/// Internal to src/collision: the data behind a PlacementSet.

#include "aabb_tree.hpp"
#include "rearrange/collision/placement_set.hpp"

namespace rearrange::collision {

struct PlacementSet::Impl {
  std::vector<Placement> placements;
  std::vector<geometry::Aabb> aabbs;  ///< world AABB of each placement
  AabbTree tree;                      ///< over aabbs
};

}  // namespace rearrange::collision
