#include "rearrange/collision/collision_free_ik.hpp"

namespace rearrange::collision {

std::vector<GroupConfiguration> collisionFreeIk(
    const CollisionChecker& checker, const Eigen::Isometry3d& X_WG, Rng& rng,
    const robot::IkOptions& options, const std::vector<GroupConfiguration>& seeds,
    const HeldObject* held, const std::function<bool(const GroupConfiguration&)>& accept) {
  return robot::solveIk(checker.group(), X_WG, rng, options, seeds,
                        [&](const GroupConfiguration& q) {
                          return checker.isValid(q, held) && (!accept || accept(q));
                        });
}

}  // namespace rearrange::collision
