#include "rearrange/world/scene.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/geometry/mesh_loader.hpp"
#include "rearrange/geometry/shape_collision.hpp"
#include "rearrange/world/grasp_set.hpp"

#include "support/error_of.hpp"
#include "support/temp_dir.hpp"

using namespace rearrange;
using namespace rearrange::world;
using rearrange::testing::contains;
using rearrange::testing::errorOf;
using rearrange::testing::TempDir;

namespace {

const std::string kData = REARRANGE_DATA_DIR;

/// A minimal valid scene; `extra` is spliced in as further top-level members.
std::string sceneText(const std::string& types, const std::string& regions,
                      const std::string& extra = "") {
  return R"({"robot": {"urdf": "r.urdf", "planning": "r.json"},
             "support_regions": )" +
         regions + R"(, "object_types": )" + types + extra + "}";
}

const std::string kCylinder =
    R"([{"name": "cyl", "shape": {"type": "cylinder", "radius": 0.03, "height": 0.2}}])";
const std::string kRegion =
    R"([{"name": "table", "center": [0.7, 0.2], "size": [0.4, 0.6], "z": 0.8}])";

/// Loads `text` written to a file in `dir` and returns the Error.
Error sceneError(const TempDir& dir, const std::string& text) {
  const std::string path = dir.write("scene.json", text);
  const Error e = errorOf([&] { Scene::load(path); });
  EXPECT_EQ(e.source(), path);
  return e;
}

}  // namespace

TEST(Scene, LoadsAMinimalSceneWithDefaults) {
  TempDir dir;
  const Scene scene = Scene::load(dir.write("scene.json", sceneText(kCylinder, kRegion)));
  EXPECT_EQ(scene.name, "scene");
  EXPECT_EQ(scene.robot.urdf, dir.file("r.urdf"));
  EXPECT_FALSE(scene.robot.home.has_value());
  ASSERT_EQ(scene.types.size(), 1u);
  const ObjectType& cyl = scene.types[0];
  EXPECT_EQ(cyl.radius, 0.03);
  EXPECT_EQ(cyl.height, 0.2);
  EXPECT_EQ(cyl.grasps.sideCount, 8);
  EXPECT_DOUBLE_EQ(cyl.grasps.sideHeight, 0.1);
  EXPECT_EQ(cyl.grasps.topCount, 0);
  // The collision cylinder is centred half its height above the bottom face.
  EXPECT_NEAR(cyl.X_OS.translation().z(), 0.1, 1e-12);
  ASSERT_EQ(scene.regions.size(), 1u);
  EXPECT_TRUE(scene.regions[0].topGraspsAllowed);
  EXPECT_EQ(scene.regions[0].margin, 0.0);
  EXPECT_EQ(scene.findType("cyl"), 0);
  EXPECT_EQ(scene.findType("cup"), kInvalidId);
}

TEST(Scene, ParseReadsTextAsTheFileItNames) {
  const std::string path = kData + "/scenes/tabletop.json";
  const std::string source = kData + "/scenes/copy.json";
  const Scene parsed = Scene::parse(readTextFile(path), source);
  const Scene loaded = Scene::load(path);
  EXPECT_EQ(parsed.source, source);
  EXPECT_EQ(parsed.name, loaded.name);
  EXPECT_EQ(parsed.robot.urdf, loaded.robot.urdf);
  ASSERT_EQ(parsed.obstacles.size(), loaded.obstacles.size());
  EXPECT_EQ(parsed.obstacles[1].meshFile, loaded.obstacles[1].meshFile);
  const Error e = errorOf([&] { Scene::parse("", source); });
  EXPECT_EQ(e.kind(), ErrorKind::Parse);
  EXPECT_EQ(e.source(), source);
}

