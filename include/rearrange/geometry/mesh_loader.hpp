#pragma once
/// @file
/// Loading triangle meshes from files: OBJ, STL, PLY and COLLADA (.dae), by the file's extension
/// (assimp's readers of other formats recurse on what a file nests, and a deep one crashed the
/// process). assimp is used only in src/geometry, so including this header is cheap.

#include <cstddef>
#include <memory>
#include <string>
#include <utility>

#include "rearrange/geometry/shape.hpp"

namespace rearrange::geometry {

/// The most triangles one mesh file may hold. Loading and the collision structure cost about
/// 0.7 KB and a few microseconds per triangle (4.9 M triangles, which fit in the 64 MiB file
/// limit as OBJ, took 3.5 GB and over a minute); collision meshes need far fewer.
constexpr std::size_t kMaxMeshTriangles = 250'000;
/// The most triangles the meshes of one model may hold together: a scene's (its static obstacles
/// and object types), each mesh counted as often as it is used (a robot has a lower bound of its
/// own, robot::kMaxRobotTriangles). A robot of 30 links of 120 000-triangle meshes took 12.6 s to
/// check.
constexpr std::size_t kMaxModelTriangles = 1'000'000;

/// The range of each factor of a mesh's scale, a scene's or a URDF's: a factor of 1e-300
/// collapsed a mesh to a plane, and a negative one mirrors it, turning its triangles inside out.
constexpr double kMinMeshScale = 1e-6;
constexpr double kMaxMeshScale = 1e6;

/// @throws Error(ErrorKind::InvalidArgument, source, reason) naming the factor when one of
///         `scale` lies outside [kMinMeshScale, kMaxMeshScale] (NaN included).
void checkMeshScale(const Eigen::Vector3d& scale, const std::string& source);

/// @brief The triangles of the meshes one model (a scene, a robot) uses, counted as each is
/// loaded, within a bound (kMaxModelTriangles, or a robot's own).
class TriangleTally {
 public:
  /// `model` names what holds the meshes in messages ("scene", "robot").
  explicit TriangleTally(std::string model, std::size_t limit = kMaxModelTriangles)
      : model_(std::move(model)), limit_(limit) {}
  /// Counts the triangles of `mesh` once more.
  /// @throws Error(ErrorKind::MissingMesh, mesh.source, reason) when the meshes counted then
  ///         hold more than the bound.
  void add(const TriangleMesh& mesh);

 private:
  std::string model_;
  std::size_t limit_;
  std::size_t triangles_ = 0;
};

/// Loads every triangle of every mesh of the file at `path` into one TriangleMesh, in the file's
/// root frame (node transforms applied), each vertex multiplied component-wise by `scale`
/// (e.g. 0.001 for a file in millimetres). Vertices are in metres once scaled. Polygons are
/// triangulated, points and lines dropped. Loading the same (path, scale) twice returns the same
/// shared mesh (a process-wide cache; safe to call from several threads).
/// @throws Error(ErrorKind::MissingMesh, path, reason) when the file does not exist, is of another
///         format (extension), is a COLLADA file beyond the XML bounds (core/xml_bounds.hpp),
///         cannot be parsed, names a vertex or mesh it lacks or nests its nodes beyond
///         kMaxXmlDepth, holds no triangle or more than kMaxMeshTriangles (counted after
///         parsing, before triangulation, vertex joining or any copy), a vertex coordinate beyond
///         kMaxShapeLength once scaled, or a largest extent below kMinShapeLength once scaled;
///         Error(ErrorKind::InvalidArgument, path, ...) for a scale checkMeshScale() refuses.
std::shared_ptr<const TriangleMesh> loadMesh(
    const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace rearrange::geometry
