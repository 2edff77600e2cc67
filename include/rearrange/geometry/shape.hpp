#pragma once
/// @file
/// Collision geometry as plain value types: box, cylinder, sphere, capsule and triangle mesh,
/// each in its own frame S, and a shape placed in a frame (X_FS). Conversion to FCL and mesh
/// loading (assimp) are compiled once in src/geometry, so including this header is cheap.
///
/// Frames: a box is centred at its frame's origin; cylinders and capsules are centred at the origin
/// with their axis along z (FCL's convention); a mesh's vertices are in its frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace rearrange::geometry {

/// The bounds of a length read from a file (m): a scene's extents, radii and lengths lie in
/// [kMinShapeLength, kMaxShapeLength], and so does each coordinate of a loaded mesh vertex (scale
/// applied) in absolute value. A positive 1e-320 vanishes in the collision structures' arithmetic;
/// beyond a kilometre, far from any scene an arm works in, so does the collision tolerance.
inline constexpr double kMinShapeLength = 1e-4;
inline constexpr double kMaxShapeLength = 1000.0;

/// A triangle mesh (vertices in metres, in the mesh frame).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::string source;  ///< file it was loaded from, for messages
  /// Every file its loading read (the mesh file, an OBJ's material library, ...): inputs that no
  /// output may replace.
  std::vector<std::string> files;
  /// Watertight (isClosed(), set by loadMesh()): the mesh bounds a solid, which has an inside.
  /// An open mesh is a surface only.
  bool closed = false;
};

/// True when every edge of `mesh` is shared by exactly two of its triangles (an edge is a pair
/// of vertex indices): a watertight surface, the boundary of a solid.
bool isClosed(const TriangleMesh& mesh);

enum class ShapeKind { Box, Cylinder, Sphere, Capsule, Mesh };

/// A collision shape in its own frame: box, cylinder, sphere, capsule or triangle mesh (metres).
struct Shape {
  ShapeKind kind = ShapeKind::Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< Box: full extents along x, y, z
  double radius = 0.0;                             ///< Cylinder, Sphere, Capsule
  double length = 0.0;  ///< Cylinder, Capsule: length along z (capsule: of its segment)
  std::shared_ptr<const TriangleMesh> mesh;  ///< Mesh

  static Shape box(const Eigen::Vector3d& size) {
    Shape s;
    s.kind = ShapeKind::Box;
    s.size = size;
    return s;
  }
  static Shape cylinder(double radius, double length) {
    Shape s;
    s.kind = ShapeKind::Cylinder;
    s.radius = radius;
    s.length = length;
    return s;
  }
  static Shape sphere(double radius) {
    Shape s;
    s.kind = ShapeKind::Sphere;
    s.radius = radius;
    return s;
  }
  static Shape capsule(double radius, double length) {
    Shape s;
    s.kind = ShapeKind::Capsule;
    s.radius = radius;
    s.length = length;
    return s;
  }
  static Shape fromMesh(std::shared_ptr<const TriangleMesh> mesh) {
    Shape s;
    s.kind = ShapeKind::Mesh;
    s.mesh = std::move(mesh);
    return s;
  }
};

/// A shape placed in a parent frame F: X_FS is the pose of the shape frame S in F.
struct PlacedShape {
  Shape shape;
  Eigen::Isometry3d X_FS = Eigen::Isometry3d::Identity();
  std::string name;  ///< for messages and reports
};

/// Axis-aligned bounding box.
struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return (min.array() > max.array()).any(); }
  void extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Aabb& o) {
    if (o.empty()) return;
    min = min.cwiseMin(o.min);
    max = max.cwiseMax(o.max);
  }
  Aabb inflated(double margin) const {
    Aabb r = *this;
    r.min.array() -= margin;
    r.max.array() += margin;
    return r;
  }
  bool overlaps(const Aabb& o) const {
    return !empty() && !o.empty() && (min.array() <= o.max.array()).all() &&
           (o.min.array() <= max.array()).all();
  }
};

/// The AABB, in frame F, of `shape` placed at X_FS (exact for boxes, spheres, capsules, cylinders
/// and meshes; a mesh costs one transform per vertex). Dimensions are not validated here (see
/// checkShape()); an empty mesh gives an empty Aabb.
/// @throws Error(ErrorKind::InvalidArgument, "shape", ...) for a Mesh shape without a mesh.
Aabb computeAabb(const Shape& shape, const Eigen::Isometry3d& X_FS);

/// Checks that `shape` is usable: finite, positive box extents, radius and cylinder length
/// (a capsule's segment length may be 0, a sphere's length is ignored), a Mesh with a mesh
/// holding at least one triangle whose vertex indices are in range.
/// @param shape the shape to check.
/// @param source names the shape in the message (a file, link or object name).
/// @throws Error(ErrorKind::InvalidArgument, source, reason) naming the bad dimension.
void checkShape(const Shape& shape, const std::string& source = "shape");

/// One line naming `shape` and its dimensions (m, 4 significant digits), as the CLI prints
/// shapes: "box 0.1 x 0.2 x 0.3", "cylinder r 0.03 l 0.25", "sphere r 0.05", "capsule r 0.04
/// l 0.2", "mesh FILE (N triangles)". The mesh's file name is as loaded: escape it to print.
std::string shapeText(const Shape& shape);

}  // namespace rearrange::geometry
