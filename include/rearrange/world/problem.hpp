#pragma once
/// @file
/// Problem: a rearrangement task as a file describes it. A scene, and for each movable object its
/// name, type, start placement and goal placement. toInstance() turns it into pose ids of a
/// PosePool (a rearrange::Instance).
///
/// @par Problem file format (JSON)
/// @code{.json}
/// {
///   "scene": "../scenes/tabletop.json",      // relative to the problem file
///   "objects": [                             // at least one
///     {"name": "c0", "type": "cylinder",
///      "start": {"x": 0.60, "y": 0.10},      // z optional: the height of the surface below
///      "goal": {"x": 0.70, "y": 0.30, "z": 0.80, "yaw": 0.0}}  // yaw optional (default 0, rad)
///   ]
/// }
/// @endcode
/// When z is omitted, the support region under (x, y) gives it; if regions at different heights
/// lie under the point (stacked shelf bins) z must be given.
///
/// Load-time validation (docs/architecture.md, "Bad input"), each raising Error with the file and,
/// in the reason, the JSON path of the culprit: Io, Parse (malformed JSON), Schema (missing,
/// unknown or wrong-typed field, absurd number, duplicate object name, ambiguous z), NonFinite,
/// UnknownName (object type), OffSurface (a pose on no support surface), Overlap (start objects
/// overlapping each other, goal objects overlapping each other, an object touching a static
/// obstacle). Errors in the scene file are raised as Scene::load() raises them. Reachability needs
/// the robot: checkReachable() takes the test from a higher layer and raises Unreachable.

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rearrange/core/file_io.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/core/instance.hpp"
#include "rearrange/world/pose_pool.hpp"
#include "rearrange/world/scene.hpp"

namespace rearrange::world {

/// One movable object of a problem.
struct ProblemObject {
  std::string name;
  TypeId type = kInvalidId;
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();  ///< X_WO at the start
  Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();   ///< X_WO at the goal
};

/// A problem file: the scene, the objects with their start and goal poses.
struct Problem {
  std::string source;  ///< the problem file (empty for a problem built in code)
  std::shared_ptr<const Scene> scene;
  std::vector<ProblemObject> objects;

  /// The most objects a problem may hold: far beyond what a planner solves (the benchmarks stop
  /// at 32), and checked first, before the per-object checks (100 000 objects ran for minutes).
  static constexpr std::size_t kMaxObjects = 1000;

  /// Loads a problem file and its scene, and validates it (see the file comment).
  /// @throws Error as listed in the file comment.
  static Problem load(const std::string& path);
  /// As load() for `text`, the JSON contents of the file `source`: `source` names the file in
  /// messages and the scene is resolved against its directory (the file itself is not read).
  /// @throws Error as load(), except Io for the problem file itself.
  static Problem parse(const std::string& text, const std::string& source);
  /// True iff the JSON file at `path` is a problem file (its root has "objects"), false for
  /// another JSON document (a scene). Read within the bounds every JSON file is read within.
  /// @throws Error(Io) when the file cannot be read, Error(Parse) when it is not such JSON.
  static bool isProblemFile(const std::string& path);

  /// Writes the problem atomically to `path`, its scene referenced relative to `path`; `links`
  /// as for writeFileAtomically().
  /// @throws Error(Io, path, ...) when the file cannot be written; Error(InvalidArgument) if
  ///         the scene was not loaded from a file.
  void save(const std::string& path, Links links = Links::Follow) const;

  /// Checks a problem (built in code, or loaded): known types, unique names, every pose on a
  /// support surface and clear of static obstacles, no two start or two goal objects overlapping.
  /// @throws Error(kind, source or "problem", "objects[i] ('name') ...") with kind Schema,
  ///         InvalidArgument (type id out of range), OffSurface or Overlap.
  void validate() const;

  /// Checks that every start and goal pose is reachable per `reachable` (the robot layer's test:
  /// some grasp has a collision-free IK solution).
  /// @throws Error(Unreachable, source or "problem", ...) naming the first object and pose that
  ///         is not.
  void checkReachable(const PosePool::ReachableFn& reachable) const;

  /// A fingerprint of the objects (names, types, start and goal placements to 1e-6): plans record
  /// it to detect that they are replayed against another problem. 16 hex digits.
  std::string fingerprint() const;

  /// The instance in pose ids of `pool`: problem poses not yet in the pool are added to it
  /// (PosePool::addPose()), so the pool must be of this problem's scene.
  /// @throws Error(Mismatch) if the pool is of another scene; the errors of addPose().
  Instance toInstance(PosePool& pool) const;
};

}  // namespace rearrange::world
