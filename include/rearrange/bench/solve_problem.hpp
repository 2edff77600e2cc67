#pragma once
/// @file
/// One problem solved as `rearrange solve` and the Python module's solve() solve it: the method
/// run in the problem's ArmSpace (arm/problem_space.hpp), its plan replayed by the exact
/// validator and timed as `rearrange export` times it. The callers keep only their output.

#include <cstdint>
#include <optional>
#include <string>

#include "rearrange/arm/arm_space.hpp"
#include "rearrange/core/instance.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/planners/method_factory.hpp"
#include "rearrange/validate/plan_validator.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::bench {

/// A method's run on a problem, and its plan's check when it solved it.
struct ProblemSolution {
  MethodRun run;
  /// The plan replayed by validate::PlanValidator (the exact checker), when run.solved().
  std::optional<validate::ValidationReport> validation;
  /// Seconds of arm motion (trajectory::planDuration()), when run.solved().
  std::optional<double> duration;

  bool valid() const { return validation && validation->valid(); }
};

/// Runs `method` (runMethod()) on `instance`, the instance of `problem` in `space`, within
/// `limits` and until `stop`; a solved plan is validated with the problem's object names and
/// timed.
/// @throws Error (UnknownName, "method") naming the valid methods.
ProblemSolution solveProblem(ArmSpace& space, const world::Problem& problem,
                             const Instance& instance, const std::string& method,
                             std::uint64_t seed, const MethodOptions& options,
                             const RunLimits& limits,
                             const Termination& stop = Termination::never());

}  // namespace rearrange::bench
