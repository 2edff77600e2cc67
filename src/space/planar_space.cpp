// PlanarSpace: construction, roadmap, reachability, poses, labels and move queries. Its 2-D
// geometry is planar_geometry.cpp, its plan replay planar_plan_check.cpp.

#include "rearrange/space/planar_space.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "planar_geometry.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/mcr/move_search.hpp"

namespace rearrange {

using namespace planar;

/// Exact planar labels: a pose labels an edge iff the swept gripper (and in transfer the swept
/// held disc) comes closer to its centre than the sum of radii.
class PlanarSpace::Labels final : public roadmap::CachedLabelSource {
 public:
  explicit Labels(const PlanarSpace& space)
      : CachedLabelSource(space.scene_.typeRadii.size(),
                          static_cast<std::size_t>(space.scene_.options.grasps)),
        space_(space) {}

 protected:
  std::size_t labeledEdgeCount() const override { return space_.graph_.edgeCount(); }
  std::size_t labeledPoseCount() const override { return space_.poseCount(); }

  bool motionBlocked(EdgeId edge, const roadmap::LabelMode& mode) override {
    if (mode.kind == roadmap::MotionKind::Transit) return false;  // roadmap edges are clear
    const Vec2 offset = space_.graspOffset(mode.heldType, mode.grasp);
    const Vec2 a = toVec2(space_.graph_.configuration(space_.graph_.edgeSource(edge))) - offset;
    const Vec2 b = toVec2(space_.graph_.configuration(space_.graph_.edgeTarget(edge))) - offset;
    return !sweptClear(a, b, space_.radius(mode.heldType), space_.scene_);
  }

  void computeLabels(EdgeId edge, const roadmap::LabelMode& mode, PoseId firstPose, PoseId endPose,
                     std::vector<PoseId>& labels) override {
    const Vec2 a = toVec2(space_.graph_.configuration(space_.graph_.edgeSource(edge)));
    const Vec2 b = toVec2(space_.graph_.configuration(space_.graph_.edgeTarget(edge)));
    for (PoseId p = firstPose; p < endPose; ++p)
      if (space_.motionHitsPose(a, b, mode, p)) labels.push_back(p);
  }

 private:
  const PlanarSpace& space_;
};

PlanarSpace::PlanarSpace(PlanarScene scene) : scene_(std::move(scene)), graph_(2) {
  const char* src = "PlanarSpace";
  const PlanarSpaceOptions& o = scene_.options;
  auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw Error(ErrorKind::InvalidArgument, src, what);
  };
  require(std::isfinite(o.gripperRadius) && o.gripperRadius > 0.0, "gripperRadius must be > 0");
  require(std::isfinite(o.clearance) && o.clearance >= 0.0, "clearance must be >= 0");
  require(std::isfinite(o.retreat) && o.retreat > 0.0, "retreat must be > 0");
  require(o.grasps >= 1, "grasps must be >= 1, got " + std::to_string(o.grasps));
  require(std::isfinite(o.gridSpacing) && o.gridSpacing > 0.0, "gridSpacing must be > 0");
  require(o.randomSamples >= 1, "randomSamples must be >= 1");
  require(o.neighbors >= 1, "neighbors must be >= 1");
  require(!scene_.typeRadii.empty(), "no object type");
  for (double r : scene_.typeRadii) require(std::isfinite(r) && r > 0.0, "type radii must be > 0");
  const PlanarRect& b = scene_.bounds;
  require(std::isfinite(b.xmin + b.xmax + b.ymin + b.ymax) && b.xmin < b.xmax && b.ymin < b.ymax,
          "bounds must be a non-empty rectangle");
  for (const PlanarRect& r : scene_.obstacles)
    require(
        std::isfinite(r.xmin + r.xmax + r.ymin + r.ymax) && r.xmin <= r.xmax && r.ymin <= r.ymax,
        "obstacles must be rectangles with xmin <= xmax and ymin <= ymax");
  if (!scene_.home.allFinite()) throw Error(ErrorKind::NonFinite, src, "home has NaN coordinates");
  if (!sweptClear(scene_.home, scene_.home, o.gripperRadius, scene_))
    throw Error(ErrorKind::Overlap, src,
                "the gripper at home " + describe(scene_.home) +
                    " leaves the world or touches an obstacle");
  for (std::size_t i = 0; i < scene_.poses.size(); ++i)
    checkPose(scene_.poses[i], "PlanarSpace pose " + std::to_string(i));

