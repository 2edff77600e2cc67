#pragma once
/// @file
/// PlanarSpace: a ManipulationSpace in the plane whose labels are exact, for fast tests of the
/// primitives and task planners.
///
/// The world is a rectangle (metres) with static axis-aligned rectangular obstacles. Objects
/// are discs, one radius per object type. The "arm" is a disc gripper of radius rg; its
/// configuration is the gripper centre (x, y), so waypoints are 2-vectors. The pose pool is a
/// list of (type, x, y); PoseId i is the i-th entry. Grasps are G approach directions at angles
/// 2πg/G: grasp g at pose p puts the gripper centre at
///     q(p, g) = p + (r_type + rg + clearance) · (cos 2πg/G, sin 2πg/G),
/// and the pre-grasp vertex a further `retreat` out along the same direction. During transfer the
/// object is carried rigidly at that offset from the gripper. A (pose, grasp) has vertices iff
/// the gripper at q(p, g) and at the pre-grasp, and the approach between them, are inside the
/// world and clear of the static obstacles; a pose is reachable iff one of its pre-grasp
/// vertices joins the roadmap component of home.
///
/// The roadmap (a grid with diagonals, or seeded random samples joined to their k nearest
/// neighbours) contains only gripper motions clear of the static obstacles. Labels are exact
/// geometry: a pose labels a motion iff the swept gripper disc, or in transfer the swept held
/// disc, comes closer to the pose's centre than the sum of the radii (touching is allowed).
/// A transfer edge along which the held disc would leave the world or hit an obstacle is
/// blocked. Move queries are mcr::findMove on the space's roadmap::LabeledGraph, so the planar
/// space exercises exactly the search the arm uses.
///
/// checkPlan() replays a plan without the roadmap or the label cache: every segment is sampled
/// densely and checked against the world, the obstacles and the resting discs.
///
/// Test scenes on it are in space/planar_scenes.hpp.
///
/// Errors: the constructor and addPose() throw Error(InvalidArgument) for bad options,
/// Error(UnknownName) for a pose of an unknown type, Error(NonFinite) for NaN coordinates,
/// Error(OffSurface) for a disc not inside the world and Error(Overlap) for a disc touching a
/// static obstacle or the gripper at home. Queries throw Error(InvalidArgument) for pose ids
/// out of range, a move from a pose to itself, and Error(Mismatch) for from and to of
/// different types.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/core/instance.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/mcr/layered_search.hpp"
#include "rearrange/mcr/move_cache.hpp"
#include "rearrange/roadmap/label_source.hpp"
#include "rearrange/roadmap/labeled_graph.hpp"
#include "rearrange/space/manipulation_space.hpp"

namespace rearrange {

/// An axis-aligned rectangle [xmin, xmax] × [ymin, ymax], metres.
struct PlanarRect {
  double xmin = 0.0;
  double ymin = 0.0;
  double xmax = 0.0;
  double ymax = 0.0;
};

/// A placement: an object of `type` with its centre at (x, y), metres.
struct PlanarPose {
  TypeId type = 0;
  double x = 0.0;
  double y = 0.0;
};

/// How the planar roadmap is laid out.
enum class PlanarRoadmap {
  Grid,    ///< vertices every gridSpacing from the world's corner, joined to 8 neighbours
  Random,  ///< randomSamples uniform samples, each joined to its `neighbors` nearest
};

/// Parameters of PlanarSpace: its roadmap and label resolution.
struct PlanarSpaceOptions {
  double gripperRadius = 0.03;  ///< rg, metres
  double clearance = 0.01;      ///< gap between gripper and object at a grasp, metres
  double retreat = 0.04;        ///< pre-grasp distance beyond the grasp configuration, metres
  int grasps = 4;               ///< G: approach directions at angles 2πg/G
  PlanarRoadmap roadmap = PlanarRoadmap::Grid;
  double gridSpacing = 0.05;  ///< Grid: metres between neighbouring vertices
  int randomSamples = 400;    ///< Random: number of roadmap samples
  int neighbors = 8;          ///< Random roadmap, home and pre-grasps: nearest vertices joined
  std::uint64_t seed = 1;     ///< Random: sampler seed
};

/// Everything a PlanarSpace is built from (a plain value, cheap to copy and edit).
struct PlanarScene {
  PlanarRect bounds{0.0, 0.0, 1.0, 1.0};
  std::vector<PlanarRect> obstacles;
  std::vector<double> typeRadii;  ///< disc radius per TypeId, metres
  std::vector<PlanarPose> poses;  ///< the pose pool; PoseId i is poses[i]
  Eigen::Vector2d home{0.05, 0.05};
  PlanarSpaceOptions options;
};

/// @brief A disc gripper moving in the plane among disc objects, with exact labels: a fast
/// ManipulationSpace for tests of the primitives and planners.
class PlanarSpace final : public ManipulationSpace {
 public:
  /// Builds the roadmap, the grasp vertices of every pool pose, and an empty label cache.
  /// @throws Error as described in the file comment.
  explicit PlanarSpace(PlanarScene scene);
  ~PlanarSpace() override;
  PlanarSpace(const PlanarSpace&) = delete;
  PlanarSpace& operator=(const PlanarSpace&) = delete;

