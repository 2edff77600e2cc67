#pragma once
/// @file
/// Exact (narrow-phase) collision test between two placed shapes, computed with FCL in
/// src/geometry; including this header does not pull FCL in. For many queries against the same
/// geometry, the collision layer's CollisionChecker is faster (it converts each shape once).

#include <Eigen/Geometry>

#include "rearrange/geometry/shape.hpp"

namespace rearrange::geometry {

/// True when shape `a` placed at X_WA and shape `b` placed at X_WB intersect (touching counts as
/// intersecting within FCL's tolerance). Both poses are in the same frame W. Meshes are tested as
/// triangle soups (surfaces, not solids): a mesh entirely inside another shape does not collide.
/// @throws Error(ErrorKind::InvalidArgument, "shape", ...) for a shape with non-positive or
///         non-finite dimensions, or a Mesh shape without triangles.
bool shapesCollide(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                   const Eigen::Isometry3d& X_WB);

/// True when point p_M (in the mesh's frame) lies inside `mesh`, by the parity of the triangles a
/// ray from it crosses. Meaningful for a closed mesh (TriangleMesh::closed) only; a point on the
/// surface may count either way.
bool insideMesh(const TriangleMesh& mesh, const Eigen::Vector3d& p_M);

/// As shapesCollide(), with a closed mesh taken as the solid it bounds: a shape entirely inside
/// a closed mesh collides with it too (one of its points is tested: a primitive's centre, a
/// mesh's first vertex). An open mesh stays a surface.
/// @throws as shapesCollide().
bool solidsCollide(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                   const Eigen::Isometry3d& X_WB);

}  // namespace rearrange::geometry
