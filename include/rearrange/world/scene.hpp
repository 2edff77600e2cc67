#pragma once
/// @file
/// Scene: the fixed part of an environment. Static obstacles, the support regions objects rest
/// on, the object types (shape, placement cylinder, grasp-set parameters), the robot's files,
/// an optional home configuration, and the pose-pool parameters. Loaded from JSON with full
/// validation.
///
/// Frames and units: metres and radians; the world frame W is the robot's base frame (x forward,
/// y left, z up). An object's frame O has its origin at the centre of the object's bottom face,
/// +z up along its axis; a placement X_WO has z = the support surface height and only a yaw
/// rotation (makePlacement()).
///
/// @par Scene file format (JSON)
/// @code{.json}
/// {
///   "name": "tabletop",                         // optional
///   "robot": {
///     "urdf": "../robots/sda10f.urdf",          // paths relative to the scene file
///     "planning": "../robots/sda10f.planning.json",
///     "home": [0, 0, 0, 0, 0, 0, 0]             // optional: replaces the planning file's home
///   },
///   // or a MoveIt configuration as it comes (robot/srdf.hpp, docs/robots.md):
///   "robot": {
///     "urdf": "../robots/arm/urdf/arm.urdf",
///     "srdf": "../robots/arm/config/arm.srdf",  // instead of "planning" (which may be an SRDF)
///     "group": "arm",                           // optional: the planning group
///     "home": "ready",                          // optional: the home's group_state ("home")
///     "states": {"hand": "open"},               // optional: other groups' states, held fixed
///     "tcp": {"link": "flange", "xyz": [0, 0, 0.1], "rpy": [0, 0, 0],  // optional: the TCP
///             "name": "tcp"},                   // frame, added below `link` (name: "tcp")
///     "package_paths": ["../robots"],           // optional: where package:// URIs are found
///     "joint_limits": "limits.yaml"             // optional (joint_limits.yaml beside the SRDF)
///   },
///   "static_obstacles": [                       // optional
///     {"name": "table", "shape": {"type": "box", "size": [0.6, 1.0, 0.8]},
///      "pose": {"xyz": [0.75, 0.25, 0.4], "rpy": [0, 0, 0]}},  // rpy optional (URDF order)
///     {"name": "post", "shape": {"type": "cylinder", "radius": 0.02, "length": 0.3},
///      "pose": {"xyz": [0.5, 0.0, 0.95]}},
///     {"name": "bowl", "shape": {"type": "mesh", "file": "../meshes/bowl.obj", "scale": 1.0},
///      "pose": {"xyz": [0.8, 0.5, 0.8]}}        // scale: a number or [sx, sy, sz]
///   ],
///   "support_regions": [                        // at least one
///     {"name": "table_top",
///      "center": [0.7, 0.25],                   // world x, y of the rectangle's centre
///      "size": [0.4, 0.8],                      // full extents along the rectangle's own x, y
///      "yaw": 0.0,                              // optional (0): its x axis against world x
///      "z": 0.80,                               // surface height
///      "top_grasps": true,                      // optional (true): overhand grasps allowed
///      "margin": 0.01}                          // optional (0): pool poses keep off the edges
///   ],
///   "object_types": [                           // at least one
///     {"name": "cylinder",
///      "shape": {"type": "cylinder", "radius": 0.03, "height": 0.20},
///      "grasps": {                              // optional
///        "side": {"count": 8, "height": 0.10,   // optional (default 8 at h/2); height in (0, h]
///                 "yaw_range": [0, 6.283185307179586]},  // optional, default the full circle
///        "top": {"count": 4, "depth": 0.03},    // optional block; omitted = no top grasps
///        "pre_grasp_distance": 0.08}},          // optional (default 0.08)
///     {"name": "beer",
///      "shape": {"type": "mesh", "file": "../meshes/beer_can.obj", "scale": 1.0},
///      "placement": {"radius": 0.033, "height": 0.12},  // meshes only (required for them)
///      "symmetry": "axial",                     // optional: "axial" or "none" (default: axial
///                                               // for cylinders, none for meshes)
///      "grasps": {"side": {"count": 8, "height": 0.08}}}
///   ],
///   "pose_pool": {"grid_spacing": 0.05, "random_samples": 50, "seed": 1}  // optional
/// }
/// @endcode
/// Unknown fields are rejected (a misspelt optional field would otherwise be silently ignored).
/// A mesh object's vertices are in its object frame O; they must lie within its placement
/// cylinder (this catches a wrong scale or origin). Names are unique within each list.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/core/error.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/geometry/shape.hpp"

