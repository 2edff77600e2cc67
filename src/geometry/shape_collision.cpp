#include "rearrange/geometry/shape_collision.hpp"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include "geometry/fcl_conversion.hpp"

namespace rearrange::geometry {

bool shapesCollide(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                   const Eigen::Isometry3d& X_WB) {
  const fcl::CollisionObjectd objectA(toFclGeometry(a), X_WA);
  const fcl::CollisionObjectd objectB(toFclGeometry(b), X_WB);
  const fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(&objectA, &objectB, request, result) > 0;
}

}  // namespace rearrange::geometry
