#include "rearrange/collision/prepared_shape.hpp"

#include "rearrange/geometry/fcl_conversion.hpp"

namespace rearrange::collision {

PreparedShape::PreparedShape(geometry::Shape shape)
    : shape_(std::move(shape)), fcl_(geometry::toFclGeometry(shape_)) {
  if (shape_.kind == geometry::ShapeKind::Mesh) {
    const geometry::Aabb local = geometry::computeAabb(shape_, Eigen::Isometry3d::Identity());
    localBox_ = geometry::Shape::box(local.max - local.min);
    X_SB_.translation() = 0.5 * (local.min + local.max);
  }
}

geometry::Aabb PreparedShape::worldAabb(const Eigen::Isometry3d& X_WS) const {
  if (shape_.kind == geometry::ShapeKind::Mesh) return geometry::computeAabb(localBox_, X_WS * X_SB_);
  return geometry::computeAabb(shape_, X_WS);
}

}  // namespace rearrange::collision