namespace rearrange::world {

/// Tolerance (m) within which a placement's z counts as resting on a support surface.
inline constexpr double kSurfaceTolerance = 1e-4;
/// A resting object is tested against static obstacles lifted by this much (m), so that the
/// surface it stands on does not count as a collision.
inline constexpr double kRestingClearance = 1e-3;
/// X_WO for an object resting at (x, y, z) with rotation `yaw` (rad) about world z.
Eigen::Isometry3d makePlacement(double x, double y, double z, double yaw = 0.0);
/// The yaw (rad, in (-π, π]) of a placement made by makePlacement().
double placementYaw(const Eigen::Isometry3d& X_WO);

/// A shape fixed in the world.
struct StaticObstacle {
  std::string name;
  geometry::Shape shape;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  ///< shape frame S in the world
  std::string meshFile;  ///< resolved path of a mesh obstacle's file (empty for primitives)
};

/// A horizontal rectangle objects may rest on. Its frame R has its origin at the rectangle's
/// centre on the surface, x and y along its sides (rotated by `yaw` about world z), z up.
struct SupportRegion {
  std::string name;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< world x, y of the centre (m)
  Eigen::Vector2d size = Eigen::Vector2d::Zero();    ///< full extents along R's x and y (m)
  double yaw = 0.0;                                  ///< R's x axis against world x (rad)
  double z = 0.0;                                    ///< surface height (m)
  bool topGraspsAllowed = true;                      ///< overhand grasps allowed above it
  double margin = 0.0;  ///< pool placements keep this clearance from the edges (m)

  /// X_WR, the region frame in the world.
  Eigen::Isometry3d X_WR() const;
  /// A world point's (x, y) in R's coordinates.
  Eigen::Vector2d toRegion(const Eigen::Vector2d& xy_W) const;
  /// A point of R's plane in world (x, y).
  Eigen::Vector2d toWorld(const Eigen::Vector2d& xy_R) const;
  /// True iff a disc of `radius` centred at world (x, y) lies in the rectangle shrunk by `inset`
  /// on every side (touching the boundary counts as inside).
  bool holdsDisc(const Eigen::Vector2d& xy_W, double radius, double inset = 0.0) const;
};

/// Parameters of an object type's grasp set (see GraspSet for the transforms).
struct GraspParams {
  int sideCount = 8;                 ///< side grasps at evenly spaced yaw angles (0: none)
  double sideHeight = 0.0;           ///< grasp height hg above the object's bottom (m)
  double sideYawMin = 0.0;           ///< first side-grasp angle (rad)
  double sideYawMax = 2 * EIGEN_PI;  ///< angles are yawMin + i (yawMax - yawMin) / count, i < count
  int topCount = 0;                ///< top grasps at evenly spaced yaw angles in [0, π) (0: none)
  double topDepth = 0.0;           ///< TCP depth below the object's top for top grasps (m)
  double preGraspDistance = 0.08;  ///< pre-grasp retreat along -z of the gripper (m)
};

/// A kind of movable object.
struct ObjectType {
  std::string name;
  geometry::Shape shape;                                   ///< collision shape, in its frame S
  Eigen::Isometry3d X_OS = Eigen::Isometry3d::Identity();  ///< S in the object frame O
  double radius = 0.0;  ///< placement cylinder radius (m): footprint and overlap
  double height = 0.0;  ///< placement cylinder height (m)
  GraspParams grasps;
  std::string meshFile;  ///< resolved path of a mesh type's file (empty for cylinders)
  /// The shape is symmetric about O's z axis, so grasps that differ only by a rotation about it
  /// hold the object in the same space (GraspSet::graspClass): a move may regrasp it.
  bool axisymmetric = false;

