#include "rearrange/collision/prepared_shape.hpp"

#include <algorithm>
#include <cmath>

#include <fcl/narrowphase/collision.h>

#include "geometry/fcl_conversion.hpp"

namespace rearrange::collision {

namespace {

/// The capsule with a segment of `length` centred on the origin along axis `axis`.
PreparedShape::Capsule alongAxis(int axis, double length, double radius) {
  PreparedShape::Capsule c;
  c.a[axis] = -0.5 * length;
  c.b[axis] = 0.5 * length;
  c.radius = radius;
  return c;
}

}  // namespace

PreparedShape::PreparedShape(geometry::Shape shape)
    : shape_(std::move(shape)), fcl_(geometry::toFclGeometry(shape_)) {
  switch (shape_.kind) {
    case geometry::ShapeKind::Sphere:
      outer_ = inner_ = alongAxis(2, 0.0, shape_.radius);
      box_.half.setConstant(shape_.radius);
      break;
    case geometry::ShapeKind::Capsule:
      outer_ = inner_ = alongAxis(2, shape_.length, shape_.radius);
      box_.half = Eigen::Vector3d(shape_.radius, shape_.radius, 0.5 * shape_.length + shape_.radius);
      break;
    case geometry::ShapeKind::Cylinder: {
      box_.half = Eigen::Vector3d(shape_.radius, shape_.radius, 0.5 * shape_.length);
      // Outside: the axis swept by the radius. Inside: the axis shortened by the radius at each
      // end (a sphere at the centre when the cylinder is flatter than it is wide).
      outer_ = alongAxis(2, shape_.length, shape_.radius);
      const double r = std::min(shape_.radius, 0.5 * shape_.length);
      inner_ = alongAxis(2, shape_.length - 2.0 * r, r);
      break;
    }
    case geometry::ShapeKind::Box: {
      box_.half = 0.5 * shape_.size;
      // Along the longest side: outside, the half diagonal of the cross-section; inside, half the
      // smallest side.
      int axis = 0;
      shape_.size.maxCoeff(&axis);
      const double u = shape_.size[(axis + 1) % 3], v = shape_.size[(axis + 2) % 3];
      outer_ = alongAxis(axis, shape_.size[axis], 0.5 * std::hypot(u, v));
      const double r = 0.5 * std::min(u, v);
      inner_ = alongAxis(axis, shape_.size[axis] - 2.0 * r, r);
      break;
    }
    case geometry::ShapeKind::Mesh: {
      const geometry::Aabb local = geometry::computeAabb(shape_, Eigen::Isometry3d::Identity());
      localBox_ = geometry::Shape::box(local.max - local.min);
      X_SB_.translation() = 0.5 * (local.min + local.max);
      box_.X_SB = X_SB_;
      box_.half = 0.5 * (local.max - local.min);
      // Outside: the local box's longest centre line, with the farthest vertex's distance from
      // it as radius (tight for a can). No inside capsule: FCL meshes are surfaces.
      int axis = 0;
      (local.max - local.min).maxCoeff(&axis);
      outer_.a = outer_.b = X_SB_.translation();
      outer_.a[axis] = local.min[axis];
      outer_.b[axis] = local.max[axis];
      outer_.radius = 0.0;
      for (const Eigen::Vector3d& v : shape_.mesh->vertices) {
        Eigen::Vector3d offset = v - outer_.a;
        offset[axis] = 0.0;  // the segment spans the box along `axis`
        outer_.radius = std::max(outer_.radius, offset.norm());
      }
      break;
    }
  }
}

namespace {

/// Squared distance between segments p0-p1 and q0-q1 (Ericson, Real-Time Collision Detection,
/// 5.1.9), degenerate segments included.
double segmentDistanceSquared(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                              const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double eps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= eps && e <= eps) return r.squaredNorm();
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > eps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p0 + s * d1 - (q0 + t * d2)).squaredNorm();
}

/// Whether capsules ca (placed at X_WA) and cb (at X_WB) intersect.
bool capsulesMeet(const PreparedShape::Capsule& ca, const Eigen::Isometry3d& X_WA,
                  const PreparedShape::Capsule& cb, const Eigen::Isometry3d& X_WB) {
  const double reach = ca.radius + cb.radius;
  return segmentDistanceSquared(X_WA * ca.a, X_WA * ca.b, X_WB * cb.a, X_WB * cb.b) <=
         reach * reach;
}

/// Whether a separating axis parts oriented boxes a (of a shape placed at X_WA) and b (at X_WB):
/// the 15 axes of Ericson, Real-Time Collision Detection, 4.4.1. The small term added to the
/// rotation's magnitudes keeps near-parallel edges from reporting a false separation.
bool boxesApart(const PreparedShape::OrientedBox& a, const Eigen::Isometry3d& X_WA,
                const PreparedShape::OrientedBox& b, const Eigen::Isometry3d& X_WB) {
  const Eigen::Isometry3d A = X_WA * a.X_SB, B = X_WB * b.X_SB;
  const Eigen::Matrix3d R = A.linear().transpose() * B.linear();
  const Eigen::Vector3d t = A.linear().transpose() * (B.translation() - A.translation());
  const Eigen::Matrix3d absR = R.cwiseAbs().array() + 1e-9;
  const Eigen::Vector3d &ea = a.half, &eb = b.half;
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > ea[i] + eb.dot(absR.row(i).transpose())) return true;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(R.col(j))) > ea.dot(absR.col(j)) + eb[j]) return true;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ea[i1] * absR(i2, j) + ea[i2] * absR(i1, j);
      const double rb = eb[j1] * absR(i, j2) + eb[j2] * absR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb) return true;
    }
  }
  return false;
}

}  // namespace

// The shapes' outer capsules or outer boxes apart means free, their inner capsules meeting means
// collision (for spheres and capsules the capsules always decide); FCL decides the rest.
bool collide(const PreparedShape& a, const Eigen::Isometry3d& X_WA, const PreparedShape& b,
             const Eigen::Isometry3d& X_WB) {
  if (a.outerCapsule().radius >= 0.0 && b.outerCapsule().radius >= 0.0) {
    if (!capsulesMeet(a.outerCapsule(), X_WA, b.outerCapsule(), X_WB)) return false;
    if (a.innerCapsule().radius >= 0.0 && b.innerCapsule().radius >= 0.0 &&
        capsulesMeet(a.innerCapsule(), X_WA, b.innerCapsule(), X_WB))
      return true;
  }
  if (boxesApart(a.outerBox(), X_WA, b.outerBox(), X_WB)) return false;
  static const fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(a.fcl(), X_WA, b.fcl(), X_WB, request, result) > 0;
}

geometry::Aabb PreparedShape::worldAabb(const Eigen::Isometry3d& X_WS) const {
  if (shape_.kind == geometry::ShapeKind::Mesh)
    return geometry::computeAabb(localBox_, X_WS * X_SB_);
  return geometry::computeAabb(shape_, X_WS);
}

}  // namespace rearrange::collision
