#pragma once
/// @file
/// Draws benchmark instances the way the paper's benchmarks do: a random initial arrangement
/// (valid, every object reachable, a minimum spacing between starts) and a given final one
/// (the grid of `grid@tabletop` and `grid@shelf`, or a goal rule such as the beer challenge's).

#include <cstdint>
#include <vector>

#include "rearrange/core/instance.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/space/manipulation_space.hpp"

namespace rearrange::bench {

/// How random start arrangements are drawn: candidate poses, minimum spacing, attempts.
struct StartSampling {
  std::vector<PoseId> candidates;  ///< poses the starts are drawn from (reachable, one type)
  double minSpacing = 0.0;         ///< metres between any two starts (poseDistance)
  int attempts = 2000;             ///< full restarts before giving up
};

/// k distinct, pairwise non-overlapping starts drawn uniformly from `sampling.candidates`, at
/// least minSpacing apart. Deterministic in the Rng state.
/// @throws Error (InvalidArgument) if no such set was found within the attempts.
Arrangement drawStarts(const ManipulationSpace& space, const StartSampling& sampling, int k, Rng& rng);

/// An instance of k objects of `type`: random starts, goals = the first k poses of `goalGrid`.
/// @throws Error (InvalidArgument) if k exceeds the grid or no starts could be drawn.
Instance gridInstance(const ManipulationSpace& space, TypeId type, const std::vector<PoseId>& goalGrid,
                      const StartSampling& sampling, int k, std::uint64_t seed);

}  // namespace rearrange::bench
