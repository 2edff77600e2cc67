#include "rearrange/collision/sphere_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rearrange::collision {

namespace {

using geometry::Shape;
using geometry::ShapeKind;

double axisSpacing(double radius, double excess);

/// Spheres on the capsule's segment (along z, centred), close enough (axisSpacing()) that each
/// reaches at most kCapsuleSphereExcess beyond the capsule.
std::vector<Sphere> capsuleSpheres(double radius, double length) {
  if (length <= 0.0) return {Sphere{Eigen::Vector3d::Zero(), radius}};
  const int gaps = std::max(1, static_cast<int>(std::ceil(length / axisSpacing(radius, kCapsuleSphereExcess))));
  const double gap = length / gaps;
  const double reach = std::sqrt(radius * radius + 0.25 * gap * gap);
  std::vector<Sphere> out;
  for (int i = 0; i <= gaps; ++i)
    out.push_back(Sphere{Eigen::Vector3d(0.0, 0.0, -0.5 * length + i * gap), reach});
  return out;
}

/// The cells of a box [lo, hi] cut into at most kSphereCell long pieces along each axis.
struct CellGrid {
  Eigen::Vector3d lo, size;  ///< the first cell's low corner, a cell's extents
  Eigen::Vector3i count;

  CellGrid(const Eigen::Vector3d& low, const Eigen::Vector3d& high) : lo(low) {
    for (int a = 0; a < 3; ++a) {
      count[a] = std::max(1, static_cast<int>(std::ceil((high[a] - low[a]) / kSphereCell - 1e-9)));
      size[a] = (high[a] - low[a]) / count[a];
    }
  }
  Eigen::Vector3d center(int i, int j, int k) const {
    return lo + size.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
  }
  /// The cell index holding coordinate x along axis a, clamped into the grid.
  int index(int a, double x) const {
    if (size[a] <= 0.0) return 0;
    return std::clamp(static_cast<int>(std::floor((x - lo[a]) / size[a])), 0, count[a] - 1);
  }
  double halfDiagonal() const { return 0.5 * size.norm(); }
};

std::vector<Sphere> boxSpheres(const Eigen::Vector3d& extents) {
  const CellGrid grid(-0.5 * extents, 0.5 * extents);
  std::vector<Sphere> out;
  for (int i = 0; i < grid.count.x(); ++i)
    for (int j = 0; j < grid.count.y(); ++j)
      for (int k = 0; k < grid.count.z(); ++k)
        out.push_back(Sphere{grid.center(i, j, k), grid.halfDiagonal()});
  return out;
}

/// The spacing of spheres on an axis whose surface at `radius` from it they should reach beyond by
/// at most `excess`: between two centres t apart that surface is sqrt(r^2 + (t/2)^2) from the
/// nearer one.
double axisSpacing(double radius, double excess) {
  const double outer = radius + excess;
  return 2.0 * std::sqrt(outer * outer - radius * radius);
}

/// One sphere per slab of the cylinder (axis z, centred), on the axis, through the slab's rims:
/// the slabs as thin as axisSpacing() asks, so the side is fitted within kCylinderSphereExcess;
/// the end spheres bulge beyond the flat ends (by up to about the radius for a flat cylinder),
/// the price of a handful of spheres instead of a cell grid's hundred for a fat link.
std::vector<Sphere> cylinderSpheres(double radius, double length) {
  const int slabs = std::max(1, static_cast<int>(std::ceil(length / axisSpacing(radius, kCylinderSphereExcess))));
  const double slab = length / slabs;
  const double reach = std::hypot(radius, 0.5 * slab);
  std::vector<Sphere> out;
  for (int i = 0; i < slabs; ++i)
    out.push_back(Sphere{Eigen::Vector3d(0.0, 0.0, -0.5 * length + (i + 0.5) * slab), reach});
  return out;
}

/// The point of triangle abc nearest p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d nearestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = va + vb + vc;
  if (!(denom > 0.0)) return a;  // a degenerate triangle: its vertices bound the answer
  return a + ab * (vb / denom) + ac * (vc / denom);
}