TEST(Scene, DataScenesLoad) {
  for (const char* name : {"tabletop", "shelf", "shelf-deep", "beer"}) {
    SCOPED_TRACE(name);
    const Scene scene = Scene::load(kData + "/scenes/" + name + ".json");
    EXPECT_EQ(scene.name, name);
    EXPECT_TRUE(std::filesystem::exists(scene.robot.urdf)) << scene.robot.urdf;
    EXPECT_TRUE(std::filesystem::exists(scene.robot.planning)) << scene.robot.planning;
    EXPECT_FALSE(scene.regions.empty());
    EXPECT_NE(scene.findType("cylinder"), kInvalidId);
    const ObjectType& cyl = scene.type(scene.findType("cylinder"));
    EXPECT_TRUE(cyl.axisymmetric);
    if (std::string(name) == "shelf") {  // the paper's cups and its five frontal side grasps
      EXPECT_EQ(cyl.radius, 0.02);
      EXPECT_EQ(cyl.height, 0.14);
      EXPECT_EQ(cyl.grasps.sideCount, 5);
      EXPECT_EQ(cyl.grasps.topCount, 0);
      EXPECT_NEAR(GraspSet(cyl).grasp(2).angle, EIGEN_PI, 1e-6);  // the frontal approach
      continue;
    }
    EXPECT_EQ(cyl.radius, 0.03);
    EXPECT_EQ(cyl.height, 0.20);
    EXPECT_GE(cyl.grasps.sideCount, 8);
  }
}

TEST(Scene, TabletopHasAMeshObstacle) {
  const Scene scene = Scene::load(kData + "/scenes/tabletop.json");
  bool mesh = false;
  for (const StaticObstacle& o : scene.obstacles)
    if (o.shape.kind == geometry::ShapeKind::Mesh) {
      mesh = true;
      EXPECT_FALSE(o.shape.mesh->triangles.empty());
      EXPECT_TRUE(std::filesystem::exists(o.meshFile));
    }
  EXPECT_TRUE(mesh);
  EXPECT_TRUE(scene.regions[0].topGraspsAllowed);
}

TEST(Scene, BeerIsAMeshInsideItsPlacementCylinder) {
  const Scene scene = Scene::load(kData + "/scenes/beer.json");
  const TypeId beer = scene.findType("beer");
  ASSERT_NE(beer, kInvalidId);
  const ObjectType& t = scene.type(beer);
  EXPECT_EQ(t.shape.kind, geometry::ShapeKind::Mesh);
  EXPECT_EQ(t.radius, 0.033);
  EXPECT_EQ(t.height, 0.12);
  EXPECT_TRUE(t.axisymmetric);  // declared: a can
  const geometry::Aabb box = scene.objectAabb(beer, makePlacement(0.6, -0.1, 0.75));
  EXPECT_NEAR(box.min.z(), 0.75, 1e-6);
  EXPECT_NEAR(box.max.z(), 0.87, 1e-6);
  EXPECT_NEAR(box.max.x(), 0.633, 1e-3);
  // Four shelf bins at two heights and a table beside them.
  int bins = 0, table = 0;
  for (const SupportRegion& r : scene.regions) (r.topGraspsAllowed ? table : bins)++;
  EXPECT_GE(bins, 4);
  EXPECT_GE(table, 1);
}

TEST(Scene, ShelfHoldsTwelveObjectsThreeDeepWithTheBackOnesOccluded) {
  const Scene scene = Scene::load(kData + "/scenes/shelf-deep.json");
  const TypeId cyl = scene.findType("cylinder");
  ASSERT_EQ(scene.regions.size(), 1u);
  const SupportRegion& bin = scene.regions[0];
  EXPECT_FALSE(bin.topGraspsAllowed);
  const double spacing = 0.095;
  std::vector<Eigen::Isometry3d> grid;
  for (int row = 0; row < 3; ++row)      // depth, towards +x (away from the robot)
    for (int col = 0; col < 4; ++col) {  // width, along y
      const Eigen::Vector2d xy =
          bin.toWorld(Eigen::Vector2d((row - 1) * spacing, (col - 1.5) * spacing));
      grid.push_back(makePlacement(xy.x(), xy.y(), bin.z));
    }
  for (std::size_t i = 0; i < grid.size(); ++i) {
    EXPECT_EQ(scene.supportRegionOf(cyl, grid[i]), 0) << i;
    EXPECT_TRUE(bin.holdsDisc(grid[i].translation().head<2>(), 0.03, bin.margin)) << i;
    EXPECT_EQ(scene.obstacleHit(cyl, grid[i]), -1) << i;
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_FALSE(scene.objectsOverlap(cyl, grid[i], cyl, grid[j]));
  }
  // From the open front (-x), the straight line to a back object passes through the front one.
  for (int col = 0; col < 4; ++col) {
    const Eigen::Vector3d back = grid[8 + col].translation(), front = grid[col].translation();
    EXPECT_GT(back.x(), front.x());
    EXPECT_NEAR(back.y(), front.y(), 1e-9);
  }
  // The top board leaves no room above an object for an overhand grasp (gripper ≈ 0.135 m long).
  double lowestAbove = 1e9;
  for (const StaticObstacle& o : scene.obstacles) {
    const geometry::Aabb box = geometry::computeAabb(o.shape, o.X_WS);
    const Eigen::Vector3d c = grid[5].translation();
    if (box.min.x() <= c.x() && c.x() <= box.max.x() && box.min.y() <= c.y() &&
        c.y() <= box.max.y() && box.min.z() > c.z())
      lowestAbove = std::min(lowestAbove, box.min.z());
  }
  EXPECT_LT(lowestAbove - (bin.z + 0.20), 0.135);
}

