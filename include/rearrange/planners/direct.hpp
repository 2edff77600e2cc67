#pragma once
/// @file
/// Direct: a primitive alone as a task planner (the paper's standalone mRS and fmRS).
///
/// @par Short description
/// One complete-mode call of the primitive from αI to αF. ExactSolution if it reaches αF;
/// Timeout if the termination condition cut it short; Failure if it finished without a solution
/// (for MRS, a proof that no monotone solution exists with its queries).
///
/// @par External documentation
/// A. Krontiris, K. E. Bekris, "Efficiently Solving General Rearrangement Tasks: A Fast Extension
/// Primitive for an Incremental Sampling-Based Planner", ICRA 2016: methods (a) mRS and (b) fmRS
/// of Sec. V.

#include <string>

#include "rearrange/planners/planner_support.hpp"
#include "rearrange/planners/task_planner.hpp"
#include "rearrange/primitives/move_check.hpp"
#include "rearrange/primitives/primitive.hpp"

namespace rearrange {

/// @brief A primitive alone as a task planner: one complete call from the start to the goal
/// arrangement (methods `mrs`, `fmrs`).
class Direct : public TaskPlanner {
 public:
  /// The space and the primitive must outlive the planner.
  Direct(ManipulationSpace& space, Primitive& primitive) : space_(space), primitive_(primitive) {}

  std::string name() const override { return primitive_.name(); }

  /// @throws Error (Mismatch) if start or goal does not have one pose per object.
  /// @throws std::logic_error if the primitive returns a plan that does not reach the goal.
  PlannerStatus solve(const Instance& instance, const Termination& termination) override {
    clear();
    if (const auto bad = checkEndpoints(space_, instance)) return *bad;
    data_.iterations = 1;
    const ExtendResult r =
        timedExtend(primitive_, instance.start, instance.goal, false, termination, data_);
    if (!r.complete) return r.stopped ? PlannerStatus::Timeout : PlannerStatus::Failure;
    if (replayMoves(space_, instance.start, r.moves, "Direct") != instance.goal)
      throw std::logic_error("Direct: the primitive's moves do not reach the goal");
    plan_.moves = r.moves;
    return PlannerStatus::ExactSolution;
  }

  void clear() override {
    plan_ = Plan{};
    data_ = PlannerData{};
  }
  const Plan& plan() const override { return plan_; }
  PlannerData data() const override { return data_; }

 private:
  ManipulationSpace& space_;
  Primitive& primitive_;
  Plan plan_;
  PlannerData data_;
};

}  // namespace rearrange
