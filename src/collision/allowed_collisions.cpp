// Computing an allowed-collision matrix from samples, through the checker's public interface.

#include <map>
#include <memory>
#include <string>

#include "rearrange/collision/collision_checker.hpp"
#include "rearrange/core/error.hpp"

namespace rearrange::collision {

AllowedCollisions computeAllowedCollisions(
    const std::shared_ptr<const robot::PlanningGroup>& group, int samples, Rng& rng,
    std::map<AllowedCollisions::Pair, std::string>* reasons) {
  if (samples < 1) throw Error(ErrorKind::InvalidArgument, "samples", "need at least one sample");
  const CollisionChecker adjacentOnly(group);
  // How many samples each tested link pair collided in.
  std::map<AllowedCollisions::Pair, int> counts;
  for (const AllowedCollisions::Pair& pair : adjacentOnly.testedLinkPairs()) counts[pair] = 0;
  for (int i = 0; i < samples; ++i)
    for (const AllowedCollisions::Pair& pair : adjacentOnly.selfCollisions(group->sample(rng)))
      ++counts[pair];
  AllowedCollisions allowed = adjacentOnly.allowedCollisions();
  if (reasons)
    for (const AllowedCollisions::Pair& pair : allowed.pairs()) (*reasons)[pair] = "Adjacent";
  for (const auto& [pair, count] : counts) {
    if (count != 0 && count != samples) continue;
    const auto& [a, b] = pair;
    if (reasons && !allowed.allowed(a, b))
      (*reasons)[a < b ? AllowedCollisions::Pair(a, b) : AllowedCollisions::Pair(b, a)] =
          count == 0 ? "Never" : "Always";
    allowed.allow(a, b);
  }
  return allowed;
}

}  // namespace rearrange::collision
