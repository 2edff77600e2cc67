#pragma once
/// @file
/// A rearrangement instance in pose ids: the object types, the start arrangement αI and the goal
/// arrangement αF. (The file-level description with transforms is world::Problem.)

#include <vector>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/ids.hpp"

namespace rearrange {

/// A rearrangement instance in pose ids: object types, start arrangement αI, goal arrangement αF.
struct Instance {
  std::vector<TypeId> objectTypes;  ///< type of each object; pose ids of an object have its type
  Arrangement start;                ///< αI
  Arrangement goal;                 ///< αF

  std::size_t objectCount() const { return objectTypes.size(); }
};

}  // namespace rearrange
