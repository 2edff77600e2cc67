#include "rearrange/bench/instance_generator.hpp"

#include <string>

#include "rearrange/core/error.hpp"

namespace rearrange::bench {

Arrangement drawStarts(const ManipulationSpace& space, const StartSampling& sampling, int k, Rng& rng) {
  const auto& pool = sampling.candidates;
  if (k < 0 || static_cast<std::size_t>(k) > pool.size())
    throw Error(ErrorKind::InvalidArgument, "objects",
                std::to_string(k) + " starts requested from " + std::to_string(pool.size()) + " candidate poses");
  std::vector<PoseId> chosen;
  for (int attempt = 0; attempt < sampling.attempts; ++attempt) {
    chosen.clear();
    // Draw one object at a time; a dead end restarts the whole draw (bounded retries per object).
    for (int tries = 0; static_cast<int>(chosen.size()) < k && tries < 50 * k; ++tries) {
      const PoseId p = pool[rng.index(pool.size())];
      bool ok = true;
      for (PoseId q : chosen)
        if (q == p || space.posesOverlap(p, q) || space.poseDistance(p, q) < sampling.minSpacing) {
          ok = false;
          break;
        }
      if (ok) chosen.push_back(p);
    }
    if (static_cast<int>(chosen.size()) == k) return Arrangement(chosen);
  }
  throw Error(ErrorKind::InvalidArgument, "objects",
              "could not place " + std::to_string(k) + " objects at least " +
                  std::to_string(sampling.minSpacing) + " m apart");
}

Instance gridInstance(const ManipulationSpace& space, TypeId type, const std::vector<PoseId>& goalGrid,
                      const StartSampling& sampling, int k, std::uint64_t seed) {
  if (k < 1 || static_cast<std::size_t>(k) > goalGrid.size())
    throw Error(ErrorKind::InvalidArgument, "objects",
                "k = " + std::to_string(k) + " but the goal grid has " + std::to_string(goalGrid.size()) + " cells");
  Rng rng(seed);
  Instance instance;
  instance.objectTypes.assign(static_cast<std::size_t>(k), type);
  instance.start = drawStarts(space, sampling, k, rng);
  instance.goal = Arrangement(std::vector<PoseId>(goalGrid.begin(), goalGrid.begin() + k));
  return instance;
}

}  // namespace rearrange::bench
