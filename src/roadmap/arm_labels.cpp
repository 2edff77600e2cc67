#include "rearrange/roadmap/arm_labels.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "parallel.hpp"
#include "rearrange/core/error.hpp"

namespace rearrange::roadmap {

namespace {
/// Steps between the coarse states of the swept-AABB pass.
constexpr int kCoarseStride = 8;
}  // namespace

/// The pool's resting objects prepared for queries: a PlacementSet for the batch narrow phase and
/// a uniform (x, y) grid over their AABBs for the swept-AABB candidates.
struct ArmLabels::Index {
  static constexpr double kCell = 0.1;  ///< grid cell size (m)

  PoseId count = 0;
  collision::PlacementSet set;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  int nx = 0, ny = 0;
  std::vector<std::vector<PoseId>> cells;

  Index(const ArmSetup& setup, const world::PosePool& pool)
      : count(static_cast<PoseId>(pool.size())) {
    std::vector<collision::PlacementSet::Placement> placements;
    placements.reserve(pool.size());
    for (PoseId p = 0; p < count; ++p)
      placements.push_back(
          {setup.restingShape(pool.type(p)), setup.restingShapePose(pool.type(p), pool.X_WO(p))});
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
          if (p >= first && p < end && set.aabb(static_cast<std::size_t>(p)).overlaps(box))
            out.push_back(p);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
};

ArmLabels::ArmLabels(std::shared_ptr<const ArmSetup> setup, const LabeledGraph& graph,
                     const world::PosePool& pool)
    : CachedLabelSource(setup->typeCount(), setup->maxGraspCount()),
      setup_(std::move(setup)),
      graph_(graph),
      pool_(pool) {}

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
                                            const LabelMode& mode, PoseId firstPose, PoseId endPose,
                                            geometry::Aabb* swept) const {
  const int dof = setup_->group().dof();
  if (qa.size() != dof || qb.size() != dof)
    throw Error(ErrorKind::InvalidArgument, "ArmLabels::motionLabels",
                "configurations must have " + std::to_string(dof) + " values");
  const Index& idx = index();
  if (firstPose < 0 || firstPose > endPose || endPose > idx.count)
    throw Error(ErrorKind::InvalidArgument, "ArmLabels::motionLabels",
                "pose range [" + std::to_string(firstPose) + ", " + std::to_string(endPose) +
                    ") outside the pool");
  const collision::HeldObject* held =
      mode.kind == MotionKind::Transfer ? &setup_->heldObject(mode.heldType, mode.grasp) : nullptr;
  std::vector<PoseId> out;
  if (swept) *swept = geometry::Aabb();
  if (firstPose == endPose && !swept) return out;

  // Coarse states every kCoarseStride steps; the states between two coarse ones lie in their
  // AABBs inflated by half the interval times the largest displacement of a step.
  const collision::CollisionChecker& checker = setup_->planningChecker();
  thread_local std::vector<geometry::Aabb> linkBoxes, coarseBoxes;
  thread_local std::vector<PoseId> candidates;
  thread_local std::vector<int> hits;
  thread_local std::vector<char> skip;
  const int n = setup_->motionSteps(qa, qb);
  const double step = (qb - qa).cwiseAbs().dot(setup_->jointReach()) / n;
  const int intervals = (n + kCoarseStride - 1) / kCoarseStride;
  auto coarseState = [&](int j) { return std::min(j * kCoarseStride, n); };
  Eigen::VectorXd q(dof);
  auto stateBox = [&](int k) {
    q = qa + (qb - qa) * (static_cast<double>(k) / n);
    checker.armAabbs(q, linkBoxes, held);
    geometry::Aabb box;
    for (const geometry::Aabb& b : linkBoxes) box.extend(b);
    return box;
  };
  coarseBoxes.resize(static_cast<std::size_t>(intervals) + 1);
  for (int j = 0; j <= intervals; ++j)
    coarseBoxes[static_cast<std::size_t>(j)] = stateBox(coarseState(j));

  skip.assign(static_cast<std::size_t>(idx.count), 1);  // 0: a candidate not found yet
  for (int j = 0; j < intervals; ++j) {
    const int k0 = coarseState(j), k1 = coarseState(j + 1);
    geometry::Aabb interval = coarseBoxes[static_cast<std::size_t>(j)];
    interval.extend(coarseBoxes[static_cast<std::size_t>(j) + 1]);
    interval = interval.inflated(0.5 * (k1 - k0) * step);
    if (swept) swept->extend(interval);
    idx.query(interval, firstPose, endPose, candidates);
    bool any = false;
    for (PoseId p : candidates)
      if (std::find(out.begin(), out.end(), p) == out.end()) {
        skip[static_cast<std::size_t>(p)] = 0;
        any = true;
      }
    if (!any) continue;
    // Every state of the interval goes to the batch query, which tests only the candidates
    // not found yet (the skip mask) after its own AABB prefilter.
    for (int k = k0; k <= k1; ++k) {
      q = qa + (qb - qa) * (static_cast<double>(k) / n);
      checker.collidingPlacements(q, idx.set, hits, held, &skip);
      for (int p : hits) {
        skip[static_cast<std::size_t>(p)] = 1;
        out.push_back(p);
      }
    }
    for (PoseId p : candidates) skip[static_cast<std::size_t>(p)] = 1;
  }
  std::sort(out.begin(), out.end());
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
  return !setup_->heldMotionClear(qa, qb, setup_->heldObject(mode.heldType, mode.grasp));
}

bool ArmLabels::motionBlocked(EdgeId edge, const LabelMode& mode) {
  return edgeBlocked(edge, mode);
}

std::size_t ArmLabels::modeSlot(const LabelMode& mode) const {
  return mode.kind == MotionKind::Transit
             ? 0
             : 1 + static_cast<std::size_t>(mode.heldType) * setup_->maxGraspCount() +
                   static_cast<std::size_t>(mode.grasp);
}

geometry::Aabb& ArmLabels::sweptRegion(EdgeId edge, const LabelMode& mode) {
  const std::size_t m = modeSlot(mode);
  if (swept_.size() <= m) swept_.resize(m + 1);
  std::vector<geometry::Aabb>& perEdge = swept_[m];
  if (perEdge.size() < graph_.edgeCount()) perEdge.resize(graph_.edgeCount());
  return perEdge[static_cast<std::size_t>(edge)];
}

void ArmLabels::computeLabels(EdgeId edge, const LabelMode& mode, PoseId firstPose, PoseId endPose,
                              std::vector<PoseId>& labels) {
  geometry::Aabb& region = sweptRegion(edge, mode);
  if (!region.empty()) {  // labelling poses added since: only those the motion may reach
    thread_local std::vector<PoseId> near;
    index().query(region, firstPose, endPose, near);
    if (near.empty()) return;
  }
  const Eigen::VectorXd qa = graph_.configuration(graph_.edgeSource(edge));
  const Eigen::VectorXd qb = graph_.configuration(graph_.edgeTarget(edge));
  const std::vector<PoseId> found = motionLabels(qa, qb, mode, firstPose, endPose, &region);
  labels.insert(labels.end(), found.begin(), found.end());
}

std::size_t ArmLabels::precompute(bool transfer, int threads, const ProgressLog& log) {
  const auto poses = static_cast<PoseId>(pool_.size());
  index();  // built here, before the threads read it
  // Transfer modes of the (type, grasp) pairs some pose has: no search uses the others.
  std::vector<LabelMode> todo{LabelMode::transit()};
  if (transfer)
    for (const LabelMode& mode : modes()) {
      if (mode.kind != MotionKind::Transfer) continue;
      bool used = false;
      for (PoseId p = 0; p < poses && !used; ++p)
        if (pool_.type(p) == mode.heldType) used = graph_.graspVertex(p, mode.grasp) != kInvalidId;
      if (used) todo.push_back(mode);
    }
  std::size_t done = 0;
  struct Work {
    EdgeId edge;
    PoseId covered;  ///< poses cached already (-1: none)
    bool blocked;
    std::vector<PoseId> poses;
    geometry::Aabb swept;
  };
  std::vector<Work> work;
  for (const LabelMode& mode : todo) {
    work.clear();
    for (EdgeId e = 0; e < static_cast<EdgeId>(graph_.edgeCount()); ++e) {
      PoseId covered;
      const EdgeLabels cachedLabels = cached(e, mode, covered);
      if (covered >= 0 && (cachedLabels.blocked || covered >= poses)) continue;
      work.push_back(Work{e, covered, covered >= 0 && cachedLabels.blocked,
                          std::vector<PoseId>(cachedLabels.poses.begin(), cachedLabels.poses.end()),
                          sweptRegion(e, mode)});
    }
    parallelFor(work.size(), threads, [&](std::size_t i) {
      Work& w = work[i];
      if (w.covered < 0) w.blocked = edgeBlocked(w.edge, mode);
      if (w.blocked) return;
      const PoseId first = std::max<PoseId>(w.covered, 0);
      if (!w.swept.empty()) {  // poses added since: only those the motion may reach
        std::vector<PoseId> near;
        index_->query(w.swept, first, poses, near);
        if (near.empty()) return;
      }
      const Eigen::VectorXd qa = graph_.configuration(graph_.edgeSource(w.edge));
      const Eigen::VectorXd qb = graph_.configuration(graph_.edgeTarget(w.edge));
      const std::vector<PoseId> more = motionLabels(qa, qb, mode, first, poses, &w.swept);
      w.poses.insert(w.poses.end(), more.begin(), more.end());
    });
    for (const Work& w : work) {
      preload(w.edge, mode, w.blocked, w.poses, poses);
      sweptRegion(w.edge, mode) = w.swept;
    }
    done += work.size();
    if (log && !work.empty())
      log(mode.kind == MotionKind::Transit
              ? "labels: transit labels of " + std::to_string(work.size()) + " edges"
              : "labels: transfer labels (type " + std::to_string(mode.heldType) + ", grasp " +
                    std::to_string(mode.grasp) + ") of " + std::to_string(work.size()) + " edges");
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
      const std::size_t m = modeSlot(mode);
      if (m < swept_.size() && static_cast<std::size_t>(e) < swept_[m].size())
        r.swept = swept_[m][static_cast<std::size_t>(e)];
      out.push_back(std::move(r));
    }
  return out;
}

void ArmLabels::load(const std::vector<LabelRecord>& records, PoseId covered) {
  for (const LabelRecord& r : records) {
    preload(r.edge, r.mode, r.blocked, r.poses, covered);
    sweptRegion(r.edge, r.mode) = r.swept;
  }
}

}  // namespace rearrange::roadmap