TEST(Scene, RegionGeometryWithYaw) {
  SupportRegion r;
  r.center = Eigen::Vector2d(1.0, 2.0);
  r.size = Eigen::Vector2d(0.4, 0.2);
  r.yaw = EIGEN_PI / 2;  // the region's x axis is world +y
  r.z = 0.5;
  const Eigen::Vector2d corner = r.toWorld(Eigen::Vector2d(0.2, 0.1));
  EXPECT_NEAR(corner.x(), 0.9, 1e-12);
  EXPECT_NEAR(corner.y(), 2.2, 1e-12);
  EXPECT_TRUE(r.toRegion(corner).isApprox(Eigen::Vector2d(0.2, 0.1)));
  EXPECT_TRUE(r.holdsDisc(Eigen::Vector2d(1.0, 2.17), 0.03));   // along world y: 0.2 half extent
  EXPECT_FALSE(r.holdsDisc(Eigen::Vector2d(1.08, 2.0), 0.03));  // along world x: 0.1 half extent
  EXPECT_FALSE(r.holdsDisc(Eigen::Vector2d(1.0, 2.17), 0.03, 0.01));
  EXPECT_TRUE(r.X_WR().translation().isApprox(Eigen::Vector3d(1.0, 2.0, 0.5)));
}

TEST(Scene, SupportObstacleAndOverlapQueries) {
  const Scene scene = Scene::load(kData + "/scenes/tabletop.json");
  const TypeId cyl = scene.findType("cylinder");
  const SupportRegion& top = scene.regions[0];
  const Eigen::Isometry3d onTable = makePlacement(top.center.x(), top.center.y(), top.z);
  EXPECT_EQ(scene.supportRegionOf(cyl, onTable), 0);
  EXPECT_EQ(scene.supportRegionOf(cyl, makePlacement(top.center.x(), top.center.y(), top.z + 0.01)),
            -1);
  EXPECT_EQ(scene.supportRegionOf(cyl, makePlacement(2.0, 0.0, top.z)), -1);
  // Resting on the table is not a collision with it; sinking into it is.
  EXPECT_EQ(scene.obstacleHit(cyl, onTable), -1);
  const Eigen::Isometry3d sunk = makePlacement(top.center.x(), top.center.y(), top.z - 0.01);
  ASSERT_GE(scene.obstacleHit(cyl, sunk), 0);
  EXPECT_EQ(scene.obstacles[static_cast<std::size_t>(scene.obstacleHit(cyl, sunk))].name, "table");
  // Standing in the bowl (a mesh) collides with it.
  int bowl = -1;
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i)
    if (scene.obstacles[i].name == "bowl") bowl = static_cast<int>(i);
  ASSERT_GE(bowl, 0);
  const Eigen::Vector3d b = scene.obstacles[static_cast<std::size_t>(bowl)].X_WS.translation();
  EXPECT_EQ(scene.obstacleHit(cyl, makePlacement(b.x(), b.y(), top.z)), bowl);
  EXPECT_EQ(scene.obstacleHit(cyl, makePlacement(b.x() - 0.06, b.y(), top.z)), bowl);  // on its rim
  EXPECT_EQ(scene.obstacleHit(cyl, makePlacement(b.x() - 0.12, b.y(), top.z)), -1);

  // Overlap of upright cylinders: planar distance against the radii, heights against each other.
  const Eigen::Isometry3d a = makePlacement(0.6, 0.0, 0.8);
  EXPECT_TRUE(scene.objectsOverlap(cyl, a, cyl, a));
  EXPECT_TRUE(scene.objectsOverlap(cyl, a, cyl, makePlacement(0.659, 0.0, 0.8)));
  EXPECT_FALSE(scene.objectsOverlap(cyl, a, cyl, makePlacement(0.66, 0.0, 0.8)));  // touching
  EXPECT_FALSE(scene.objectsOverlap(cyl, a, cyl, makePlacement(0.6, 0.0, 1.0)));   // stacked
  EXPECT_TRUE(scene.objectsOverlap(cyl, a, cyl, makePlacement(0.6, 0.0, 0.99)));
  const geometry::Aabb box = scene.objectAabb(cyl, a);
  EXPECT_TRUE(box.min.isApprox(Eigen::Vector3d(0.57, -0.03, 0.8)));
  EXPECT_TRUE(box.max.isApprox(Eigen::Vector3d(0.63, 0.03, 1.0)));
  EXPECT_EQ(errorOf([&] { scene.type(5); }).kind(), ErrorKind::InvalidArgument);
}