  buildRoadmap();
  reachable_.assign(scene_.typeRadii.size(), {});
  labels_ = std::make_unique<Labels>(*this);
  for (std::size_t i = 0; i < scene_.poses.size(); ++i) addGraspVertices(static_cast<PoseId>(i));
  graph_.finalize();
  for (std::size_t i = 0; i < scene_.poses.size(); ++i) updateReachable(static_cast<PoseId>(i));
}

PlanarSpace::~PlanarSpace() = default;

void PlanarSpace::checkPose(const PlanarPose& pose, const std::string& source) const {
  if (pose.type < 0 || static_cast<std::size_t>(pose.type) >= scene_.typeRadii.size())
    throw Error(ErrorKind::UnknownName, source, "unknown object type " + std::to_string(pose.type));
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y))
    throw Error(ErrorKind::NonFinite, source, "pose with NaN or infinite coordinates");
  const Vec2 c = poseCentre(pose);
  const double r = radius(pose.type);
  if (!discInside(c, r, scene_.bounds))
    throw Error(ErrorKind::OffSurface, source,
                "disc at " + describe(c) + " is not inside the world");
  for (const PlanarRect& rect : scene_.obstacles)
    if (pointRectDistance(c, rect) < r)
      throw Error(ErrorKind::Overlap, source,
                  "disc at " + describe(c) + " touches a static obstacle");
  if ((c - scene_.home).norm() < r + scene_.options.gripperRadius)
    throw Error(ErrorKind::Overlap, source,
                "disc at " + describe(c) + " touches the gripper at home");
}

void PlanarSpace::checkPoseId(PoseId pose, const char* where) const {
  if (pose < 0 || static_cast<std::size_t>(pose) >= poseCount())
    throw Error(
        ErrorKind::InvalidArgument, where,
        "pose " + std::to_string(pose) + " out of range [0, " + std::to_string(poseCount()) + ")");
}

double PlanarSpace::radius(TypeId type) const {
  if (type < 0 || static_cast<std::size_t>(type) >= scene_.typeRadii.size())
    throw Error(ErrorKind::UnknownName, "PlanarSpace",
                "unknown object type " + std::to_string(type));
  return scene_.typeRadii[type];
}

Vec2 PlanarSpace::graspOffset(TypeId type, GraspId grasp) const {
  return (radius(type) + scene_.options.gripperRadius + scene_.options.clearance) *
         direction(grasp, scene_.options.grasps);
}

Vec2 PlanarSpace::graspConfiguration(PoseId pose, GraspId grasp) const {
  checkPoseId(pose, "PlanarSpace::graspConfiguration");
  const PlanarPose& p = scene_.poses[pose];
  return poseCentre(p) + graspOffset(p.type, grasp);
}

bool PlanarSpace::gripperClear(const Vec2& a, const Vec2& b) const {
  return sweptClear(a, b, scene_.options.gripperRadius, scene_);
}

bool PlanarSpace::motionHitsDisc(const Vec2& a, const Vec2& b, const roadmap::LabelMode& mode,
                                 const Vec2& centre, double r) const {
  if (pointSegmentDistance(centre, a, b) < r + scene_.options.gripperRadius) return true;
  if (mode.kind == roadmap::MotionKind::Transit) return false;
  const Vec2 offset = graspOffset(mode.heldType, mode.grasp);
  return pointSegmentDistance(centre, a - offset, b - offset) < r + scene_.typeRadii[mode.heldType];
}

bool PlanarSpace::motionHitsPose(const Vec2& a, const Vec2& b, const roadmap::LabelMode& mode,
                                 PoseId p) const {
  const PlanarPose& pose = scene_.poses[p];
  return motionHitsDisc(a, b, mode, poseCentre(pose), scene_.typeRadii[pose.type]);
}