  /// An upright cylinder type: shape = placement cylinder, side grasps at half height,
  /// axisymmetric.
  static ObjectType cylinder(std::string name, double radius, double height);
};

/// A tool centre point given beside the URDF: a frame fixed to `link` at X_LT, which becomes the
/// planning group's tip (grasps are defined at it).
struct TcpFrame {
  std::string name = "tcp";  ///< the frame's link name; the URDF must not have it
  std::string link;
  Eigen::Isometry3d X_LT = Eigen::Isometry3d::Identity();
};

/// The robot's files and the choices among what they define. Paths are resolved (absolute or
/// relative to the working directory); empty strings and containers mean "as the files say".
struct RobotFiles {
  std::string urdf;                     ///< resolved path of the URDF
  std::string planning;                 ///< resolved path of the planning file (JSON or SRDF)
  std::optional<Eigen::VectorXd> home;  ///< home configuration override (rad), if given
  std::string homeState;  ///< the planning group's group_state that is home (SRDF; "home")
  std::string group;      ///< the SRDF's planning group (""; the one group with a chain)
  std::map<std::string, std::string> states;  ///< other SRDF groups' states, by group
  std::optional<TcpFrame> tcp;
  std::vector<std::string> packagePaths;  ///< searched for package:// URIs, before ROS_PACKAGE_PATH
  std::string jointLimits;  ///< a joint_limits.yaml ("": the one beside the planning file)
};

/// How PosePool::generate() samples placements.
struct PosePoolParams {
  double gridSpacing = 0.05;  ///< spacing of the dense grid on every region (m)
  int randomSamples = 0;      ///< random draws per region and object type
  std::uint64_t seed = 1;     ///< seed of the random draws
};

/// The fixed part of an environment (see the file comment for the JSON format).
/// Plain data: a scene built in code is not validated; Scene::load() validates everything.
struct Scene {
  std::string name;
  std::string source;  ///< the file it was loaded from (empty if built in code)
  RobotFiles robot;
  std::vector<StaticObstacle> obstacles;
  std::vector<SupportRegion> regions;
  std::vector<ObjectType> types;
  PosePoolParams posePool;

  /// Loads and validates a scene file; relative paths in it are resolved against its directory.
  /// @throws Error with the file and the reason: Io (unreadable), Parse (malformed JSON),
  ///         Schema (a missing, unknown, wrong-typed or out-of-range field, named by its JSON
  ///         path), NonFinite, MissingMesh (a mesh that cannot be loaded, or meshes of more than
  ///         geometry::kMaxMeshTriangles each or geometry::kMaxModelTriangles together).
  static Scene load(const std::string& path);
  /// As load() for `text`, the JSON contents of the file `source`: `source` names the file in
  /// messages and relative paths are resolved against its directory (the file itself is not read).
  /// @throws Error as load(), except Io for the scene file itself.
  static Scene parse(const std::string& text, const std::string& source);
  /// True iff the JSON file at `path` is a scene file (its root has "support_regions"), false for
  /// another JSON document (a robot's planning file). Read within the bounds every JSON file is
  /// read within.
  /// @throws Error(Io) when the file cannot be read, Error(Parse) when it is not such JSON.
  static bool isSceneFile(const std::string& path);

  /// The id of the object type called `name`, or kInvalidId.
  TypeId findType(const std::string& name) const;
  /// The object type with id `type`.
  /// @throws Error(InvalidArgument) for an id out of range.
  const ObjectType& type(TypeId type) const;

  /// Index of the first support region an object of `type` at X_WO rests on (z within
  /// kSurfaceTolerance of the surface, footprint inside the rectangle), or -1.
  int supportRegionOf(TypeId type, const Eigen::Isometry3d& X_WO) const;
  /// Indices of the regions whose rectangle holds the footprint of `type` at world (x, y),
  /// whatever their height.
  std::vector<int> regionsUnder(TypeId type, const Eigen::Vector2d& xy_W) const;
  /// Index of the first static obstacle that an object of `type` resting at X_WO touches or,
  /// for an obstacle of a closed mesh, lies inside (geometry::solidsCollide(); an open mesh is a
  /// surface only), tested lifted by kRestingClearance; or -1. The one test of an object pose
  /// against the scene: the pose pool, problem files and the plan validator all ask it.
  int obstacleHit(TypeId type, const Eigen::Isometry3d& X_WO) const;
  /// True iff objects of types a and b at X_WA and X_WB overlap: their placement cylinders
  /// (upright) intersect with positive volume; touching is not overlapping.
  bool objectsOverlap(TypeId a, const Eigen::Isometry3d& X_WA, TypeId b,
                      const Eigen::Isometry3d& X_WB) const;
  /// The world AABB of the collision shape of `type` at X_WO.
  geometry::Aabb objectAabb(TypeId type, const Eigen::Isometry3d& X_WO) const;
};

}  // namespace rearrange::world