TEST(Scene, PlacementYawRoundTrips) {
  for (double yaw : {0.0, 0.3, -2.0, 3.1}) {
    const Eigen::Isometry3d X = makePlacement(1, 2, 3, yaw);
    EXPECT_NEAR(placementYaw(X), yaw, 1e-12);
    EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  }
}

// ---- Errors: one per kind, each naming the file and the JSON path of the culprit.

TEST(SceneErrors, MissingFileIsIo) {
  TempDir dir;
  const Error e = errorOf([&] { Scene::load(dir.file("absent.json")); });
  EXPECT_EQ(e.kind(), ErrorKind::Io);
  EXPECT_EQ(e.source(), dir.file("absent.json"));
}

TEST(SceneErrors, MalformedJsonIsParse) {
  TempDir dir;
  EXPECT_EQ(sceneError(dir, "{\"robot\": }").kind(), ErrorKind::Parse);
  EXPECT_EQ(sceneError(dir, "").kind(), ErrorKind::Parse);
}

TEST(SceneErrors, MissingFieldIsSchemaWithPath) {
  TempDir dir;
  const Error e = sceneError(
      dir, sceneText(R"([{"name": "c", "shape": {"type": "cylinder", "radius": 0.03}}])", kRegion));
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.reason(), "object_types[0].shape")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "'height'")) << e.reason();
}

TEST(SceneErrors, WrongTypeIsSchemaWithPath) {
  TempDir dir;
  const Error e = sceneError(
      dir, sceneText(kCylinder,
                     R"([{"name": "t", "center": [0.7, "0.2"], "size": [0.4, 0.6], "z": 0.8}])"));
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.reason(), "support_regions[0].center[1]")) << e.reason();
}

TEST(SceneErrors, OutOfRangeValuesAreSchema) {
  TempDir dir;
  const std::string negative =
      R"([{"name": "c", "shape": {"type": "cylinder", "radius": -0.03, "height": 0.2}}])";
  EXPECT_TRUE(contains(sceneError(dir, sceneText(negative, kRegion)).reason(),
                       "object_types[0].shape.radius"));
  const std::string tooHigh =
      R"([{"name": "c", "shape": {"type": "cylinder", "radius": 0.03, "height": 0.2}, "grasps": {"side": {"height": 0.3}}}])";
  EXPECT_TRUE(
      contains(sceneError(dir, sceneText(tooHigh, kRegion)).reason(), "grasps.side.height"));
  const std::string noGrasp =
      R"([{"name": "c", "shape": {"type": "cylinder", "radius": 0.03, "height": 0.2}, "grasps": {"side": {"count": 0}}}])";
  EXPECT_EQ(sceneError(dir, sceneText(noGrasp, kRegion)).kind(), ErrorKind::Schema);
  const std::string wideMargin =
      R"([{"name": "t", "center": [0, 0], "size": [0.4, 0.2], "z": 0.8, "margin": 0.1}])";
  EXPECT_TRUE(contains(sceneError(dir, sceneText(kCylinder, wideMargin)).reason(),
                       "support_regions[0].margin"));
  EXPECT_EQ(sceneError(dir, sceneText(kCylinder, "[]")).kind(), ErrorKind::Schema);
  const Error absurd = sceneError(
      dir, sceneText(kCylinder,
                     R"([{"name": "t", "center": [1e30, 0], "size": [0.4, 0.6], "z": 0.8}])"));
  EXPECT_EQ(absurd.kind(), ErrorKind::Schema);
}

