#include "rearrange/world/scene.hpp"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/geometry/mesh_loader.hpp"
#include "rearrange/geometry/shape_collision.hpp"
#include "world/json_reader.hpp"
#include "text.hpp"

namespace rearrange::world {

namespace {

namespace fs = std::filesystem;

std::string resolvePath(const fs::path& baseDirectory, const std::string& file) {
  fs::path p(file);
  if (p.is_relative()) p = baseDirectory / p;
  return p.lexically_normal().string();
}

/// The pose of an object's "xyz" and optional "rpy": X = T(xyz) Rz(yaw) Ry(pitch) Rx(roll) (URDF).
Eigen::Isometry3d poseFields(const JsonReader& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = pose.field("xyz").numbers(3);
  if (auto rpy = pose.optionalField("rpy")) {
    const Eigen::Vector3d a = rpy->numbers(3);
    X.linear() = (Eigen::AngleAxisd(a[2], Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(a[1], Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(a[0], Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  }
  return X;
}

/// {"xyz": [x, y, z], "rpy": [roll, pitch, yaw]}.
Eigen::Isometry3d readPose(const JsonReader& pose) {
  pose.allowOnly({"xyz", "rpy"});
  return poseFields(pose);
}

/// An extent, radius or length of a shape: in [kMinShapeLength, kMaxShapeLength] metres.
double readLength(const JsonReader& length) {
  return length.number(geometry::kMinShapeLength, geometry::kMaxShapeLength);
}

/// {"type": "mesh", "file": ..., "scale": s or [sx, sy, sz]}; sets `file` to the resolved path
/// and counts the mesh's triangles in `sceneTriangles`.
std::shared_ptr<const geometry::TriangleMesh> readMesh(const JsonReader& shape,
                                                       const fs::path& baseDirectory,
                                                       std::string& file,
                                                       geometry::TriangleTally& sceneTriangles) {
  shape.allowOnly({"type", "file", "scale"});
  const JsonReader fileField = shape.field("file");
  file = resolvePath(baseDirectory, fileField.string());
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  if (auto s = shape.optionalField("scale")) {
    if (s->json().is_array())
      scale = s->numbers(3);
    else
      scale.setConstant(s->number());
    try {
      geometry::checkMeshScale(scale, file);
    } catch (const Error& e) {
      s->fail(ErrorKind::Schema, e.reason());
    }
  }
  std::shared_ptr<const geometry::TriangleMesh> mesh;
  try {
    mesh = geometry::loadMesh(file, scale);
    sceneTriangles.add(*mesh);
  } catch (const Error& e) {
    fileField.fail(ErrorKind::MissingMesh, "cannot load mesh '" + file + "': " + e.reason());
  }
  return mesh;
}

StaticObstacle readObstacle(const JsonReader& item, const fs::path& baseDirectory,
                            geometry::TriangleTally& sceneTriangles) {
  item.allowOnly({"name", "shape", "pose"});
  StaticObstacle obstacle;
  obstacle.name = item.field("name").string();
  const JsonReader shape = item.field("shape");
  const std::string kind = shape.field("type").string();
  if (kind == "box") {
    shape.allowOnly({"type", "size"});
    const JsonReader size = shape.field("size");
    size.numbers(3);  // an array of three numbers, each then bounded as a length
    const std::vector<JsonReader> sides = size.elements();
    obstacle.shape = geometry::Shape::box(
        Eigen::Vector3d(readLength(sides[0]), readLength(sides[1]), readLength(sides[2])));
  } else if (kind == "cylinder") {
    shape.allowOnly({"type", "radius", "length"});
    obstacle.shape = geometry::Shape::cylinder(readLength(shape.field("radius")),
                                               readLength(shape.field("length")));
  } else if (kind == "mesh") {
    obstacle.shape = geometry::Shape::fromMesh(
        readMesh(shape, baseDirectory, obstacle.meshFile, sceneTriangles));
  } else {
    shape.field("type").fail(ErrorKind::Schema, "unknown shape type '" + kind +
                                                    "' (expected 'box', 'cylinder' or 'mesh')");
  }
  obstacle.X_WS = readPose(item.field("pose"));
  return obstacle;
}

SupportRegion readRegion(const JsonReader& item) {
  item.allowOnly({"name", "center", "size", "yaw", "z", "top_grasps", "margin"});
  SupportRegion region;
  region.name = item.field("name").string();
  region.center = item.field("center").numbers(2);
  const JsonReader size = item.field("size");
  region.size = size.numbers(2);
  if (!(region.size.array() > 0.0).all())
    size.fail(ErrorKind::Schema, "both extents must be positive");
  if (auto yaw = item.optionalField("yaw")) region.yaw = yaw->number();
  region.z = item.field("z").number();
  if (auto top = item.optionalField("top_grasps")) region.topGraspsAllowed = top->boolean();
  if (auto margin = item.optionalField("margin")) {
    region.margin = margin->nonNegativeNumber();
    if (2.0 * region.margin >= region.size.minCoeff())
      margin->fail(ErrorKind::Schema, "a margin of " + decimalText(region.margin) +
                                          " leaves no room in a region of size " +
                                          decimalText(region.size.x()) + " x " +
                                          decimalText(region.size.y()));
  }
  return region;
}

void readGrasps(const JsonReader& grasps, ObjectType& type) {
  grasps.allowOnly({"side", "top", "pre_grasp_distance"});
  GraspParams& p = type.grasps;
  if (auto side = grasps.optionalField("side")) {
    side->allowOnly({"count", "height", "yaw_range"});
    if (auto count = side->optionalField("count"))
      p.sideCount = static_cast<int>(count->integer(0, 360));
    if (auto height = side->optionalField("height")) {
      p.sideHeight = height->positiveNumber();
      if (p.sideHeight > type.height)
        height->fail(ErrorKind::Schema, "the grasp height " + decimalText(p.sideHeight) +
                                            " is above the object's height " +
                                            decimalText(type.height));
    }
    if (auto range = side->optionalField("yaw_range")) {
      const Eigen::Vector2d r = range->numbers(2);
      if (!(r[1] > r[0]) || r[1] - r[0] > 2 * EIGEN_PI + 1e-9)
        range->fail(ErrorKind::Schema, "expected [min, max] with min < max <= min + 2π");
      p.sideYawMin = r[0];
      p.sideYawMax = r[1];
    }
  }
  if (auto top = grasps.optionalField("top")) {
    top->allowOnly({"count", "depth"});
    p.topCount = 4;
    if (auto count = top->optionalField("count"))
      p.topCount = static_cast<int>(count->integer(0, 360));
    const JsonReader depth = top->field("depth");
    p.topDepth = depth.positiveNumber();
    if (p.topDepth > type.height)
      depth.fail(ErrorKind::Schema, "the depth " + decimalText(p.topDepth) +
                                        " is more than the object's height " +
                                        decimalText(type.height));
  }
  if (auto d = grasps.optionalField("pre_grasp_distance")) p.preGraspDistance = d->positiveNumber();
  if (p.sideCount + p.topCount == 0) grasps.fail(ErrorKind::Schema, "the object type has no grasp");
}

ObjectType readType(const JsonReader& item, const fs::path& baseDirectory,
                    geometry::TriangleTally& sceneTriangles) {
  item.allowOnly({"name", "shape", "placement", "symmetry", "grasps"});
  const std::string name = item.field("name").string();
  const JsonReader shape = item.field("shape");
  const std::string kind = shape.field("type").string();
  ObjectType type;
  if (kind == "cylinder") {
    shape.allowOnly({"type", "radius", "height"});
    type = ObjectType::cylinder(name, readLength(shape.field("radius")),
                                readLength(shape.field("height")));
    if (item.has("placement"))
      item.field("placement")
          .fail(ErrorKind::Schema,
                "only mesh shapes take a placement cylinder (a cylinder is its own)");
  } else if (kind == "mesh") {
    std::string file;
    const auto mesh = readMesh(shape, baseDirectory, file, sceneTriangles);
    const JsonReader placement = item.field("placement");
    placement.allowOnly({"radius", "height"});
    type = ObjectType::cylinder(name, readLength(placement.field("radius")),
                                readLength(placement.field("height")));
    type.shape = geometry::Shape::fromMesh(mesh);
    type.X_OS = Eigen::Isometry3d::Identity();
    type.meshFile = file;
    // The mesh is in the object frame: it must stand on z = 0 inside the placement cylinder.
    constexpr double tolerance = 1e-3;
    for (const Eigen::Vector3d& v : mesh->vertices) {
      if (v.head<2>().norm() <= type.radius + tolerance && v.z() >= -tolerance &&
          v.z() <= type.height + tolerance)
        continue;
      std::ostringstream why;
      why << "mesh '" << file << "' has a vertex at (" << v.x() << ", " << v.y() << ", " << v.z()
          << "), outside the placement cylinder (radius " << type.radius << ", height "
          << type.height << "); check 'scale' and that the mesh origin is the centre of the "
          << "object's bottom face";
      shape.fail(ErrorKind::Schema, why.str());
    }
  } else {
    shape.field("type").fail(ErrorKind::Schema,
                             "unknown shape type '" + kind + "' (expected 'cylinder' or 'mesh')");
  }
  // A cylinder is symmetric about its axis; a mesh only if the scene says so.
  type.axisymmetric = kind == "cylinder";
  if (auto symmetry = item.optionalField("symmetry")) {
    const std::string value = symmetry->string();
    if (value != "axial" && value != "none")
      symmetry->fail(ErrorKind::Schema,
                     "unknown symmetry '" + value + "' (expected 'axial' or 'none')");
    type.axisymmetric = value == "axial";
  }
  if (auto grasps = item.optionalField("grasps")) readGrasps(*grasps, type);
  return type;
}

RobotFiles readRobot(const JsonReader& robot, const fs::path& baseDirectory) {
  robot.allowOnly({"urdf", "planning", "srdf", "home", "group", "states", "tcp", "package_paths",
                   "joint_limits"});
  RobotFiles files;
  files.urdf = resolvePath(baseDirectory, robot.field("urdf").string());
  if (robot.has("planning") == robot.has("srdf"))
    robot.fail(ErrorKind::Schema,
               "needs one planning description: 'planning' (JSON or SRDF) or 'srdf'");
  const JsonReader planning = robot.field(robot.has("srdf") ? "srdf" : "planning");
  files.planning = resolvePath(baseDirectory, planning.string());
  if (robot.has("srdf") && !(files.planning.size() >= 5 &&
                             files.planning.compare(files.planning.size() - 5, 5, ".srdf") == 0))
    planning.fail(ErrorKind::Schema, "an SRDF's name ends in '.srdf'");
  if (auto home = robot.optionalField("home")) {
    if (home->json().is_string()) {
      files.homeState = home->string();
    } else {
      files.home = home->numbers();
      if (files.home->size() == 0) home->fail(ErrorKind::Schema, "the home configuration is empty");
    }
  }
  if (auto group = robot.optionalField("group")) files.group = group->string();
  if (auto states = robot.optionalField("states")) {
    if (!states->json().is_object())
      states->fail(ErrorKind::Schema, "expected an object of state names by group");
    for (auto it = states->json().begin(); it != states->json().end(); ++it)
      files.states[it.key()] = states->field(it.key()).string();
  }
  if (auto tcp = robot.optionalField("tcp")) {
    tcp->allowOnly({"link", "xyz", "rpy", "name"});
    TcpFrame frame;
    frame.link = tcp->field("link").string();
    if (auto name = tcp->optionalField("name")) frame.name = name->string();
    frame.X_LT = poseFields(*tcp);
    files.tcp = frame;
  }
  if (auto packages = robot.optionalField("package_paths"))
    for (const JsonReader& p : packages->elements())
      files.packagePaths.push_back(resolvePath(baseDirectory, p.string()));
  if (auto limits = robot.optionalField("joint_limits"))
    files.jointLimits = resolvePath(baseDirectory, limits->string());
  return files;
}

PosePoolParams readPosePool(const JsonReader& pool) {
  pool.allowOnly({"grid_spacing", "random_samples", "seed"});
  PosePoolParams params;
  if (auto spacing = pool.optionalField("grid_spacing"))
    params.gridSpacing = spacing->number(0.005, 10.0);
  if (auto samples = pool.optionalField("random_samples"))
    params.randomSamples = static_cast<int>(samples->integer(0, 100000));
  if (auto seed = pool.optionalField("seed")) params.seed = seed->unsignedInteger();
  return params;
}

/// Reads the array `list` with `read`, rejecting duplicate names.
template <typename T, typename Read>
std::vector<T> readNamedList(const JsonReader& list, bool required, Read read) {
  std::vector<T> out;
  std::set<std::string> names;
  for (const JsonReader& item : list.elements()) {
    out.push_back(read(item));
    if (!names.insert(out.back().name).second)
      item.field("name").fail(ErrorKind::Schema, "duplicate name '" + out.back().name + "'");
  }
  if (required && out.empty()) list.fail(ErrorKind::Schema, "the list must not be empty");
  return out;
}

}  // namespace

Eigen::Isometry3d makePlacement(double x, double y, double z, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

double placementYaw(const Eigen::Isometry3d& X_WO) {
  return std::atan2(X_WO.linear()(1, 0), X_WO.linear()(0, 0));
}

Eigen::Isometry3d SupportRegion::X_WR() const {
  return makePlacement(center.x(), center.y(), z, yaw);
}

Eigen::Vector2d SupportRegion::toRegion(const Eigen::Vector2d& xy_W) const {
  return Eigen::Rotation2Dd(-yaw) * (xy_W - center);
}

Eigen::Vector2d SupportRegion::toWorld(const Eigen::Vector2d& xy_R) const {
  return center + Eigen::Rotation2Dd(yaw) * xy_R;
}

bool SupportRegion::holdsDisc(const Eigen::Vector2d& xy_W, double radius, double inset) const {
  const Eigen::Vector2d local = toRegion(xy_W).cwiseAbs();
  const Eigen::Vector2d limit = (0.5 * size).array() - (inset + radius) + 1e-9;
  return (local.array() <= limit.array()).all();
}

ObjectType ObjectType::cylinder(std::string name, double radius, double height) {
  ObjectType type;
  type.name = std::move(name);
  type.shape = geometry::Shape::cylinder(radius, height);
  type.X_OS = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.5 * height));
  type.radius = radius;
  type.height = height;
  type.grasps.sideHeight = 0.5 * height;
  type.axisymmetric = true;
  return type;
}

Scene Scene::load(const std::string& path) { return parse(readTextFile(path), path); }

bool Scene::isSceneFile(const std::string& path) {
  const nlohmann::json document = readJsonFile(path);
  return document.is_object() && document.contains("support_regions");
}

Scene Scene::parse(const std::string& text, const std::string& path) {
  const nlohmann::json document = parseJson(text, path);
  const JsonReader root(document, path);
  root.allowOnly(
      {"name", "robot", "static_obstacles", "support_regions", "object_types", "pose_pool"});
  const fs::path baseDirectory = fs::path(path).parent_path();

  Scene scene;
  scene.source = path;
  scene.name = root.has("name") ? root.field("name").string() : fs::path(path).stem().string();
  scene.robot = readRobot(root.field("robot"), baseDirectory);
  geometry::TriangleTally triangles("scene");
  if (auto obstacles = root.optionalField("static_obstacles"))
    scene.obstacles = readNamedList<StaticObstacle>(*obstacles, false, [&](const JsonReader& item) {
      return readObstacle(item, baseDirectory, triangles);
    });
  scene.regions = readNamedList<SupportRegion>(root.field("support_regions"), true, readRegion);
  scene.types = readNamedList<ObjectType>(
      root.field("object_types"), true,
      [&](const JsonReader& item) { return readType(item, baseDirectory, triangles); });
  if (auto pool = root.optionalField("pose_pool")) scene.posePool = readPosePool(*pool);
  return scene;
}

TypeId Scene::findType(const std::string& typeName) const {
  for (std::size_t i = 0; i < types.size(); ++i)
    if (types[i].name == typeName) return static_cast<TypeId>(i);
  return kInvalidId;
}

const ObjectType& Scene::type(TypeId id) const {
  if (id < 0 || static_cast<std::size_t>(id) >= types.size())
    throw Error(ErrorKind::InvalidArgument, "type",
                "object type id " + std::to_string(id) + " is out of range (the scene has " +
                    std::to_string(types.size()) + " types)");
  return types[static_cast<std::size_t>(id)];
}

int Scene::supportRegionOf(TypeId typeId, const Eigen::Isometry3d& X_WO) const {
  const double radius = type(typeId).radius;
  const Eigen::Vector3d p = X_WO.translation();
  for (std::size_t i = 0; i < regions.size(); ++i)
    if (std::abs(p.z() - regions[i].z) <= kSurfaceTolerance &&
        regions[i].holdsDisc(p.head<2>(), radius))
      return static_cast<int>(i);
  return -1;
}

std::vector<int> Scene::regionsUnder(TypeId typeId, const Eigen::Vector2d& xy_W) const {
  const double radius = type(typeId).radius;
  std::vector<int> out;
  for (std::size_t i = 0; i < regions.size(); ++i)
    if (regions[i].holdsDisc(xy_W, radius)) out.push_back(static_cast<int>(i));
  return out;
}

int Scene::obstacleHit(TypeId typeId, const Eigen::Isometry3d& X_WO) const {
  const ObjectType& t = type(typeId);
  const Eigen::Isometry3d X_WS = Eigen::Translation3d(0.0, 0.0, kRestingClearance) * X_WO * t.X_OS;
  const geometry::Aabb box = geometry::computeAabb(t.shape, X_WS);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const StaticObstacle& o = obstacles[i];
    if (box.overlaps(geometry::computeAabb(o.shape, o.X_WS)) &&
        geometry::solidsCollide(t.shape, X_WS, o.shape, o.X_WS))
      return static_cast<int>(i);
  }
  return -1;
}

bool Scene::objectsOverlap(TypeId a, const Eigen::Isometry3d& X_WA, TypeId b,
                           const Eigen::Isometry3d& X_WB) const {
  constexpr double eps = 1e-9;
  const ObjectType& ta = type(a);
  const ObjectType& tb = type(b);
  const Eigen::Vector3d pa = X_WA.translation();
  const Eigen::Vector3d pb = X_WB.translation();
  if (pa.z() >= pb.z() + tb.height - eps || pb.z() >= pa.z() + ta.height - eps) return false;
  return (pa.head<2>() - pb.head<2>()).norm() < ta.radius + tb.radius - eps;
}

geometry::Aabb Scene::objectAabb(TypeId typeId, const Eigen::Isometry3d& X_WO) const {
  const ObjectType& t = type(typeId);
  return geometry::computeAabb(t.shape, X_WO * t.X_OS);
}

}  // namespace rearrange::world
