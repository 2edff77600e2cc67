#include "rearrange/collision/placement_set.hpp"

#include "placement_set_impl.hpp"

namespace rearrange::collision {

PlacementSet::PlacementSet() : PlacementSet(std::vector<Placement>{}) {}

PlacementSet::PlacementSet(std::vector<Placement> placements) {
  auto impl = std::make_shared<Impl>();
  impl->placements = std::move(placements);
  impl->aabbs.reserve(impl->placements.size());
  for (const Placement& p : impl->placements) impl->aabbs.push_back(p.shape.worldAabb(p.X_WO));
  impl->tree = AabbTree(impl->aabbs);
  impl_ = std::move(impl);
}

namespace {
std::vector<PlacementSet::Placement> samePlacements(const PreparedShape& shape,
                                                    const std::vector<Eigen::Isometry3d>& X_WO) {
  std::vector<PlacementSet::Placement> placements;
  placements.reserve(X_WO.size());
  for (const Eigen::Isometry3d& X : X_WO) placements.push_back({shape, X});
  return placements;
}
}  // namespace

PlacementSet::PlacementSet(const PreparedShape& shape, const std::vector<Eigen::Isometry3d>& X_WO)
    : PlacementSet(samePlacements(shape, X_WO)) {}

std::size_t PlacementSet::size() const { return impl_->placements.size(); }
const PlacementSet::Placement& PlacementSet::placement(std::size_t i) const {
  return impl_->placements.at(i);
}
const geometry::Aabb& PlacementSet::aabb(std::size_t i) const { return impl_->aabbs.at(i); }

}  // namespace rearrange::collision
