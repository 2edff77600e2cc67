#include "rearrange/space/planar_space.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "rearrange/core/error.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/mcr/move_search.hpp"
#include "rearrange/space/roadmap_move.hpp"

namespace rearrange {
namespace {

using Vec2 = Eigen::Vector2d;

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double pointRectDistance(const Vec2& p, const PlanarRect& r) {
  const double dx = std::max({r.xmin - p.x(), 0.0, p.x() - r.xmax});
  const double dy = std::max({r.ymin - p.y(), 0.0, p.y() - r.ymax});
  return std::hypot(dx, dy);
}

/// True iff segment ab meets the closed rectangle (Liang-Barsky clipping).
bool segmentMeetsRect(const Vec2& a, const Vec2& b, const PlanarRect& r) {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = b - a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - r.xmin, r.xmax - a.x(), a.y() - r.ymin, r.ymax - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
    } else {
      const double t = q[i] / p[i];
      if (p[i] < 0.0)
        t0 = std::max(t0, t);
      else
        t1 = std::min(t1, t);
      if (t0 > t1) return false;
    }
  }
  return true;
}

/// Distance between segment ab and a rectangle (0 if they meet). For disjoint convex sets in the
/// plane the closest pair has an endpoint of the segment or a corner of the rectangle.
double segmentRectDistance(const Vec2& a, const Vec2& b, const PlanarRect& r) {
  if (segmentMeetsRect(a, b, r)) return 0.0;
  double d = std::min(pointRectDistance(a, r), pointRectDistance(b, r));
  for (const Vec2& c :
       {Vec2(r.xmin, r.ymin), Vec2(r.xmax, r.ymin), Vec2(r.xmin, r.ymax), Vec2(r.xmax, r.ymax)})
    d = std::min(d, pointSegmentDistance(c, a, b));
  return d;
}

bool discInside(const Vec2& c, double radius, const PlanarRect& bounds) {
  return c.x() - radius >= bounds.xmin && c.x() + radius <= bounds.xmax &&
         c.y() - radius >= bounds.ymin && c.y() + radius <= bounds.ymax;
}

/// True iff a disc of `radius` swept along ab stays inside `bounds` and touches no obstacle
/// (touching is allowed).
bool sweptClear(const Vec2& a, const Vec2& b, double radius, const PlanarScene& scene) {
  if (!discInside(a, radius, scene.bounds) || !discInside(b, radius, scene.bounds)) return false;
  for (const PlanarRect& r : scene.obstacles)
    if (segmentRectDistance(a, b, r) < radius) return false;
  return true;
}

Vec2 direction(GraspId grasp, int grasps) {
  const double angle = 2.0 * M_PI * grasp / grasps;
  return Vec2(std::cos(angle), std::sin(angle));
}

Vec2 poseCentre(const PlanarPose& p) { return Vec2(p.x, p.y); }

Vec2 toVec2(const Eigen::VectorXd& q) { return Vec2(q[0], q[1]); }

std::string describe(const Vec2& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ")";
  return s.str();
}

}  // namespace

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

MoveResult PlanarSpace::feasibleMove(const MoveQuery& query, const Termination& termination) {
  return runQuery(query, mcr::Strategy::Feasible, termination);
}

MoveResult PlanarSpace::mcrMove(const MoveQuery& query, McrMode mode,
                                const Termination& termination) {
  return runQuery(query, mode == McrMode::Exact ? mcr::Strategy::Exact : mcr::Strategy::Greedy,
                  termination);
}