TEST(SceneErrors, UnknownFieldAndShapeTypeAreSchema) {
  TempDir dir;
  const Error field =
      sceneError(dir, sceneText(kCylinder, kRegion, R"(, "pose_pool": {"grid_spacin": 0.1})"));
  EXPECT_EQ(field.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(field.reason(), "'grid_spacin'")) << field.reason();
  const Error shape = sceneError(
      dir,
      sceneText(
          kCylinder, kRegion,
          R"(, "static_obstacles": [{"name": "o", "shape": {"type": "cone"}, "pose": {"xyz": [0, 0, 0]}}])"));
  EXPECT_EQ(shape.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(shape.reason(), "static_obstacles[0].shape.type")) << shape.reason();
}

TEST(Scene, SymmetryDefaultsToAxialForCylindersAndCanBeDeclared) {
  TempDir dir;
  const auto load = [&](const std::string& types) {
    return Scene::load(dir.write("scene.json", sceneText(types, kRegion)));
  };
  EXPECT_TRUE(load(kCylinder).types[0].axisymmetric);
  EXPECT_FALSE(
      load(R"([{"name": "cyl", "shape": {"type": "cylinder", "radius": 0.03, "height": 0.2},
                "symmetry": "none"}])")
          .types[0]
          .axisymmetric);
  const std::string can =
      R"([{"name": "can", "shape": {"type": "mesh", "file": ")" + kData +
      R"(/meshes/beer_can.obj"}, "placement": {"radius": 0.033, "height": 0.12})";
  EXPECT_FALSE(load(can + "}]").types[0].axisymmetric);  // a mesh only when declared
  EXPECT_TRUE(load(can + R"(, "symmetry": "axial"}])").types[0].axisymmetric);
  const Error bad =
      sceneError(dir, sceneText(R"([{"name": "cyl", "shape": {"type": "cylinder", "radius": 0.03,
                          "height": 0.2}, "symmetry": "radial"}])",
                                kRegion));
  EXPECT_EQ(bad.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(bad.reason(), "object_types[0].symmetry")) << bad.reason();
  EXPECT_TRUE(contains(bad.reason(), "'radial'")) << bad.reason();
}

TEST(SceneErrors, DuplicateNamesAreSchema) {
  TempDir dir;
  const std::string twice =
      R"([{"name": "t", "center": [0.7, 0.2], "size": [0.4, 0.6], "z": 0.8},
          {"name": "t", "center": [0.7, 0.9], "size": [0.4, 0.6], "z": 0.8}])";
  const Error e = sceneError(dir, sceneText(kCylinder, twice));
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.reason(), "support_regions[1].name")) << e.reason();
}

TEST(SceneErrors, OverflowingNumberIsNonFinite) {
  TempDir dir;
  const Error e = sceneError(
      dir, sceneText(kCylinder,
                     R"([{"name": "t", "center": [0.7, 0.2], "size": [0.4, 0.6], "z": 1e400}])"));
  EXPECT_EQ(e.kind(), ErrorKind::NonFinite);
}

TEST(SceneErrors, MissingMeshIsMissingMeshWithPath) {
  TempDir dir;
  const Error e = sceneError(
      dir,
      sceneText(
          kCylinder, kRegion,
          R"(, "static_obstacles": [{"name": "o", "shape": {"type": "mesh", "file": "none.obj"}, "pose": {"xyz": [0, 0, 0]}}])"));
  EXPECT_EQ(e.kind(), ErrorKind::MissingMesh);
  EXPECT_TRUE(contains(e.reason(), "static_obstacles[0].shape.file")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), dir.file("none.obj"))) << e.reason();
}

/// An OBJ file of `triangles` faces over three vertices.
void writeObj(const std::string& path, std::size_t triangles) {
  std::string text = "v 0 0 0\nv 0.01 0 0\nv 0 0.01 0\n";
  for (std::size_t i = 0; i < triangles; ++i) text += "f 1 2 3\n";
  writeFileAtomically(path, text);
}

std::string meshObstacles(const std::string& file, int count) {
  std::string list;
  for (int i = 0; i < count; ++i)
    list += std::string(i ? ", " : "") + R"({"name": "o)" + std::to_string(i) +
            R"(", "shape": {"type": "mesh", "file": ")" + file +
            R"("}, "pose": {"xyz": [0, 0, 0]}})";
  return R"(, "static_obstacles": [)" + list + "]";
}