void PlanarSpace::buildRoadmap() {
  const PlanarSpaceOptions& o = scene_.options;
  const PlanarRect& b = scene_.bounds;
  const double rg = o.gripperRadius;
  if (o.roadmap == PlanarRoadmap::Grid) {
    const int nx = static_cast<int>(std::floor((b.xmax - b.xmin) / o.gridSpacing + 1e-9)) + 1;
    const int ny = static_cast<int>(std::floor((b.ymax - b.ymin) / o.gridSpacing + 1e-9)) + 1;
    std::vector<VertexId> id(static_cast<std::size_t>(nx) * ny, kInvalidId);
    auto at = [&](int i, int j) {
      return Vec2(b.xmin + i * o.gridSpacing, b.ymin + j * o.gridSpacing);
    };
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j)
        if (gripperClear(at(i, j), at(i, j))) id[i * ny + j] = graph_.addVertex(at(i, j));
    const int steps[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        if (id[i * ny + j] == kInvalidId) continue;
        for (const auto& s : steps) {
          const int i2 = i + s[0], j2 = j + s[1];
          if (i2 >= nx || j2 < 0 || j2 >= ny || id[i2 * ny + j2] == kInvalidId) continue;
          if (gripperClear(at(i, j), at(i2, j2))) graph_.addEdge(id[i * ny + j], id[i2 * ny + j2]);
        }
      }
  } else {
    Rng rng(o.seed);
    const long maxTries = 100L * o.randomSamples;
    for (long t = 0; t < maxTries && static_cast<int>(graph_.vertexCount()) < o.randomSamples;
         ++t) {
      const Vec2 q(rng.uniform(b.xmin + rg, b.xmax - rg), rng.uniform(b.ymin + rg, b.ymax - rg));
      if (gripperClear(q, q)) graph_.addVertex(q);
    }
    const auto n = static_cast<VertexId>(graph_.vertexCount());
    std::vector<std::pair<double, VertexId>> near;
    for (VertexId v = 0; v < n; ++v) {
      near.clear();
      for (VertexId u = 0; u < n; ++u)
        if (u != v) near.emplace_back(graph_.distance(u, v), u);
      const std::size_t k =
          std::min<std::size_t>(near.size(), static_cast<std::size_t>(o.neighbors));
      std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
      const Vec2 q = toVec2(graph_.configuration(v));
      for (std::size_t i = 0; i < k; ++i)
        if (gripperClear(q, toVec2(graph_.configuration(near[i].second))))
          graph_.addEdge(v, near[i].second);
    }
  }
  const std::vector<VertexId> homeNeighbors = connectableVertices(scene_.home);
  const VertexId home = graph_.setHome(scene_.home);
  for (VertexId v : homeNeighbors) graph_.addEdge(home, v);
}

std::vector<VertexId> PlanarSpace::connectableVertices(const Vec2& q) const {
  std::vector<std::pair<double, VertexId>> near;
  for (VertexId v = 0; v < static_cast<VertexId>(graph_.vertexCount()); ++v) {
    const roadmap::VertexKind kind = graph_.kind(v);
    if (kind == roadmap::VertexKind::Roadmap || kind == roadmap::VertexKind::Home)
      near.emplace_back((toVec2(graph_.configuration(v)) - q).norm(), v);
  }
  std::sort(near.begin(), near.end());
  std::vector<VertexId> out;
  for (const auto& [d, v] : near) {
    if (out.size() >= static_cast<std::size_t>(scene_.options.neighbors)) break;
    if (gripperClear(q, toVec2(graph_.configuration(v)))) out.push_back(v);
  }
  return out;
}

