#pragma once
/// @file
/// The arm's environment data (docs/architecture.md, "Performance model and caching": once per
/// environment): the pose pool with the grasp configurations of every reachable pose, and the
/// C-space roadmap of the planning group with home, grasp and pre-grasp vertices, in a
/// roadmap::LabeledGraph.
///
/// Pose pool: world::PosePool::generate() with a reachability test. A pose is reachable iff some
/// grasp allowed on its support region has
///   - a grasp configuration q(pose, g): IK of X_WG = X_WO X_OG, valid for the planning checker
///     and clear of the object itself (inflated by the margin: the open gripper has clearance
///     around it), seeded first with the reference configurations of g nearest the pose
///     (GraspSeeds), then with q_home. The references cover the region on a grid, each solved
///     from its solved neighbour's: neighbouring poses get solutions on the same IK branch, so
///     the transfer between two of them is short in joint space. Seeded from home alone, a
///     redundant arm's solver lands on a different branch from pose to pose (transfers of 3 rad
///     per joint for 10 cm on the shelf);
///   - a pre-grasp configuration: IK of X_WP = Translation(0, 0, approachLift) X_WO X_OP (the
///     grasp set's retreat, raised a little so that the held object leaves its support as it
///     retreats), seeded with q(pose, g), within kMaxApproachJump of it (the same IK branch),
///     valid;
///   - a straight joint-space approach motion between the two that is valid and clear of the
///     object at every checked state (arm::ArmWorld::motionSteps()), and valid holding the
///     object against the exact obstacles at kApproachRefinement times as many states.
/// The (pose, grasp) -> (q_grasp, q_pregrasp) table is kept. IK draws from an Rng seeded by the
/// roadmap seed, the placement and the grasp, so results do not depend on the order or the
/// threads in which poses are solved.
///
/// Roadmap: `vertices` valid configurations (limits, self-collision, inflated static obstacles;
/// movable objects ignored), a fraction drawn uniformly within the joint limits and the rest
/// (graspBias) around pre-grasp configurations, where the arm must reach into clutter. Behind
/// every pre-grasp, up to retreatSteps retreat vertices continue the approach line backwards
/// (retreatStep further each, retreatLift higher; IK seeded with the previous one, each joined to
/// it by a valid motion): the way out of a shelf holding an object upright, which uniform samples
/// almost never hit. The home vertex, and the grasp and pre-grasp vertices of every
/// (pose, grasp) of the table, are added;
/// every roadmap, home and pre-grasp vertex is joined to its `neighbors` nearest such vertices
/// (OMPL's GNAT nearest-neighbour structure, Euclidean joint-space distance), and every pre-grasp
/// to the pre-grasps of the same grasp at the `neighbors` poses of its type nearest in the plane
/// (the object slid between neighbouring places), by the motions that are valid. Grasp vertices
/// have their approach edge only. Sample validity, IK and edge checks run on `threads` threads; the
/// graph is the same for a seed whatever the thread count.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/arm/arm_world.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/roadmap/labeled_graph.hpp"
#include "rearrange/world/pose_pool.hpp"