TEST(SceneErrors, TrianglesAreBoundedPerMeshAndPerScene) {
  // Before: any mesh within the file-size limit was loaded (4.9 M triangles: 3.5 GB, > 60 s).
  TempDir dir;
  writeObj(dir.file("big.obj"), geometry::kMaxMeshTriangles + 1);
  Error e = sceneError(dir, sceneText(kCylinder, kRegion, meshObstacles("big.obj", 1)));
  EXPECT_EQ(e.kind(), ErrorKind::MissingMesh);
  EXPECT_TRUE(contains(e.reason(), "static_obstacles[0].shape.file")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), std::to_string(geometry::kMaxMeshTriangles + 1) + " triangles"))
      << e.reason();
  // Each mesh within its bound, five references to one together beyond the scene's.
  writeObj(dir.file("part.obj"), geometry::kMaxModelTriangles / 5 + 1);
  e = sceneError(dir, sceneText(kCylinder, kRegion, meshObstacles("part.obj", 5)));
  EXPECT_EQ(e.kind(), ErrorKind::MissingMesh);
  EXPECT_TRUE(contains(e.reason(), "static_obstacles[4].shape.file")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "a scene may hold")) << e.reason();
  const std::string four = sceneText(kCylinder, kRegion, meshObstacles("part.obj", 4));
  EXPECT_EQ(Scene::load(dir.write("four.json", four)).obstacles.size(), 4u);
}

TEST(SceneErrors, ShapeLengthsAndMeshVerticesAreBoundedNamingTheSceneAndPath) {
  // Before: a radius of 1e-10 (positive; 1e-320 is now refused by the JSON reader) passed, and a
  // derived shape failed later as "shape: cylinder length 0"; a vertex of 1e300 (infinite once
  // assimp read it as a float) or 1e30 was called "non-finite", or accepted, by the obstacle's name
  // alone.
  TempDir dir;
  const std::string tiny =
      R"([{"name": "c", "shape": {"type": "cylinder", "radius": 1e-10, "height": 0.2}}])";
  Error e = sceneError(dir, sceneText(tiny, kRegion));
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.reason(), "object_types[0].shape.radius: ")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "is out of range [0.0001, 1000]")) << e.reason();
  const std::string post =
      R"(, "static_obstacles": [{"name": "post", "shape": {"type": "box", "size": [0.1, 0.1, 2000]}, "pose": {"xyz": [0, 0, 0]}}])";
  e = sceneError(dir, sceneText(kCylinder, kRegion, post));
  EXPECT_TRUE(contains(e.reason(), "static_obstacles[0].shape.size[2]: 2000 is out of range"))
      << e.reason();
  for (const std::string far : {"1e300", "1e30"}) {
    writeFileAtomically(dir.file("far.obj"), "v 0 0 0\nv " + far + " 0 0\nv 0 0.01 0\nf 1 2 3\n");
    e = sceneError(dir, sceneText(kCylinder, kRegion, meshObstacles("far.obj", 1)));
    EXPECT_EQ(e.kind(), ErrorKind::MissingMesh);
    EXPECT_TRUE(contains(e.reason(), "static_obstacles[0].shape.file")) << e.reason();
    EXPECT_TRUE(contains(e.reason(), "is out of range: each coordinate must lie within +-1000 m"))
        << e.reason();
    EXPECT_FALSE(contains(e.reason(), "non-finite")) << e.reason();
  }
}

TEST(SceneErrors, MeshOutsideItsPlacementCylinderIsSchema) {
  TempDir dir;
  const std::string can = kData + "/meshes/beer_can.obj";
  // In millimetres by mistake: 1000 times too large.
  const std::string types =
      R"([{"name": "beer", "shape": {"type": "mesh", "file": ")" + can +
      R"(", "scale": 1000}, "placement": {"radius": 0.033, "height": 0.12}}])";
  const Error e = sceneError(dir, sceneText(types, kRegion));
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.reason(), "placement cylinder")) << e.reason();
  // A mesh type needs a placement cylinder; a cylinder type refuses one.
  const std::string noPlacement =
      R"([{"name": "beer", "shape": {"type": "mesh", "file": ")" + can + R"("}}])";
  EXPECT_TRUE(contains(sceneError(dir, sceneText(noPlacement, kRegion)).reason(), "'placement'"));
  const std::string cylinderPlacement =
      R"([{"name": "c", "shape": {"type": "cylinder", "radius": 0.03, "height": 0.2}, "placement": {"radius": 0.03, "height": 0.2}}])";
  EXPECT_EQ(sceneError(dir, sceneText(cylinderPlacement, kRegion)).kind(), ErrorKind::Schema);
}

