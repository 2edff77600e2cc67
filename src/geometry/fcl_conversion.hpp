#pragma once
/// @file
/// Conversion of geometry::Shape to FCL collision geometry.
///
/// Internal header (src/, not installed): it includes FCL, so only sources under src/ include it
/// (the geometry and collision layers); public headers never do. FCL's Transform3d is Eigen::Isometry3d, so poses
/// pass through unchanged.

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <memory>

#include "rearrange/geometry/shape.hpp"

namespace rearrange::geometry {

/// FCL's mesh type used for every TriangleMesh.
using FclMesh = fcl::BVHModel<fcl::OBBRSSd>;

/// The FCL geometry of `shape` in its own frame (same frame conventions: box centred, cylinder and
/// capsule centred with axis z, mesh vertices as given). Primitives are built on each call (cheap);
/// a mesh is converted to an OBBRSS BVH once per TriangleMesh and shared by every later call while
/// any copy is alive (thread-safe cache). The returned geometry is immutable in use: FCL queries on
/// it from several threads are safe.
/// @throws Error(ErrorKind::InvalidArgument, "shape", ...) as checkShape() does.
std::shared_ptr<fcl::CollisionGeometryd> toFclGeometry(const Shape& shape);

}  // namespace rearrange::geometry