namespace rearrange::arm {

/// Receives one line of progress (the CLI prints them on stderr).
using ProgressLog = std::function<void(const std::string&)>;

/// Most neighbours a vertex may try to join. The candidate edges are about neighbours times the
/// joinable vertices, which the pre-grasp and retreat vertices dominate whatever `vertices` is
/// (3300 on the tabletop at 50 samples): 100 neighbours took over a minute there, 1000 ten times
/// that. 50 is five times the default and above PRM*'s k (e (1 + 1/d) ln n, about 27 at 5000
/// vertices).
inline constexpr int kMaxNeighbors = 50;

/// Parameters of the arm roadmap: samples, neighbours, sampling bias, grasp IK, retreats, seed,
/// threads.
struct ArmRoadmapOptions {
  int vertices = 3000;  ///< roadmap samples, besides home, grasp and pre-grasp vertices
  int neighbors = 10;   ///< nearest vertices each roadmap, home and pre-grasp vertex tries to join
  double graspBias = 0.5;      ///< fraction of samples drawn around pre-grasp configurations
  double biasSigma = 0.25;     ///< standard deviation of those, per joint (rad)
  int ikAttempts = 100;        ///< IK starts per grasp configuration
  double approachLift = 0.01;  ///< the pre-grasp TCP's height above the grasp set's retreat (m)
  int retreatSteps = 3;        ///< retreat vertices behind each pre-grasp
  double retreatStep = 0.1;    ///< each one this much further back along the approach axis (m)
  double retreatLift = 0.015;  ///< and this much higher (m)
  std::uint64_t seed = 1;      ///< every random choice of the build
  int threads = 2;             ///< worker threads (does not change the result)
};

/// Largest joint-space distance between a grasp configuration and its pre-grasp (rad).
inline constexpr double kMaxApproachJump = 0.6;
/// The approach holding the object is checked at this many times the planner's states.
inline constexpr int kApproachRefinement = 4;

/// The configurations of one (pose, grasp).
struct GraspConfiguration {
  GraspId grasp = kInvalidId;
  Eigen::VectorXd q;         ///< q(pose, grasp): the TCP at X_WO X_OG (rad)
  Eigen::VectorXd preGrasp;  ///< the TCP at X_WO X_OP (rad)
};

/// Spacing of the reference placements of GraspSeeds (m).
inline constexpr double kGraspSeedSpacing = 0.1;
/// Distinct IK solutions sought for a grasp configuration (and a reference); the one nearest
/// the first seed is kept, so that a seed on one branch is not left for another, preferring
/// those at least kGraspLimitMargin (rad) inside every joint limit.
inline constexpr int kGraspIkSolutions = 3;
inline constexpr double kGraspLimitMargin = 0.15;

/// Reference grasp configurations of one object type on one support region: at placements on a
/// grid of kGraspSeedSpacing over the region (yaw 0), a valid IK solution per grasp allowed
/// there. Solved from the region's centre outwards, each seeded with the solution of the same
/// grasp at the nearest placement solved before, then with home, keeping the solution nearest
/// the first seed (at the centre: nearest home): one IK branch per grasp across the region
/// wherever the arm allows it. (Seeding each grasp at the centre with the previous grasp's
/// solution as well put the whole region on one branch, but far from home: on the tabletop the
/// searches from home then labelled three times as many edges.)
struct GraspSeeds {
  std::vector<Eigen::Vector2d> points;          ///< world (x, y) of the placements
  std::vector<std::vector<Eigen::VectorXd>> q;  ///< [point][grasp]; empty where none was found

  /// Solves the references of `type` on `region`.
  /// @throws Error(InvalidArgument) for an unknown type or region.
  static GraspSeeds solve(const arm::ArmWorld& armWorld, TypeId type, int region,
                          const ArmRoadmapOptions& options);
  /// The solution of grasp g at the placement nearest world (x, y) that has one (empty if none).
  Eigen::VectorXd nearest(const Eigen::Vector2d& xy, GraspId g) const;
};

/// The grasp configurations of an object of `type` resting at X_WO on support region `region`,
/// one per grasp allowed there that passes the tests of the file comment, by increasing grasp;
/// `seeds` the references of (type, region).
/// @throws Error(InvalidArgument) for an unknown type or region.
std::vector<GraspConfiguration> solveGraspConfigurations(const arm::ArmWorld& armWorld, TypeId type,
                                                         const Eigen::Isometry3d& X_WO, int region,
                                                         const ArmRoadmapOptions& options,
                                                         const GraspSeeds& seeds);

/// Build statistics (seconds are wall time).
struct ArmRoadmapStats {
  std::size_t candidatePoses = 0;   ///< pool candidates tested for reachability
  std::size_t roadmapVertices = 0;  ///< sampled roadmap vertices
  std::size_t retreatVertices = 0;  ///< retreat vertices behind the pre-grasps
  std::size_t sampleAttempts = 0;   ///< samples drawn to get them
  double poolSeconds = 0.0;         ///< pose pool and grasp IK
  double roadmapSeconds = 0.0;      ///< samples and edges
};

/// The pool, its grasp configurations and the roadmap graph.
struct ArmRoadmap {
  ArmRoadmap(std::shared_ptr<const world::Scene> scene, int dimension)
      : pool(std::move(scene)), graph(dimension) {}

