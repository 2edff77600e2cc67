#pragma once
/// @file
/// What every task planner does alike: checking αI and αF before planning, calling a primitive
/// while recording its cost in PlannerData, and turning the moves found into the plan.

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/core/error.hpp"
#include "rearrange/core/instance.hpp"
#include "rearrange/planners/arrangement_sampler.hpp"
#include "rearrange/planners/plan_postprocess.hpp"
#include "rearrange/planners/task_planner.hpp"
#include "rearrange/primitives/move_check.hpp"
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

/// The plan of `moves` (from instance.start to instance.goal, as the planner's arrangement graph
/// joined them), shortened by postProcessPlan() if `postProcess` (its queries added to `data`).
/// @throws std::logic_error naming `planner` if the plan does not reach instance.goal (a bug).
inline Plan finishPlan(ManipulationSpace& space, const Instance& instance, std::vector<Move> moves,
                       bool postProcess, const Termination& termination, PlannerData& data,
                       const std::string& planner) {
  Plan plan{std::move(moves)};
  if (postProcess) {
    SearchCounters counters;
    plan = postProcessPlan(space, instance.start, plan, counters, termination);
    data.queries += counters.queries;
    data.nodesExpanded += counters.nodesExpanded;
  }
  if (replayMoves(space, instance.start, plan.moves, planner.c_str()) != instance.goal)
    throw std::logic_error(planner + ": the plan does not reach the goal");
  return plan;
}

}  // namespace rearrange
