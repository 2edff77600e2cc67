#pragma once
/// @file
/// Integer ids used across the library. Plain integers keep graphs and arrangements in flat arrays.

#include <cstdint>

namespace rearrange {

/// Index of a movable object in a problem (0..k-1).
using ObjectId = std::int32_t;
/// Index of a placement in an environment's PosePool.
using PoseId = std::int32_t;
/// Index of a grasp in an object type's grasp set.
using GraspId = std::int32_t;
/// Index of an object type in a Scene.
using TypeId = std::int32_t;
/// Index of a vertex in a roadmap graph.
using VertexId = std::int32_t;
/// Index of an edge in a roadmap graph.
using EdgeId = std::int32_t;

/// The "no such id" value for every id type above.
inline constexpr std::int32_t kInvalidId = -1;

}  // namespace rearrange
