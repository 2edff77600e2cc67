#pragma once
/// @file
/// A fixed list of object placements (e.g. every pose of a pose pool for one object type), prepared
/// once for batch collision queries: shapes converted to FCL, world AABBs computed and indexed in
/// an AABB tree. Immutable and cheap to copy (shared).

#include <memory>
#include <vector>

#include "rearrange/collision/prepared_shape.hpp"

namespace rearrange::collision {

class CollisionChecker;

/// @brief A fixed list of object placements prepared once (FCL shapes, AABB tree) for batch
/// collision queries.
class PlacementSet {
 public:
  /// One placement: a shape at X_WO (object frame O in the world frame W).
  struct Placement {
    PreparedShape shape;
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  };

  PlacementSet();
  explicit PlacementSet(std::vector<Placement> placements);
  /// The same shape at every pose of `X_WO`.
  PlacementSet(const PreparedShape& shape, const std::vector<Eigen::Isometry3d>& X_WO);

  std::size_t size() const;
  const Placement& placement(std::size_t i) const;
  /// World AABB of placement i.
  const geometry::Aabb& aabb(std::size_t i) const;

  struct Impl;  ///< internal: the placements, their AABBs and the AABB tree

 private:
  friend class CollisionChecker;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace rearrange::collision
