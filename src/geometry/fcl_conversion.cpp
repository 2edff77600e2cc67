#include "geometry/fcl_conversion.hpp"

#include <map>
#include <mutex>

namespace rearrange::geometry {

namespace {

/// Converted meshes, keyed by the TriangleMesh they came from. The weak pointer to the source
/// guards against a new mesh reusing a freed address.
struct MeshCacheEntry {
  std::weak_ptr<const TriangleMesh> source;
  std::weak_ptr<FclMesh> model;
};

std::shared_ptr<FclMesh> convertMesh(const TriangleMesh& mesh) {
  std::vector<fcl::Vector3d> points(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  auto model = std::make_shared<FclMesh>();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
  model->addSubModel(points, triangles);
  model->endModel();
  model->computeLocalAABB();
  return model;
}

std::shared_ptr<FclMesh> cachedMesh(const std::shared_ptr<const TriangleMesh>& mesh) {
  static std::mutex mutex;
  static std::map<const TriangleMesh*, MeshCacheEntry> cache;
  std::lock_guard<std::mutex> lock(mutex);
  // Drop entries whose source is gone so the cache does not grow without bound.
  for (auto it = cache.begin(); it != cache.end();)
    it = it->second.source.expired() ? cache.erase(it) : std::next(it);
  MeshCacheEntry& entry = cache[mesh.get()];
  if (auto model = entry.model.lock(); model && entry.source.lock() == mesh) return model;
  auto model = convertMesh(*mesh);
  entry.source = mesh;
  entry.model = model;
  return model;
}

}  // namespace

std::shared_ptr<fcl::CollisionGeometryd> toFclGeometry(const Shape& shape) {
  checkShape(shape);
  switch (shape.kind) {
    case ShapeKind::Box:
      return std::make_shared<fcl::Boxd>(shape.size);
    case ShapeKind::Sphere:
      return std::make_shared<fcl::Sphered>(shape.radius);
    case ShapeKind::Cylinder:
      return std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
    case ShapeKind::Capsule:
      return std::make_shared<fcl::Capsuled>(shape.radius, shape.length);
    case ShapeKind::Mesh:
      return cachedMesh(shape.mesh);
  }
  return nullptr;
}

}  // namespace rearrange::geometry
