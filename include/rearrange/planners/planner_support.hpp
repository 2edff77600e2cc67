#pragma once
/// @file
/// What every task planner does alike: checking αI and αF before planning, and calling a
/// primitive while recording its cost in PlannerData.

#include <chrono>
#include <optional>
#include <string>

#include "rearrange/core/error.hpp"
#include "rearrange/core/instance.hpp"
#include "rearrange/planners/arrangement_sampler.hpp"
#include "rearrange/planners/task_planner.hpp"
#include "rearrange/primitives/primitive.hpp"

namespace rearrange {

/// InvalidStart or InvalidGoal if αI or αF is not a valid arrangement (validArrangement: pose
/// ids in range and of each object's type, no two overlapping), nullopt if both are valid.
/// @throws Error (Mismatch) if start or goal does not have one pose per object.
inline std::optional<PlannerStatus> checkEndpoints(const ManipulationSpace& space,
                                                   const Instance& instance) {
  const std::size_t k = instance.objectCount();
  if (instance.start.size() != k || instance.goal.size() != k)
    throw Error(ErrorKind::Mismatch, "instance",
                std::to_string(k) + " objects but arrangements of " +
                    std::to_string(instance.start.size()) + " and " +
                    std::to_string(instance.goal.size()) + " poses");
  if (!validArrangement(space, instance.objectTypes, instance.start))
    return PlannerStatus::InvalidStart;
  if (!validArrangement(space, instance.objectTypes, instance.goal))
    return PlannerStatus::InvalidGoal;
  return std::nullopt;
}

/// primitive.extend(from, to, partial, termination), adding one call, its wall time and its
/// counters to `data`.
inline ExtendResult timedExtend(Primitive& primitive, const Arrangement& from,
                                const Arrangement& to, bool partial, const Termination& termination,
                                PlannerData& data) {
  const auto begin = std::chrono::steady_clock::now();
  ExtendResult r = primitive.extend(from, to, partial, termination);
  data.primitiveSeconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  data.primitiveCalls += 1;
  data.queries += r.counters.queries;
  data.nodesExpanded += r.counters.nodesExpanded;
  return r;
}

}  // namespace rearrange
