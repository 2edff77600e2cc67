#include "rearrange/bench/solve_problem.hpp"

#include <vector>

#include "rearrange/trajectory/joint_trajectory.hpp"

namespace rearrange::bench {

ProblemSolution solveProblem(ArmSpace& space, const world::Problem& problem,
                             const Instance& instance, const std::string& method,
                             std::uint64_t seed, const MethodOptions& options,
                             const RunLimits& limits, const Termination& stop) {
  ProblemSolution solution;
  solution.run = runMethod(method, space, instance, seed, options, limits, stop);
  if (!solution.run.solved()) return solution;
  std::vector<std::string> names;
  for (const world::ProblemObject& object : problem.objects) names.push_back(object.name);
  const validate::PlanValidator validator(space.armWorld());
  solution.validation = validator.validate(instance, solution.run.plan, space.posePool(), names);
  solution.duration = trajectory::planDuration(solution.run.plan,
                                               trajectory::timingLimits(space.armWorld()));
  return solution;
}

}  // namespace rearrange::bench