void PlanarSpace::addGraspVertices(PoseId pose) {
  const PlanarPose& p = scene_.poses[pose];
  for (GraspId g = 0; g < scene_.options.grasps; ++g) {
    const auto [qGrasp, qPre] = graspAndPreGrasp(p, g);
    if (!gripperClear(qPre, qGrasp)) continue;
    const std::vector<VertexId> joins = connectableVertices(qPre);
    if (joins.empty()) continue;
    const roadmap::GraspVertices added = graph_.addGrasp(pose, g, qGrasp, qPre);
    for (VertexId v : joins) graph_.addEdge(added.preGrasp, v);
  }
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> PlanarSpace::graspAndPreGrasp(const PlanarPose& pose,
                                                                          GraspId grasp) const {
  const Vec2 qGrasp = poseCentre(pose) + graspOffset(pose.type, grasp);
  return {qGrasp, qGrasp + scene_.options.retreat * direction(grasp, scene_.options.grasps)};
}

bool PlanarSpace::reachable(const PlanarPose& pose) const {
  try {
    checkPose(pose, "PlanarSpace::reachable");
  } catch (const Error&) {
    return false;
  }
  // Breadth-first from home over the roadmap, around the pose's own disc, to a vertex that a
  // pre-grasp of the pose joins.
  const Vec2 centre = poseCentre(pose);
  const roadmap::LabelMode transit = roadmap::LabelMode::transit();
  const double r = radius(pose.type);
  const auto n = static_cast<VertexId>(graph_.vertexCount());
  std::vector<char> target(n, 0), seen(n, 0);
  for (GraspId g = 0; g < scene_.options.grasps; ++g) {
    const auto [qGrasp, qPre] = graspAndPreGrasp(pose, g);
    if (!gripperClear(qPre, qGrasp)) continue;
    for (VertexId v : connectableVertices(qPre))
      if (!motionHitsDisc(qPre, toVec2(graph_.configuration(v)), transit, centre, r)) target[v] = 1;
  }
  std::vector<VertexId> queue{graph_.home()};
  seen[graph_.home()] = 1;
  for (std::size_t i = 0; i < queue.size(); ++i) {
    const VertexId v = queue[i];
    if (target[v]) return true;
    const Vec2 qv = toVec2(graph_.configuration(v));
    for (const roadmap::Neighbor& nb : graph_.neighbors(v)) {
      const roadmap::VertexKind kind = graph_.kind(nb.vertex);
      if (seen[nb.vertex] ||
          (kind != roadmap::VertexKind::Roadmap && kind != roadmap::VertexKind::Home))
        continue;
      if (motionHitsDisc(qv, toVec2(graph_.configuration(nb.vertex)), transit, centre, r)) continue;
      seen[nb.vertex] = 1;
      queue.push_back(nb.vertex);
    }
  }
  return false;
}

void PlanarSpace::updateReachable(PoseId pose) {
  const PlanarPose& p = scene_.poses[pose];
  if (reachable(p)) reachable_[p.type].push_back(pose);
}

PoseId PlanarSpace::addPose(const PlanarPose& pose) {
  checkPose(pose, "PlanarSpace::addPose");
  scene_.poses.push_back(pose);
  const auto id = static_cast<PoseId>(scene_.poses.size() - 1);
  addGraspVertices(id);
  graph_.finalize();
  updateReachable(id);
  answers_.clear();
  return id;
}

TypeId PlanarSpace::poseType(PoseId pose) const {
  checkPoseId(pose, "PlanarSpace::poseType");
  return scene_.poses[pose].type;
}

const std::vector<PoseId>& PlanarSpace::reachablePoses(TypeId type) const {
  radius(type);  // validates the type
  return reachable_[type];
}

bool PlanarSpace::posesOverlap(PoseId a, PoseId b) const {
  checkPoseId(a, "PlanarSpace::posesOverlap");
  checkPoseId(b, "PlanarSpace::posesOverlap");
  if (a == b) return true;
  const PlanarPose& pa = scene_.poses[a];
  const PlanarPose& pb = scene_.poses[b];
  return (poseCentre(pa) - poseCentre(pb)).norm() < radius(pa.type) + radius(pb.type);
}

double PlanarSpace::poseDistance(PoseId a, PoseId b) const {
  return (posePosition(a) - posePosition(b)).norm();
}

Eigen::Vector2d PlanarSpace::posePosition(PoseId pose) const {
  checkPoseId(pose, "PlanarSpace::posePosition");
  return poseCentre(scene_.poses[pose]);
}

roadmap::LabelSource& PlanarSpace::labelSource() { return *labels_; }

MoveResult PlanarSpace::findMove(const MoveQuery& query, const Termination& termination) {
  const char* where = "PlanarSpace move query";
  checkPoseId(query.from, where);
  checkPoseId(query.to, where);
  for (PoseId p : query.hard) checkPoseId(p, where);
  for (PoseId p : query.soft) checkPoseId(p, where);
  const TypeId type = scene_.poses[query.from].type;
  if (scene_.poses[query.to].type != type)
    throw Error(ErrorKind::Mismatch, where,
                "pose " + std::to_string(query.from) + " is of type " + std::to_string(type) +
                    ", pose " + std::to_string(query.to) + " of type " +
                    std::to_string(scene_.poses[query.to].type));
  // A disc gripper at a grasp offset: every grasp holds the object in its own place.
  return answers_.answer(
      query, [&] { return mcr::findMove(search_, graph_, *labels_, query, type, {}, termination); });
}

std::vector<PoseId> PlanarSpace::moveLabels(const Move& move, const std::vector<PoseId>& poses) {
  const char* where = "PlanarSpace::moveLabels";
  checkPoseId(move.from, where);
  for (PoseId p : poses) checkPoseId(p, where);
  const TypeId type = scene_.poses[move.from].type;
  if (move.grasp < 0 || move.grasp >= scene_.options.grasps)
    throw Error(ErrorKind::InvalidArgument, where,
                "grasp " + std::to_string(move.grasp) + " out of range");
  const roadmap::LabelMode transfer = roadmap::LabelMode::transfer(type, move.grasp);
  auto hits = [&](const JointPath& path, const roadmap::LabelMode& mode, PoseId p) {
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (path[i].size() != 2)
        throw Error(ErrorKind::InvalidArgument, where, "waypoints must be 2-vectors");
      const Vec2 a = toVec2(path[i]);
      const Vec2 b = i + 1 < path.size() ? toVec2(path[i + 1]) : a;
      if (motionHitsPose(a, b, mode, p)) return true;
    }
    return false;
  };
  std::vector<PoseId> out;
  for (PoseId p : poses)
    if (hits(move.transitIn, roadmap::LabelMode::transit(), p) ||
        hits(move.transfer, transfer, p) || hits(move.transitOut, roadmap::LabelMode::transit(), p))
      out.push_back(p);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool PlanarSpace::motionClear(const Move& move, bool holding, const Eigen::VectorXd& qa,
                              const Eigen::VectorXd& qb, const std::vector<PoseId>& poses) {
  const char* where = "PlanarSpace::motionClear";
  checkPoseId(move.from, where);
  for (PoseId p : poses) checkPoseId(p, where);
  if (qa.size() != 2 || qb.size() != 2)
    throw Error(ErrorKind::InvalidArgument, where, "waypoints must be 2-vectors");
  const TypeId type = scene_.poses[move.from].type;
  if (move.grasp < 0 || move.grasp >= scene_.options.grasps)
    throw Error(ErrorKind::InvalidArgument, where,
                "grasp " + std::to_string(move.grasp) + " out of range");
  const Vec2 a = toVec2(qa), b = toVec2(qb);
  if (!gripperClear(a, b)) return false;
  const roadmap::LabelMode mode =
      holding ? roadmap::LabelMode::transfer(type, move.grasp) : roadmap::LabelMode::transit();
  if (holding) {
    const Vec2 offset = graspOffset(type, move.grasp);
    if (!sweptClear(a - offset, b - offset, radius(type), scene_)) return false;
  }
  for (PoseId p : poses)
    if (motionHitsPose(a, b, mode, p)) return false;
  return true;
}

bool PlanarSpace::validArrangement(const Arrangement& arrangement) const {
  for (ObjectId i = 0; i < static_cast<ObjectId>(arrangement.size()); ++i)
    for (ObjectId j = i + 1; j < static_cast<ObjectId>(arrangement.size()); ++j)
      if (posesOverlap(arrangement[i], arrangement[j])) return false;
  return true;
}

}  // namespace rearrange
