#include "rearrange/geometry/shape.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

#include "rearrange/core/error.hpp"

namespace rearrange::geometry {

namespace {

bool positiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

[[noreturn]] void badShape(const std::string& source, const std::string& reason) {
  throw Error(ErrorKind::InvalidArgument, source, reason);
}

}  // namespace

bool isClosed(const TriangleMesh& mesh) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) edges.emplace_back(std::minmax(t[i], t[(i + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  // Sorted, each edge must appear as a run of exactly two.
  for (std::size_t i = 0; i < edges.size(); i += 2)
    if (i + 1 >= edges.size() || edges[i] != edges[i + 1] ||
        (i + 2 < edges.size() && edges[i + 2] == edges[i]))
      return false;
  return !edges.empty();
}

Aabb computeAabb(const Shape& shape, const Eigen::Isometry3d& X_FS) {
  const Eigen::Matrix3d& R = X_FS.linear();
  const Eigen::Vector3d p = X_FS.translation();
  Aabb box;
  switch (shape.kind) {
    case ShapeKind::Box: {
      const Eigen::Vector3d half = R.cwiseAbs() * (0.5 * shape.size);
      box.min = p - half;
      box.max = p + half;
      break;
    }
    case ShapeKind::Sphere:
      box.min = p.array() - shape.radius;
      box.max = p.array() + shape.radius;
      break;
    case ShapeKind::Capsule: {
      // The segment's extent plus the radius in every direction.
      const Eigen::Vector3d half = (0.5 * shape.length) * R.col(2).cwiseAbs();
      box.min = p - half;
      box.max = p + half;
      box.min.array() -= shape.radius;
      box.max.array() += shape.radius;
      break;
    }
    case ShapeKind::Cylinder: {
      // A disc of radius r with unit normal a extends r * sqrt(1 - a_i^2) along world axis i.
      const Eigen::Vector3d a = R.col(2);
      const Eigen::Vector3d disc =
          shape.radius * (Eigen::Vector3d::Ones() - a.cwiseProduct(a)).cwiseMax(0.0).cwiseSqrt();
      const Eigen::Vector3d half = (0.5 * shape.length) * a.cwiseAbs() + disc;
      box.min = p - half;
      box.max = p + half;
      break;
    }
    case ShapeKind::Mesh:
      if (!shape.mesh) badShape("shape", "a Mesh shape has no mesh");
      for (const Eigen::Vector3d& v : shape.mesh->vertices) box.extend(X_FS * v);
      break;
  }
  return box;
}

void checkShape(const Shape& shape, const std::string& source) {
  std::ostringstream why;
  switch (shape.kind) {
    case ShapeKind::Box:
      for (int i = 0; i < 3; ++i)
        if (!positiveFinite(shape.size[i])) {
          why << "box extent "
              << "xyz"[i] << " = " << shape.size[i] << " must be positive and finite";
          badShape(source, why.str());
        }
      return;
    case ShapeKind::Sphere:
      if (!positiveFinite(shape.radius)) {
        why << "sphere radius " << shape.radius << " must be positive and finite";
        badShape(source, why.str());
      }
      return;
    case ShapeKind::Cylinder:
    case ShapeKind::Capsule: {
      const char* name = shape.kind == ShapeKind::Cylinder ? "cylinder" : "capsule";
      if (!positiveFinite(shape.radius)) {
        why << name << " radius " << shape.radius << " must be positive and finite";
        badShape(source, why.str());
      }
      const bool lengthOk = shape.kind == ShapeKind::Cylinder
                                ? positiveFinite(shape.length)
                                : std::isfinite(shape.length) && shape.length >= 0.0;
      if (!lengthOk) {
        why << name << " length " << shape.length << " must be "
            << (shape.kind == ShapeKind::Cylinder ? "positive" : "non-negative") << " and finite";
        badShape(source, why.str());
      }
      return;
    }
    case ShapeKind::Mesh: {
      if (!shape.mesh) badShape(source, "a Mesh shape has no mesh");
      const TriangleMesh& mesh = *shape.mesh;
      if (mesh.triangles.empty()) badShape(source, "mesh '" + mesh.source + "' has no triangle");
      const int n = static_cast<int>(mesh.vertices.size());
      for (const Eigen::Vector3i& t : mesh.triangles)
        if ((t.array() < 0).any() || (t.array() >= n).any())
          badShape(source, "mesh '" + mesh.source + "' has a triangle index out of range");
      for (const Eigen::Vector3d& v : mesh.vertices)
        if (!v.allFinite()) badShape(source, "mesh '" + mesh.source + "' has a non-finite vertex");
      return;
    }
  }
}

std::string shapeText(const Shape& shape) {
  char text[96];
  switch (shape.kind) {
    case ShapeKind::Box:
      std::snprintf(text, sizeof text, "box %.4g x %.4g x %.4g", shape.size.x(), shape.size.y(),
                    shape.size.z());
      return text;
    case ShapeKind::Cylinder:
      std::snprintf(text, sizeof text, "cylinder r %.4g l %.4g", shape.radius, shape.length);
      return text;
    case ShapeKind::Sphere:
      std::snprintf(text, sizeof text, "sphere r %.4g", shape.radius);
      return text;
    case ShapeKind::Capsule:
      std::snprintf(text, sizeof text, "capsule r %.4g l %.4g", shape.radius, shape.length);
      return text;
    case ShapeKind::Mesh:
      if (!shape.mesh) return "mesh (none)";
      return "mesh " + shape.mesh->source + " (" + std::to_string(shape.mesh->triangles.size()) +
             " triangles)";
  }
  return "shape";
}

}  // namespace rearrange::geometry