  // ManipulationSpace
  std::size_t poseCount() const override { return scene_.poses.size(); }
  TypeId poseType(PoseId pose) const override;
  const std::vector<PoseId>& reachablePoses(TypeId type) const override;
  bool posesOverlap(PoseId a, PoseId b) const override;
  double poseDistance(PoseId a, PoseId b) const override;
  Eigen::Vector2d posePosition(PoseId pose) const override;
  MoveResult findMove(const MoveQuery& query, const Termination& termination) override;
  std::vector<PoseId> moveLabels(const Move& move, const std::vector<PoseId>& poses) override;
  bool motionClear(const Move& move, bool holding, const Eigen::VectorXd& qa,
                   const Eigen::VectorXd& qb, const std::vector<PoseId>& poses) override;

  /// Appends a pose to the pool (with its grasp vertices joined to the roadmap) and returns its
  /// id. Cached labels are extended to it on their next use.
  /// @throws Error as the constructor does for a bad pose.
  PoseId addPose(const PlanarPose& pose);

  /// True iff `pose` is (or would be, if added) reachable: valid, and some pre-grasp reached from
  /// home along the roadmap around the pose's own disc.
  bool reachable(const PlanarPose& pose) const;

  /// The first violation of `plan` replayed from instance.start, or nullopt if it is valid and
  /// ends at instance.goal. Independent of the roadmap and the label cache: every segment is
  /// sampled at a step of min(rg, smallest radius)/4 against the world, the static obstacles,
  /// the resting objects and (in transfer) the held disc; each move must start where its object
  /// is, segments must join at the grasp configurations and each transit-in where the arm is
  /// (home for the first; core/plan.hpp), and the last transit-out end at home.
  std::optional<std::string> checkPlan(const Instance& instance, const Plan& plan) const;

  /// True iff no two objects of `arrangement` overlap (pose ids must be in range).
  bool validArrangement(const Arrangement& arrangement) const;

  /// The gripper centre q(pose, grasp), metres (whether or not that configuration is valid).
  Eigen::Vector2d graspConfiguration(PoseId pose, GraspId grasp) const;
  /// The home configuration.
  const Eigen::Vector2d& home() const { return scene_.home; }
  const PlanarScene& scene() const { return scene_; }
  /// Radius of the discs of `type`, metres.
  double radius(TypeId type) const;
  const roadmap::LabeledGraph& graph() const { return graph_; }
  roadmap::LabelSource& labelSource();

 private:
  class Labels;

  void checkPose(const PlanarPose& pose, const std::string& source) const;
  void checkPoseId(PoseId pose, const char* where) const;
  void buildRoadmap();
  void addGraspVertices(PoseId pose);
  /// Roadmap (or home) vertices a gripper at q joins with a clear segment, nearest first.
  std::vector<VertexId> connectableVertices(const Eigen::Vector2d& q) const;
  bool gripperClear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  /// True iff a disc of radius r at `centre` collides with the motion a -> b in `mode` (the one
  /// label test).
  bool motionHitsDisc(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const roadmap::LabelMode& mode, const Eigen::Vector2d& centre,
                      double r) const;
  bool motionHitsPose(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const roadmap::LabelMode& mode, PoseId pose) const;
  std::pair<Eigen::Vector2d, Eigen::Vector2d> graspAndPreGrasp(const PlanarPose& pose,
                                                               GraspId grasp) const;
  void updateReachable(PoseId pose);
  Eigen::Vector2d graspOffset(TypeId type, GraspId grasp) const;

  PlanarScene scene_;
  roadmap::LabeledGraph graph_;
  std::vector<std::vector<PoseId>> reachable_;
  std::unique_ptr<Labels> labels_;
  mcr::LayeredSearch search_;
  mcr::MoveCache answers_;  ///< cleared by addPose()
};

}  // namespace rearrange
