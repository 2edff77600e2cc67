#pragma once
/// @file
/// Plan files: a Plan as JSON, with a header naming the problem it solves, written atomically and
/// read back with validation.
///
/// @par Plan file format (JSON)
/// @code{.json}
/// {
///   "format": "rearrange-plan", "version": 1,
///   "problem": {"file": "grid_tabletop_4.json",       // the problem file's name
///               "fingerprint": "3f2a9c0d81b7e644"},   // Problem::fingerprint()
///   "moves": [
///     {"object": 0, "object_name": "c0", "grasp": 3,
///      "place_grasp": 5,                      // optional (default: grasp); differs only for a
///                                             // regrasp of an axisymmetric object
///      "from": {"pose": 17, "x": 0.6, "y": 0.1, "z": 0.8, "yaw": 0.0},
///      "to":   {"pose": 212, "x": 0.7, "y": 0.3, "z": 0.8, "yaw": 0.0},
///      "transit_in":  [[q1, ..., qn], ...],   // home (*) -> q(from, grasp), arm empty (rad)
///      "transfer":    [[...], ...],           // q(from, grasp) -> q(to, place_grasp), held
///      "transit_out": [[...], ...]}           // q(to, place_grasp) -> home (*)
///   ]
/// }
/// @endcode
/// (*) Between two moves the transit-out may end, and the next transit-in start, away from home
/// (a joined transit, core/plan.hpp).
/// Pose ids refer to the pose pool of the problem's scene (generated, then the problem's poses
/// added by Problem::toInstance()); the transforms recorded beside them let checkPlanMatches()
/// detect a pool that differs. Every waypoint of a plan has the same dimension.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "rearrange/core/file_io.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/world/pose_pool.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::world {

/// A plan file as read.
struct PlanFile {
  /// What a move's JSON records besides the Move itself.
  struct MoveRecord {
    std::string objectName;
    Eigen::Isometry3d X_WFrom = Eigen::Isometry3d::Identity();  ///< X_WO at pose `from`
    Eigen::Isometry3d X_WTo = Eigen::Isometry3d::Identity();    ///< X_WO at pose `to`
  };

  std::string source;              ///< the file it was read from
  std::string problemFile;         ///< the header's problem file name
  std::string problemFingerprint;  ///< the header's Problem::fingerprint()
  Plan plan;
  std::vector<MoveRecord> records;  ///< one per move of `plan`
};

/// `plan`, which solves `problem` with pose ids of `pool`, as its plan file records it: the
/// problem's file name and fingerprint, each move's object name and end placements (`source`
/// empty: it was not read from a file).
/// @throws Error(InvalidArgument, "plan", ...) for a move whose object, pose or grasp id is out of
///         range.
PlanFile makePlanFile(const Plan& plan, const Problem& problem, const PosePool& pool);

/// Writes `plan`, which solves `problem` with pose ids of `pool`, atomically to `path`; `links`
/// as for writeFileAtomically(). The same as writing makePlanFile(plan, problem, pool).
/// @throws Error(InvalidArgument, "plan", ...) for a move whose object, pose or grasp id is out of
///         range or whose waypoints differ in dimension; Error(Io, path, ...) when writing fails.
void writePlan(const std::string& path, const Plan& plan, const Problem& problem,
               const PosePool& pool, Links links = Links::Follow);

/// Writes `file` (read, or made by makePlanFile()) atomically to `path`, with its header and the
/// placements its records give; `links` as for writeFileAtomically(). A plan file read and
/// written back is the same plan file.
/// @throws Error(InvalidArgument, "plan", ...) for records not one per move or waypoints that
///         differ in dimension or are not finite; Error(Io, path, ...) when writing fails.
void writePlan(const std::string& path, const PlanFile& file, Links links = Links::Follow);

/// Reads and validates a plan file.
/// @throws Error(Io) when unreadable, Error(Parse) for malformed JSON, Error(Schema) or
///         Error(NonFinite) for a missing, wrong-typed or bad field, the message naming the file
///         and the JSON path (e.g. "moves[3].transfer[2]").
PlanFile readPlan(const std::string& path);

/// As readPlan() for `text`, the JSON contents of the file `source` (named in messages; the file
/// itself is not read).
/// @throws Error as readPlan(), except Io.
PlanFile parsePlan(const std::string& text, const std::string& source);

/// Checks that a plan read from file belongs to `problem` and `pool`: same fingerprint, object
/// indices and names of the problem, pose ids of the pool with the recorded transforms (within
/// 1e-6) and of the moved object's type.
/// @throws Error(Mismatch, file.source, ...) naming the first move that does not match.
void checkPlanMatches(const PlanFile& file, const Problem& problem, const PosePool& pool);

/// @throws Error(ErrorKind::Mismatch, file.source) when `file` is for another problem than
///         `problem` (their fingerprints differ), both fingerprints quoted so that a difference
///         of blanks or a prefix shows.
void checkPlanFingerprint(const PlanFile& file, const Problem& problem);

}  // namespace rearrange::world