/// One sphere per cell of the mesh's local box that some triangle passes within its half
/// diagonal of the centre: every cell the surface passes through, and no cell it only bounds.
std::vector<Sphere> meshSpheres(const geometry::TriangleMesh& mesh) {
  geometry::Aabb local;
  for (const Eigen::Vector3d& v : mesh.vertices) local.extend(v);
  const CellGrid grid(local.min, local.max);
  const double reach = grid.halfDiagonal();
  std::vector<char> reached(static_cast<std::size_t>(grid.count.prod()), 0);
  const auto cell = [&](int i, int j, int k) {
    return static_cast<std::size_t>((i * grid.count.y() + j) * grid.count.z() + k);
  };
  const auto& v = mesh.vertices;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d &a = v[static_cast<std::size_t>(t[0])],
                          &b = v[static_cast<std::size_t>(t[1])],
                          &c = v[static_cast<std::size_t>(t[2])];
    geometry::Aabb box;
    for (const Eigen::Vector3d* p : {&a, &b, &c}) box.extend(*p);
    for (int i = grid.index(0, box.min.x()); i <= grid.index(0, box.max.x()); ++i)
      for (int j = grid.index(1, box.min.y()); j <= grid.index(1, box.max.y()); ++j)
        for (int k = grid.index(2, box.min.z()); k <= grid.index(2, box.max.z()); ++k) {
          if (reached[cell(i, j, k)]) continue;
          const Eigen::Vector3d centre = grid.center(i, j, k);
          reached[cell(i, j, k)] = (nearestOnTriangle(centre, a, b, c) - centre).norm() <= reach;
        }
  }
  std::vector<Sphere> out;
  for (int i = 0; i < grid.count.x(); ++i)
    for (int j = 0; j < grid.count.y(); ++j)
      for (int k = 0; k < grid.count.z(); ++k)
        if (reached[cell(i, j, k)]) out.push_back(Sphere{grid.center(i, j, k), reach});
  return out;
}

}  // namespace

std::vector<Sphere> coveringSpheres(const Shape& shape) {
  geometry::checkShape(shape);
  switch (shape.kind) {
    case ShapeKind::Sphere:
      return {Sphere{Eigen::Vector3d::Zero(), shape.radius}};
    case ShapeKind::Capsule:
      return capsuleSpheres(shape.radius, shape.length);
    case ShapeKind::Box:
      return boxSpheres(shape.size);
    case ShapeKind::Cylinder:
      return cylinderSpheres(shape.radius, shape.length);
    case ShapeKind::Mesh:
      return meshSpheres(*shape.mesh);
  }
  return {};
}

double distanceToShape(const Shape& shape, const Eigen::Vector3d& p) {
  switch (shape.kind) {
    case ShapeKind::Sphere:
      return std::max(p.norm() - shape.radius, 0.0);
    case ShapeKind::Capsule: {
      const double z = std::clamp(p.z(), -0.5 * shape.length, 0.5 * shape.length);
      return std::max((p - Eigen::Vector3d(0.0, 0.0, z)).norm() - shape.radius, 0.0);
    }
    case ShapeKind::Box:
      return (p.cwiseAbs() - 0.5 * shape.size).cwiseMax(0.0).norm();
    case ShapeKind::Cylinder:
      return std::hypot(std::max(p.head<2>().norm() - shape.radius, 0.0),
                        std::max(std::abs(p.z()) - 0.5 * shape.length, 0.0));
    case ShapeKind::Mesh: {
      double best = std::numeric_limits<double>::infinity();
      const auto& v = shape.mesh->vertices;
      for (const Eigen::Vector3i& t : shape.mesh->triangles) {
        const Eigen::Vector3d& a = v[static_cast<std::size_t>(t[0])];
        best = std::min(best, (nearestOnTriangle(p, a, v[static_cast<std::size_t>(t[1])],
                                                 v[static_cast<std::size_t>(t[2])]) -
                               p)
                                  .squaredNorm());
      }
      return std::sqrt(best);
    }
  }
  return 0.0;
}

double sphereOvershoot(const Shape& shape, const std::vector<Sphere>& spheres, int samples) {
  // A Fibonacci lattice: `samples` nearly evenly spaced directions.
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  double worst = 0.0;
  for (const Sphere& s : spheres)
    for (int i = 0; i < samples; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / samples, rho = std::sqrt(1.0 - z * z);
      const Eigen::Vector3d u(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
      worst = std::max(worst, distanceToShape(shape, s.center + s.radius * u));
    }
  return worst;
}

}  // namespace rearrange::collision