  world::PosePool pool;
  /// Per pool pose, its grasp configurations (empty for a pose no grasp reaches).
  std::vector<std::vector<GraspConfiguration>> grasps;
  roadmap::LabeledGraph graph;
  ArmRoadmapStats stats;
  /// The grasp references solved so far, by (type, region): all of them after a build, those
  /// addRoadmapPose() needed after a load from the cache (which does not keep them).
  std::map<std::pair<TypeId, int>, GraspSeeds> seeds;

  /// The references of (type, region), solved the first time they are asked for.
  const GraspSeeds& graspSeeds(const arm::ArmWorld& armWorld, TypeId type, int region,
                               const ArmRoadmapOptions& options);
};

/// The most grasp IK solves a pose pool may ask for: each candidate pose times the grasps of its
/// type (side and top). A solve costs about a millisecond and a half on the arm6 tabletop (39 900
/// took `scene` 53 s), so the bound is about 13 s there, more with heavier collision meshes. The
/// candidate bound alone (world::PosePool::kMaxCandidates) let 360 + 360 grasps on the arm6
/// tabletop's 105 candidates run past 60 s, and its 20 000 candidates of 12 grasps take about 5
/// minutes; the bundled scenes ask for at most 6 776 (the beer challenge: 484 candidates of 14
/// grasps).
constexpr std::size_t kMaxGraspSolves = 10'000;

/// The pool and its grasp configurations only (the first part of buildArmRoadmap()); the graph
/// is empty.
/// @throws as buildArmRoadmap().
std::unique_ptr<ArmRoadmap> buildArmPosePool(const arm::ArmWorld& armWorld,
                                             const ArmRoadmapOptions& options,
                                             const ProgressLog& log = nullptr);

/// Builds the pool, the grasp table and the finalized roadmap graph.
/// @throws Error(InvalidArgument, "options") for non-positive vertices, neighbors or ikAttempts,
///         neighbors above kMaxNeighbors, or a bias outside [0, 1]; Error(InvalidArgument,
///         scene file) for a pool of more than kMaxGraspSolves grasp IK solves; Error as
///         world::PosePool::generate() does.
std::unique_ptr<ArmRoadmap> buildArmRoadmap(const arm::ArmWorld& armWorld,
                                            const ArmRoadmapOptions& options,
                                            const ProgressLog& log = nullptr);

/// Adds the pose of `type` at X_WO (a problem pose not in the pool) to `roadmap`: the pool entry,
/// its grasp configurations, grasp vertices and retreat vertices, each pre-grasp and retreat
/// vertex joined to its `neighbors` nearest roadmap, home and pre-grasp vertices and each
/// pre-grasp to the same grasp's pre-grasps at neighbouring poses, by valid motions; the graph is
/// finalized again. Returns the existing id if the pool has the pose already.
/// @throws Error(Unreachable, "pose") if no grasp reaches it (the pool is left unchanged), and
///         the errors of world::PosePool::addPose() (off every surface, touching an obstacle).
PoseId addRoadmapPose(ArmRoadmap& roadmap, const arm::ArmWorld& armWorld,
                      const ArmRoadmapOptions& options, TypeId type, const Eigen::Isometry3d& X_WO);

}  // namespace rearrange::arm
