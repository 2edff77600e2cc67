#include "rearrange/roadmap/arm_labels.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "parallel.hpp"
#include "rearrange/core/error.hpp"

namespace rearrange::roadmap {

/// The pool's resting objects prepared for queries: a PlacementSet for the batch narrow phase and
/// a uniform (x, y) grid over their AABBs for the swept-AABB candidates.
struct ArmLabels::Index {
  static constexpr double kCell = 0.1;  ///< grid cell size (m)

  PoseId count = 0;
  collision::PlacementSet set;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  int nx = 0, ny = 0;
  std::vector<std::vector<PoseId>> cells;

  Index(const ArmSetup& setup, const world::PosePool& pool) : count(static_cast<PoseId>(pool.size())) {
    std::vector<collision::PlacementSet::Placement> placements;
    placements.reserve(pool.size());
    for (PoseId p = 0; p < count; ++p)
      placements.push_back({setup.restingShape(pool.type(p)), setup.restingShapePose(pool.type(p), pool.X_WO(p))});
    set = collision::PlacementSet(std::move(placements));
    if (count == 0) return;
    geometry::Aabb all;
    for (PoseId p = 0; p < count; ++p) all.extend(set.aabb(static_cast<std::size_t>(p)));
    origin = all.min.head<2>();
    nx = std::max(1, static_cast<int>(std::ceil((all.max.x() - origin.x()) / kCell)));
    ny = std::max(1, static_cast<int>(std::ceil((all.max.y() - origin.y()) / kCell)));
    cells.resize(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
    for (PoseId p = 0; p < count; ++p) {
      int x0, x1, y0, y1;
      range(set.aabb(static_cast<std::size_t>(p)), x0, x1, y0, y1);
      for (int x = x0; x <= x1; ++x)
        for (int y = y0; y <= y1; ++y) cells[static_cast<std::size_t>(x) * ny + y].push_back(p);
    }
  }

  /// The cells a box covers, clamped to the grid.
  void range(const geometry::Aabb& box, int& x0, int& x1, int& y0, int& y1) const {
    auto cell = [&](double v, double o, int n) {
      return std::clamp(static_cast<int>(std::floor((v - o) / kCell)), 0, n - 1);
    };
    x0 = cell(box.min.x(), origin.x(), nx);
    x1 = cell(box.max.x(), origin.x(), nx);
    y0 = cell(box.min.y(), origin.y(), ny);
    y1 = cell(box.max.y(), origin.y(), ny);
  }

  /// Appends the poses in [first, end) whose AABB overlaps `box`, ascending and unique.
  void query(const geometry::Aabb& box, PoseId first, PoseId end, std::vector<PoseId>& out) const {
    out.clear();
    if (count == 0 || box.empty()) return;
    int x0, x1, y0, y1;
    range(box, x0, x1, y0, y1);
    for (int x = x0; x <= x1; ++x)
      for (int y = y0; y <= y1; ++y)
        for (PoseId p : cells[static_cast<std::size_t>(x) * ny + y])
          if (p >= first && p < end && set.aabb(static_cast<std::size_t>(p)).overlaps(box)) out.push_back(p);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
};

ArmLabels::ArmLabels(std::shared_ptr<const ArmSetup> setup, const LabeledGraph& graph, const world::PosePool& pool)
    : CachedLabelSource(setup->typeCount(), setup->maxGraspCount()), setup_(std::move(setup)), graph_(graph), pool_(pool) {}

ArmLabels::~ArmLabels() = default;

const ArmLabels::Index& ArmLabels::index() const {
  if (!index_ || index_->count != static_cast<PoseId>(pool_.size()))
    index_ = std::make_shared<const Index>(*setup_, pool_);
  return *index_;
}

std::vector<LabelMode> ArmLabels::modes() const {
  std::vector<LabelMode> out{LabelMode::transit()};
  for (std::size_t t = 0; t < setup_->typeCount(); ++t)
    for (std::size_t g = 0; g < setup_->graspSet(static_cast<TypeId>(t)).size(); ++g)
      out.push_back(LabelMode::transfer(static_cast<TypeId>(t), static_cast<GraspId>(g)));
  return out;
}

std::vector<PoseId> ArmLabels::motionLabels(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                                            const LabelMode& mode, PoseId firstPose, PoseId endPose) const {
  const int dof = setup_->group().dof();
  if (qa.size() != dof || qb.size() != dof)
    throw Error(ErrorKind::InvalidArgument, "ArmLabels::motionLabels",
                "configurations must have " + std::to_string(dof) + " values");
  const Index& idx = index();
  if (firstPose < 0 || firstPose > endPose || endPose > idx.count)
    throw Error(ErrorKind::InvalidArgument, "ArmLabels::motionLabels",
                "pose range [" + std::to_string(firstPose) + ", " + std::to_string(endPose) + ") outside the pool");
  const collision::HeldObject* held =
      mode.kind == MotionKind::Transfer ? &setup_->heldObject(mode.heldType, mode.grasp) : nullptr;
  std::vector<PoseId> out;
  if (firstPose == endPose) return out;

  const collision::CollisionChecker& checker = setup_->planningChecker();
  thread_local std::vector<geometry::Aabb> linkBoxes, stateBoxes;
  thread_local std::vector<PoseId> candidates;
  thread_local std::vector<int> hits;
  thread_local std::vector<char> marked;
  const int n = setup_->motionSteps(qa, qb);
  stateBoxes.assign(static_cast<std::size_t>(n) + 1, geometry::Aabb());
  geometry::Aabb swept;
  Eigen::VectorXd q(dof);
  for (int k = 0; k <= n; ++k) {
    q = qa + (qb - qa) * (static_cast<double>(k) / n);
    checker.armAabbs(q, linkBoxes, held);
    for (const geometry::Aabb& b : linkBoxes) stateBoxes[static_cast<std::size_t>(k)].extend(b);
    swept.extend(stateBoxes[static_cast<std::size_t>(k)]);
  }
  idx.query(swept, firstPose, endPose, candidates);
  if (candidates.empty()) return out;

  marked.assign(static_cast<std::size_t>(endPose - firstPose), 0);
  for (int k = 0; k <= n; ++k) {
    const geometry::Aabb& box = stateBoxes[static_cast<std::size_t>(k)];
    bool near = false;
    for (PoseId p : candidates)
      if (!marked[static_cast<std::size_t>(p - firstPose)] && idx.set.aabb(static_cast<std::size_t>(p)).overlaps(box)) {
        near = true;
        break;
      }
    if (!near) continue;
    q = qa + (qb - qa) * (static_cast<double>(k) / n);
    checker.collidingPlacements(q, idx.set, hits, held);
    for (int p : hits)
      if (p >= firstPose && p < endPose) marked[static_cast<std::size_t>(p - firstPose)] = 1;
  }
  for (PoseId p : candidates)
    if (marked[static_cast<std::size_t>(p - firstPose)]) out.push_back(p);
  return out;
}

bool ArmLabels::edgeBlocked(EdgeId edge, const LabelMode& mode) const {
  if (mode.kind == MotionKind::Transit) return false;  // every graph edge is a valid arm motion
  const VertexId a = graph_.edgeSource(edge), b = graph_.edgeTarget(edge);
  for (const VertexId v : {a, b})
    if (graph_.kind(v) == VertexKind::Grasp && graph_.vertexGrasp(v) == mode.grasp &&
        pool_.type(graph_.vertexPose(v)) == mode.heldType)
      return false;  // the approach of a pose of this type in this grasp: checked at build time
  const Eigen::VectorXd qa = graph_.configuration(a);
  const Eigen::VectorXd qb = graph_.configuration(b);
  return !setup_->motionValid(qa, qb, &setup_->heldObject(mode.heldType, mode.grasp));
}

bool ArmLabels::motionBlocked(EdgeId edge, const LabelMode& mode) { return edgeBlocked(edge, mode); }

void ArmLabels::computeLabels(EdgeId edge, const LabelMode& mode, PoseId firstPose, PoseId endPose,
                              std::vector<PoseId>& labels) {
  const Eigen::VectorXd qa = graph_.configuration(graph_.edgeSource(edge));
  const Eigen::VectorXd qb = graph_.configuration(graph_.edgeTarget(edge));
  const std::vector<PoseId> found = motionLabels(qa, qb, mode, firstPose, endPose);
  labels.insert(labels.end(), found.begin(), found.end());
}

std::size_t ArmLabels::precompute(bool transfer, int threads, const ProgressLog& log) {
  const auto poses = static_cast<PoseId>(pool_.size());
  index();  // built here, before the threads read it
  std::vector<LabelMode> todo = transfer ? modes() : std::vector<LabelMode>{LabelMode::transit()};
  std::size_t done = 0;
  std::vector<EdgeId> edges;
  struct Result {
    bool blocked = false;
    std::vector<PoseId> poses;
  };
  std::vector<Result> results;
  for (const LabelMode& mode : todo) {
    edges.clear();
    for (EdgeId e = 0; e < static_cast<EdgeId>(graph_.edgeCount()); ++e) {
      PoseId covered;
      const bool blocked = cached(e, mode, covered).blocked;
      if (covered < poses && !(covered >= 0 && blocked)) edges.push_back(e);
    }
    results.assign(edges.size(), Result());
    parallelFor(edges.size(), threads, [&](std::size_t i) {
      results[i].blocked = edgeBlocked(edges[i], mode);
      if (results[i].blocked) return;
      const Eigen::VectorXd qa = graph_.configuration(graph_.edgeSource(edges[i]));
      const Eigen::VectorXd qb = graph_.configuration(graph_.edgeTarget(edges[i]));
      results[i].poses = motionLabels(qa, qb, mode, 0, poses);
    });
    for (std::size_t i = 0; i < edges.size(); ++i)
      preload(edges[i], mode, results[i].blocked, results[i].poses, poses);
    done += edges.size();
    if (log && !edges.empty())
      log(mode.kind == MotionKind::Transit
              ? "labels: transit labels of " + std::to_string(edges.size()) + " edges"
              : "labels: transfer labels (type " + std::to_string(mode.heldType) + ", grasp " +
                    std::to_string(mode.grasp) + ") of " + std::to_string(edges.size()) + " edges");
  }
  return done;
}

std::vector<LabelRecord> ArmLabels::records(std::size_t edgeLimit, PoseId poseLimit) const {
  std::vector<LabelRecord> out;
  const auto edges = static_cast<EdgeId>(std::min(edgeLimit, graph_.edgeCount()));
  for (const LabelMode& mode : modes())
    for (EdgeId e = 0; e < edges; ++e) {
      PoseId covered;
      const EdgeLabels labels = cached(e, mode, covered);
      if (covered < 0 || (covered < poseLimit && !labels.blocked)) continue;
      LabelRecord r;
      r.edge = e;
      r.mode = mode;
      r.blocked = labels.blocked;
      for (PoseId p : labels.poses)
        if (p < poseLimit) r.poses.push_back(p);
      out.push_back(std::move(r));
    }
  return out;
}

void ArmLabels::load(const std::vector<LabelRecord>& records, PoseId covered) {
  for (const LabelRecord& r : records) preload(r.edge, r.mode, r.blocked, r.poses, covered);
}

}  // namespace rearrange::roadmap
