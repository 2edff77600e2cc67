#pragma once
/// @file
/// A problem with the arm environment of its scene, ready to plan in: what `rearrange solve`,
/// `rearrange explain`, `rearrange view --explain` and the Python module's solve() start from.

#include <memory>

#include "rearrange/arm/arm_space.hpp"
#include "rearrange/core/instance.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange {

/// @brief The ArmSpace of a problem's scene, the problem's instance in it and what readying its
/// labels did.
struct ProblemSpace {
  std::unique_ptr<ArmSpace> space;
  Instance instance;                ///< in pose ids of `space`, the problem's poses added
  ArmSpace::PreparedLabels labels;  ///< what prepareLabels() did
};

/// ArmSpace::load() of `problem`'s scene with `options`, the problem's instance in it
/// (ArmSpace::instance()), then its labels readied by ArmSpace::prepareLabels(`policy`,
/// options.log). Automatic (`rearrange solve`'s default): where the environment's labels are
/// all cached, the problem's own poses are labelled before planning (or loaded, when a run of a
/// problem with the same poses saved them); on a new scene the searches label what they reach.
/// Everything (`--precompute`): every label first. Both are timed with the environment
/// (ArmSpace::info().seconds).
/// @throws Error as ArmSpace::load() and ArmSpace::instance() do.
ProblemSpace loadProblemSpace(const world::Problem& problem, const ArmSpaceOptions& options,
                              ArmSpace::LabelPolicy policy = ArmSpace::LabelPolicy::Automatic);

}  // namespace rearrange