MoveResult PlanarSpace::runQuery(const MoveQuery& query, mcr::Strategy strategy,
                                 const Termination& termination) {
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
  return searchRoadmapMove(search_, graph_, *labels_, query, type, {}, strategy, termination);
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

bool PlanarSpace::validArrangement(const Arrangement& arrangement) const {
  for (ObjectId i = 0; i < static_cast<ObjectId>(arrangement.size()); ++i)
    for (ObjectId j = i + 1; j < static_cast<ObjectId>(arrangement.size()); ++j)
      if (posesOverlap(arrangement[i], arrangement[j])) return false;
  return true;
}

std::optional<std::string> PlanarSpace::checkPlan(const Instance& instance,
                                                  const Plan& plan) const {
  const std::size_t k = instance.objectCount();
  if (instance.start.size() != k || instance.goal.size() != k)
    return "instance: start and goal must have one pose per object";
  for (ObjectId o = 0; o < static_cast<ObjectId>(k); ++o)
    for (PoseId p : {instance.start[o], instance.goal[o]}) {
      if (p < 0 || static_cast<std::size_t>(p) >= poseCount())
        return "instance: object " + std::to_string(o) + " at pose " + std::to_string(p) +
               " out of range";
      if (scene_.poses[p].type != instance.objectTypes[o])
        return "instance: object " + std::to_string(o) + " at pose " + std::to_string(p) +
               " of another type";
    }
  if (!validArrangement(instance.start))
    return "instance: objects overlap in the start arrangement";

  const double rg = scene_.options.gripperRadius;
  const double step =
      std::min(rg, *std::min_element(scene_.typeRadii.begin(), scene_.typeRadii.end())) / 4.0;
  constexpr double tol = 1e-9;
  constexpr double joinTol = 1e-6;
  Arrangement current = instance.start;

  // The first violation of a disc of radius r at c against the world, obstacles and the
  // resting objects (all but `except`).
  auto discViolation = [&](const Vec2& c, double r, ObjectId except,
                           const char* what) -> std::optional<std::string> {
    if (!discInside(c, r - tol, scene_.bounds))
      return std::string(what) + " at " + describe(c) + " leaves the world";
    for (std::size_t i = 0; i < scene_.obstacles.size(); ++i)
      if (pointRectDistance(c, scene_.obstacles[i]) < r - tol)
        return std::string(what) + " at " + describe(c) + " hits obstacle " + std::to_string(i);
    for (ObjectId o = 0; o < static_cast<ObjectId>(k); ++o) {
      if (o == except) continue;
      const PlanarPose& p = scene_.poses[current[o]];
      if ((c - poseCentre(p)).norm() < r + scene_.typeRadii[p.type] - tol)
        return std::string(what) + " at " + describe(c) + " hits object " + std::to_string(o) +
               " at pose " + std::to_string(current[o]);
    }
    return std::nullopt;
  };

  for (std::size_t m = 0; m < plan.moves.size(); ++m) {
    const Move& move = plan.moves[m];
    const std::string at = "move " + std::to_string(m) + ": ";
    if (move.object < 0 || static_cast<std::size_t>(move.object) >= k)
      return at + "object " + std::to_string(move.object) + " out of range";
    if (current[move.object] != move.from)
      return at + "object " + std::to_string(move.object) + " is at pose " +
             std::to_string(current[move.object]) + ", not at " + std::to_string(move.from);
    if (move.to < 0 || static_cast<std::size_t>(move.to) >= poseCount())
      return at + "target pose " + std::to_string(move.to) + " out of range";
    const TypeId type = instance.objectTypes[move.object];
    if (scene_.poses[move.to].type != type) return at + "target pose of another type";
    if (move.grasp < 0 || move.grasp >= scene_.options.grasps)
      return at + "grasp " + std::to_string(move.grasp) + " out of range";
    if (move.placeGrasp != move.grasp)
      return at + "placed with grasp " + std::to_string(move.placeGrasp) + ", picked with " +
             std::to_string(move.grasp) + " (planar grasps hold the object in different places)";
    const Vec2 offset = graspOffset(type, move.grasp);
    const Vec2 qFrom = poseCentre(scene_.poses[move.from]) + offset;
    const Vec2 qTo = poseCentre(scene_.poses[move.to]) + offset;

    struct Segment {
      const JointPath* path;
      const char* name;
      Vec2 start, end;
      bool holding;
    };
    const Segment segments[3] = {{&move.transitIn, "transit-in", scene_.home, qFrom, false},
                                 {&move.transfer, "transfer", qFrom, qTo, true},
                                 {&move.transitOut, "transit-out", qTo, scene_.home, false}};
    for (const Segment& s : segments) {
      const JointPath& path = *s.path;
      const std::string where = at + s.name + ": ";
      if (path.empty()) return where + "no waypoint";
      for (const Eigen::VectorXd& q : path)
        if (q.size() != 2 || !q.allFinite()) return where + "waypoints must be finite 2-vectors";
      if ((toVec2(path.front()) - s.start).norm() > joinTol)
        return where + "starts at " + describe(toVec2(path.front())) + ", not at " +
               describe(s.start);
      if ((toVec2(path.back()) - s.end).norm() > joinTol)
        return where + "ends at " + describe(toVec2(path.back())) + ", not at " + describe(s.end);
      const ObjectId except = s.holding ? move.object : kInvalidId;
      for (std::size_t i = 0; i < path.size(); ++i) {
        const Vec2 a = toVec2(path[i]);
        const Vec2 b = i + 1 < path.size() ? toVec2(path[i + 1]) : a;
        const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
        for (int j = 0; j <= samples; ++j) {
          const Vec2 c = a + (b - a) * (static_cast<double>(j) / samples);
          if (auto v = discViolation(c, rg, except, "the gripper")) return where + *v;
          if (s.holding)
            if (auto v = discViolation(c - offset, radius(type), except, "the held object"))
              return where + *v;
        }
      }
      if (s.holding) current[move.object] = move.to;
    }
  }
  for (ObjectId o = 0; o < static_cast<ObjectId>(k); ++o)
    if (current[o] != instance.goal[o])
      return "object " + std::to_string(o) + " ends at pose " + std::to_string(current[o]) +
             ", its goal is " + std::to_string(instance.goal[o]);
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Test scenes.

PlanarProblem planarCorridorCycle(int objects) {
  if (objects < 2)
    throw Error(ErrorKind::InvalidArgument, "planar scene",
                "a corridor cycle needs >= 2 objects, got " + std::to_string(objects));
  PlanarProblem problem;
  PlanarScene& s = problem.scene;
  // A corridor 0.12 m wide along y = 0.5 from x = 1.2 to the world's end, 0.3 m per slot.
  const double end = 1.4 + 0.3 * objects;
  s.bounds = {0.0, 0.0, end, 1.0};
  s.obstacles = {{1.2, 0.0, end, 0.44}, {1.2, 0.56, end, 1.0}};
  s.typeRadii = {0.05};
  s.options.gripperRadius = 0.04;
  s.options.clearance = 0.01;
  s.options.retreat = 0.05;
  s.options.grasps = 4;
  s.options.gridSpacing = 0.05;
  s.home = Vec2(0.1, 0.5);
  for (int slot = 0; slot < objects; ++slot)
    s.poses.push_back({0, end - 0.15 - 0.3 * slot, 0.5});  // slot 0 deepest, the last the mouth
  for (double x : {0.3, 0.5, 0.7, 0.9})
    for (double y : {0.2, 0.4, 0.6, 0.8}) s.poses.push_back({0, x, y});
  std::vector<PoseId> start, goal;
  for (int o = 0; o < objects; ++o) {
    start.push_back(o);
    goal.push_back((o + 1) % objects);
  }
  problem.instance.objectTypes.assign(objects, 0);
  problem.instance.start = Arrangement(start);
  problem.instance.goal = Arrangement(goal);
  return problem;
}

PlanarProblem planarCorridorSwap() { return planarCorridorCycle(2); }

namespace {

/// A valid, reachable position for an object of `type` at least `spacing` plus the radii away
/// from every pose of `placed`; nullopt after `attempts` failed draws.
std::optional<PlanarPose> drawPose(const PlanarSpace& space, TypeId type,
                                   const std::vector<PlanarPose>& placed, double spacing,
                                   int attempts, Rng& rng) {
  const PlanarRect& b = space.scene().bounds;
  const double r = space.radius(type);
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const PlanarPose p{type, rng.uniform(b.xmin + r, b.xmax - r),
                       rng.uniform(b.ymin + r, b.ymax - r)};
    bool apart = true;
    for (const PlanarPose& q : placed)
      apart &= std::hypot(p.x - q.x, p.y - q.y) >= r + space.radius(q.type) + spacing;
    if (apart && space.reachable(p)) return p;
  }
  return std::nullopt;
}

/// k objects of `types` (cycled) at random starts and goals: starts pairwise apart, goals
/// pairwise apart, and each object's move from start to goal possible when the others are out
/// of the way. Buffers every bufferStep for each type.
PlanarProblem randomField(PlanarScene scene, int objects, const std::vector<TypeId>& types,
                          double spacing, double bufferStep, std::uint64_t seed) {
  if (objects < 1)
    throw Error(ErrorKind::InvalidArgument, "planar scene",
                "objects must be >= 1, got " + std::to_string(objects));
  Rng rng(seed);
  PlanarSpace probe(scene);
  std::vector<PlanarPose> starts, goals;
  for (int o = 0; o < objects; ++o) {
    const TypeId type = types[static_cast<std::size_t>(o) % types.size()];
    bool placed = false;
    for (int attempt = 0; attempt < 50 && !placed; ++attempt) {
      const std::optional<PlanarPose> start = drawPose(probe, type, starts, spacing, 2000, rng);
      const std::optional<PlanarPose> goal = drawPose(probe, type, goals, spacing, 2000, rng);
      if (!start || !goal) break;
      const PoseId from = probe.addPose(*start), to = probe.addPose(*goal);
      placed = probe.feasibleMove(MoveQuery{o, from, to, {}, {}}, Termination::never()).found;
      if (placed) {
        starts.push_back(*start);
        goals.push_back(*goal);
      }
    }
    if (!placed)
      throw Error(ErrorKind::InvalidArgument, "planar scene",
                  std::to_string(objects) + " objects do not fit");
  }
  PlanarProblem problem;
  std::vector<PoseId> start, goal;
  for (const PlanarPose& p : starts) {
    start.push_back(static_cast<PoseId>(scene.poses.size()));
    problem.instance.objectTypes.push_back(p.type);
    scene.poses.push_back(p);
  }
  for (const PlanarPose& p : goals) {
    goal.push_back(static_cast<PoseId>(scene.poses.size()));
    scene.poses.push_back(p);
  }
  const PlanarRect& b = scene.bounds;
  for (double x = b.xmin + bufferStep / 2; x < b.xmax; x += bufferStep)
    for (double y = b.ymin + bufferStep / 2; y < b.ymax; y += bufferStep)
      for (TypeId t : types)
        if (probe.reachable({t, x, y})) scene.poses.push_back({t, x, y});
  problem.instance.start = Arrangement(start);
  problem.instance.goal = Arrangement(goal);
  problem.scene = std::move(scene);
  return problem;
}

}  // namespace

PlanarProblem planarOpenField(int objects, std::uint64_t seed) {
  PlanarScene scene;
  scene.bounds = {0.0, 0.0, 1.0, 1.0};
  scene.typeRadii = {0.04};
  scene.home = Vec2(0.04, 0.04);
  scene.options.gripperRadius = 0.03;
  scene.options.gridSpacing = 0.05;
  return randomField(std::move(scene), objects, {0}, 0.02, 0.2, seed);
}

PlanarProblem planarClutteredField(int objects, std::uint64_t seed) {
  PlanarScene scene;
  scene.bounds = {0.0, 0.0, 1.0, 1.0};
  scene.obstacles = {{0.30, 0.30, 0.40, 0.55},
                     {0.60, 0.60, 0.75, 0.70},
                     {0.55, 0.12, 0.70, 0.22},
                     {0.12, 0.70, 0.22, 0.85}};
  scene.typeRadii = {0.04, 0.055};
  scene.home = Vec2(0.04, 0.04);
  scene.options.gripperRadius = 0.03;
  scene.options.gridSpacing = 0.04;
  return randomField(std::move(scene), objects, {0, 1}, 0.005, 0.16, seed);
}

}  // namespace rearrange
