#include "rearrange/arm/problem_space.hpp"

namespace rearrange {

ProblemSpace loadProblemSpace(const world::Problem& problem, const ArmSpaceOptions& options,
                              ArmSpace::LabelPolicy policy) {
  ProblemSpace out;
  out.space = ArmSpace::load(problem.scene->source, options);
  out.instance = out.space->instance(problem);
  out.labels = out.space->prepareLabels(policy, options.log);
  return out;
}

}  // namespace rearrange