TEST(SceneErrors, HomeAndPosePoolAreRead) {
  TempDir dir;
  const std::string text =
      R"({"robot": {"urdf": "/abs/r.urdf", "planning": "p.json", "home": [0.1, -0.2]},
      "support_regions": )" +
      kRegion + R"(, "object_types": )" + kCylinder +
      R"(, "pose_pool": {"grid_spacing": 0.07, "random_samples": 12, "seed": 99}})";
  const Scene scene = Scene::load(dir.write("s.json", text));
  EXPECT_EQ(scene.robot.urdf, "/abs/r.urdf");
  ASSERT_TRUE(scene.robot.home.has_value());
  EXPECT_EQ(*scene.robot.home, Eigen::Vector2d(0.1, -0.2));
  EXPECT_EQ(scene.posePool.gridSpacing, 0.07);
  EXPECT_EQ(scene.posePool.randomSamples, 12);
  EXPECT_EQ(scene.posePool.seed, 99u);
}

TEST(SceneErrors, AMoveItRobotIsReadWithItsChoices) {
  TempDir dir;
  auto scene = [&](const std::string& robot) {
    return R"({"robot": )" + robot + R"(, "support_regions": )" + kRegion +
           R"(, "object_types": )" + kCylinder + "}";
  };
  const Scene s = Scene::load(dir.write(
      "s.json", scene(R"({"urdf": "u/r.urdf", "srdf": "c/r.srdf", "group": "arm", "home": "ready",
                "states": {"hand": "open"}, "package_paths": ["pkgs"], "joint_limits": "c/l.yaml",
                "tcp": {"link": "flange", "xyz": [0, 0, 0.1], "rpy": [0, 0, 1.5707963267948966]}})")));
  EXPECT_EQ(s.robot.planning, dir.file("c/r.srdf"));
  EXPECT_EQ(s.robot.group, "arm");
  EXPECT_EQ(s.robot.homeState, "ready");
  EXPECT_FALSE(s.robot.home.has_value());
  EXPECT_EQ(s.robot.states, (std::map<std::string, std::string>{{"hand", "open"}}));
  EXPECT_EQ(s.robot.packagePaths, std::vector<std::string>{dir.file("pkgs")});
  EXPECT_EQ(s.robot.jointLimits, dir.file("c/l.yaml"));
  ASSERT_TRUE(s.robot.tcp.has_value());
  EXPECT_EQ(s.robot.tcp->name, "tcp");
  EXPECT_EQ(s.robot.tcp->link, "flange");
  EXPECT_TRUE(s.robot.tcp->X_LT.translation().isApprox(Eigen::Vector3d(0, 0, 0.1)));
  EXPECT_TRUE((s.robot.tcp->X_LT.linear() * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));

  struct Row {
    std::string robot, message;
  };
  for (
      const Row& row : std::vector<Row>{
          {R"({"urdf": "r.urdf"})", "'planning' (JSON or SRDF) or 'srdf'"},
          {R"({"urdf": "r.urdf", "planning": "p.json", "srdf": "r.srdf"})", "or 'srdf'"},
          {R"({"urdf": "r.urdf", "srdf": "r.xml"})", "an SRDF's name ends in '.srdf'"},
          {R"({"urdf": "r.urdf", "srdf": "r.srdf", "tcp": {"link": "f", "xyz": [0, 0]}})", "xyz"},
          {R"({"urdf": "r.urdf", "srdf": "r.srdf", "tcp": {"link": "f", "xyz": [0, 0, 0], "frame": "x"}})",
           "frame"},
          {R"({"urdf": "r.urdf", "srdf": "r.srdf", "states": ["open"]})", "state names by group"},
      }) {
    const Error e = sceneError(dir, scene(row.robot));
    EXPECT_EQ(e.kind(), ErrorKind::Schema) << row.robot;
    EXPECT_TRUE(contains(e.what(), row.message)) << row.robot << ": " << e.what();
  }
}
