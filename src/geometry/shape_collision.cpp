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

bool insideMesh(const TriangleMesh& mesh, const Eigen::Vector3d& p_M) {
  // A direction of no special slope, so the ray hardly ever grazes an edge or a vertex of a
  // modelled (axis-aligned, symmetric) mesh, where a crossing could count twice.
  const Eigen::Vector3d d = Eigen::Vector3d(0.5377, 0.6411, 0.5466).normalized();
  bool inside = false;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    // Moller-Trumbore: the ray p + s d meets the triangle at s > 0 and barycentric (u, v).
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d e1 = mesh.vertices[static_cast<std::size_t>(t[1])] - a;
    const Eigen::Vector3d e2 = mesh.vertices[static_cast<std::size_t>(t[2])] - a;
    const Eigen::Vector3d h = d.cross(e2);
    const double det = e1.dot(h);
    if (det == 0.0) continue;  // the ray is parallel to the triangle's plane
    const Eigen::Vector3d s = p_M - a;
    const double u = s.dot(h) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    if (e2.dot(q) / det > 0.0) inside = !inside;
  }
  return inside;
}

namespace {

/// A point of `shape` in its frame: a primitive's centre, a mesh's first vertex.
Eigen::Vector3d pointOf(const Shape& shape) {
  return shape.kind == ShapeKind::Mesh && shape.mesh && !shape.mesh->vertices.empty()
             ? shape.mesh->vertices.front()
             : Eigen::Vector3d::Zero();
}

/// `inner` (at X_WI) lies inside `outer` (at X_WO), a closed mesh: its surfaces do not meet
/// (tested by the caller), so one of its points decides.
bool insideClosedMesh(const Shape& inner, const Eigen::Isometry3d& X_WI, const Shape& outer,
                      const Eigen::Isometry3d& X_WO) {
  return outer.kind == ShapeKind::Mesh && outer.mesh && outer.mesh->closed &&
         insideMesh(*outer.mesh, X_WO.inverse() * (X_WI * pointOf(inner)));
}

}  // namespace

bool solidsCollide(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                   const Eigen::Isometry3d& X_WB) {
  return shapesCollide(a, X_WA, b, X_WB) || insideClosedMesh(a, X_WA, b, X_WB) ||
         insideClosedMesh(b, X_WB, a, X_WA);
}

}  // namespace rearrange::geometry
