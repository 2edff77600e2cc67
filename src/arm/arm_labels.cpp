#include "rearrange/arm/arm_labels.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

#include "parallel.hpp"
#include "rearrange/core/error.hpp"

namespace rearrange::arm {

/// The resting objects of pool poses [first, count) prepared for queries: a PlacementSet (entry
/// p - first for pose p) for the batch narrow phase and a uniform (x, y) grid over their AABBs for
/// the swept-AABB candidates. Labelling poses added to the pool uses an index of those alone, so
/// its candidate queries do not walk the whole pool only to leave it out.
struct ArmLabels::Index {
  static constexpr double kCell = 0.1;      ///< grid cell size (m)
  static constexpr PoseId kScanPoses = 64;  ///< up to this many poses, query() scans them all

  PoseId first = 0;
  PoseId count = 0;
  collision::PlacementSet set;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  int nx = 0, ny = 0;
  std::vector<std::vector<PoseId>> cells;

  Index(const arm::ArmWorld& armWorld, const world::PosePool& pool, PoseId firstPose)
      : first(firstPose), count(static_cast<PoseId>(pool.size())) {
    std::vector<collision::PlacementSet::Placement> placements;
    placements.reserve(pool.size() - static_cast<std::size_t>(first));
    for (PoseId p = first; p < count; ++p)
      placements.push_back({armWorld.restingShape(pool.type(p)),
                            armWorld.restingShapePose(pool.type(p), pool.X_WO(p))});
    set = collision::PlacementSet(std::move(placements));
    if (count == first) return;
    geometry::Aabb all;
    for (PoseId p = first; p < count; ++p) all.extend(aabb(p));
    origin = all.min.head<2>();
    nx = std::max(1, static_cast<int>(std::ceil((all.max.x() - origin.x()) / kCell)));
    ny = std::max(1, static_cast<int>(std::ceil((all.max.y() - origin.y()) / kCell)));
    cells.resize(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
    for (PoseId p = first; p < count; ++p) {
      int x0, x1, y0, y1;
      range(aabb(p), x0, x1, y0, y1);
      for (int x = x0; x <= x1; ++x)
        for (int y = y0; y <= y1; ++y) cells[static_cast<std::size_t>(x) * ny + y].push_back(p);
    }
  }

  const geometry::Aabb& aabb(PoseId p) const {
    return set.aabb(static_cast<std::size_t>(p - first));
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

  /// Sets `out` to the poses in [lo, hi) whose AABB overlaps `box`, each once, in no particular
  /// order (the grid's cells repeat a pose; a per-thread stamp per pose drops the repeats, which
  /// costs less than sorting them out).
  void query(const geometry::Aabb& box, PoseId lo, PoseId hi, std::vector<PoseId>& out) const {
    out.clear();
    if (count == first || box.empty()) return;
    if (count - first <= kScanPoses) {  // a few added poses: a scan beats the grid
      for (PoseId p = std::max(lo, first); p < hi; ++p)
        if (aabb(p).overlaps(box)) out.push_back(p);
      return;
    }
    thread_local std::vector<std::uint32_t> stamps;
    thread_local std::uint32_t stamp = 0;
    if (stamps.size() < static_cast<std::size_t>(count - first)) stamps.resize(count - first, 0);
    if (++stamp == 0) {  // wrapped: forget every old stamp
      std::fill(stamps.begin(), stamps.end(), 0);
      stamp = 1;
    }
    int x0, x1, y0, y1;
    range(box, x0, x1, y0, y1);
    for (int x = x0; x <= x1; ++x)
      for (int y = y0; y <= y1; ++y)
        for (PoseId p : cells[static_cast<std::size_t>(x) * ny + y]) {
          std::uint32_t& seen = stamps[static_cast<std::size_t>(p - first)];
          if (seen == stamp) continue;
          seen = stamp;
          if (p >= lo && p < hi && aabb(p).overlaps(box)) out.push_back(p);
        }
  }
};

ArmLabels::ArmLabels(std::shared_ptr<const arm::ArmWorld> armWorld,
                     const roadmap::LabeledGraph& graph, const world::PosePool& pool)
    : roadmap::CachedLabelSource(armWorld->typeCount(), armWorld->maxGraspCount()),
      armWorld_(std::move(armWorld)),
      graph_(graph),
      pool_(pool) {}

ArmLabels::~ArmLabels() = default;

std::shared_ptr<const ArmLabels::Index> ArmLabels::index(PoseId first) const {
  const std::lock_guard<std::mutex> lock(indexMutex_);
  std::shared_ptr<const Index>& slot = first == 0 ? index_ : addedIndex_;
  if (!slot || slot->first != first || slot->count != static_cast<PoseId>(pool_.size()))
    slot = std::make_shared<const Index>(*armWorld_, pool_, first);
  return slot;
}

std::vector<roadmap::LabelMode> ArmLabels::modes() const {
  std::vector<roadmap::LabelMode> out{roadmap::LabelMode::transit()};
  for (std::size_t t = 0; t < armWorld_->typeCount(); ++t) {
    // One mode per grasp class: the grasps of a class hold the object in the same space.
    const std::vector<GraspId>& classes =
        armWorld_->graspSet(static_cast<TypeId>(t)).graspClasses();
    for (std::size_t g = 0; g < classes.size(); ++g)
      if (classes[g] == static_cast<GraspId>(g))
        out.push_back(
            roadmap::LabelMode::transfer(static_cast<TypeId>(t), static_cast<GraspId>(g)));
  }
  return out;
}

std::vector<PoseId> ArmLabels::motionLabels(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                                            const roadmap::LabelMode& mode, PoseId firstPose,
                                            PoseId endPose, geometry::Aabb* swept) const {
  std::vector<std::vector<PoseId>> labels;
  std::vector<geometry::Aabb> regions;
  motionLabels(qa, qb, {mode}, firstPose, endPose, labels, swept ? &regions : nullptr);
  if (swept) *swept = regions[0];
  return std::move(labels[0]);
}

void ArmLabels::motionLabels(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                             const std::vector<roadmap::LabelMode>& modes, PoseId firstPose,
                             PoseId endPose, std::vector<std::vector<PoseId>>& labels,
                             std::vector<geometry::Aabb>* swept) const {
  const int dof = armWorld_->group().dof();
  if (qa.size() != dof || qb.size() != dof)
    throw Error(ErrorKind::InvalidArgument, "ArmLabels::motionLabels",
                "configurations must have " + std::to_string(dof) + " values");
  if (firstPose < 0 || firstPose > endPose || endPose > static_cast<PoseId>(pool_.size()))
    throw Error(ErrorKind::InvalidArgument, "ArmLabels::motionLabels",
                "pose range [" + std::to_string(firstPose) + ", " + std::to_string(endPose) +
                    ") outside the pool");
  const std::shared_ptr<const Index> indexHeld = index(firstPose);
  const Index& idx = *indexHeld;
  // Body 0 is the arm; each transfer mode adds its held object alone. A mode's labels are the
  // arm's hits and its held object's: the arm's links move the same whatever they hold.
  thread_local std::vector<const collision::HeldObject*> bodies;
  thread_local std::vector<int> bodyOfMode;
  bodies.assign(1, nullptr);
  bodyOfMode.clear();
  for (const roadmap::LabelMode& mode : modes) {
    if (mode.kind == roadmap::MotionKind::Transit) {
      bodyOfMode.push_back(0);
      continue;
    }
    bodyOfMode.push_back(static_cast<int>(bodies.size()));
    bodies.push_back(&armWorld_->heldObject(mode.heldType, mode.grasp));
  }
  const std::size_t bodyCount = bodies.size();
  labels.assign(modes.size(), {});
  if (swept) swept->assign(modes.size(), geometry::Aabb());
  if (firstPose == endPose && !swept) return;

  // Each state's pieces: one box per link of the arm (armAabbLinks()), then one per held object.
  // The states of an interval (ArmWorld::kIntervalSteps) lie in the union of their pieces' boxes
  // at its ends inflated by half the interval times the largest displacement of a step (the
  // reach covers every held object); an interval's candidates are the poses one of those boxes
  // overlaps (per link: the whole arm's box would take in most of a table), and only intervals
  // with candidates have their states go to the narrow phase.
  const collision::CollisionChecker& checker = armWorld_->planningChecker();
  constexpr int kIntervalSteps = arm::ArmWorld::kIntervalSteps;
  const std::size_t links = checker.armAabbLinks().size();
  const std::size_t pieces = links + bodyCount - 1;
  auto bodyOfPiece = [&](std::size_t piece) { return piece < links ? 0 : piece - links + 1; };
  thread_local std::vector<geometry::Aabb> fromBoxes, toBoxes;  // per piece, at k0 and k1
  thread_local std::vector<std::vector<char>> found;            // per body, per pose
  thread_local std::vector<const collision::HeldObject*> active;
  thread_local std::vector<const std::vector<collision::PlacementCandidate>*> activeCandidates;
  thread_local std::vector<std::size_t> activeBody;
  thread_local std::vector<std::vector<int>> hits;
  // Per body: the placements (pose - idx.first) an interval may reach, not found yet, and for
  // the arm the links whose boxes reach each.
  thread_local std::vector<std::vector<collision::PlacementCandidate>> candidates;
  thread_local std::vector<std::vector<PoseId>> bodyLabels;
  thread_local std::vector<PoseId> near;
  thread_local std::vector<geometry::Aabb> bodySwept;
  arm::ArmWorld::MotionStates states(*armWorld_, qa, qb);
  const int n = states.steps();
  const auto poseCount = static_cast<std::size_t>(idx.count - idx.first);  // marks: p - idx.first
  found.resize(bodyCount);
  candidates.resize(bodyCount);
  bodyLabels.resize(bodyCount);
  bodySwept.assign(bodyCount, geometry::Aabb());
  for (std::size_t b = 0; b < bodyCount; ++b) {
    found[b].assign(poseCount, 0);
    bodyLabels[b].clear();
  }
  // Collects, per body, the poses not found yet whose AABB overlaps one of its pieces' interval
  // boxes, with the pieces that do (the narrow phase tests a pose against those links' shapes
  // alone); true if there is one. The index is asked once per body, for the union of its
  // pieces (asked per piece, it walks the cells the links share again and again); each pose it
  // returns is then tested per piece.
  thread_local std::vector<geometry::Aabb> pieceBoxes;
  auto collect = [&]() {
    bool any = false;
    for (std::size_t b = 0; b < bodyCount; ++b) {
      candidates[b].clear();
      const std::size_t begin = b == 0 ? 0 : links + b - 1, end = b == 0 ? links : begin + 1;
      geometry::Aabb all;
      for (std::size_t piece = begin; piece < end; ++piece) all.extend(pieceBoxes[piece]);
      idx.query(all, firstPose, endPose, near);
      for (PoseId p : near) {
        const auto i = static_cast<std::size_t>(p - idx.first);
        // A held object need not test what the arm has hit: the mode has that label already.
        if (found[b][i] || (b > 0 && found[0][i])) continue;
        const geometry::Aabb& poseBox = idx.aabb(p);
        bool overlaps = false;
        std::uint32_t reaching = 0;  // bit i: piece begin + i (the checker tests links 32.. always)
        for (std::size_t piece = begin; piece < end; ++piece)
          if (pieceBoxes[piece].overlaps(poseBox)) {
            overlaps = true;
            if (piece - begin < 32) reaching |= std::uint32_t{1} << (piece - begin);
          }
        if (!overlaps) continue;
        candidates[b].push_back(collision::PlacementCandidate{static_cast<int>(i), reaching});
        any = true;
      }
    }
    return any;
  };
  // The narrow phase at the states [lo, hi] for the candidates collect() left; a candidate found
  // is not tested again. A state shared by two intervals reuses its forward kinematics.
  auto check = [&](int lo, int hi) {
    active.clear();
    activeCandidates.clear();
    activeBody.clear();
    for (std::size_t b = 0; b < bodyCount; ++b) {
      if (candidates[b].empty()) continue;
      active.push_back(bodies[b]);
      activeCandidates.push_back(&candidates[b]);
      activeBody.push_back(b);
    }
    std::size_t left = active.size();
    for (int k = lo; k <= hi && left > 0; ++k) {
      checker.collidingPlacements(states.at(k), idx.set, active, activeCandidates, hits);
      for (std::size_t a = 0; a < active.size(); ++a) {
        if (hits[a].empty()) continue;
        const std::size_t b = activeBody[a];
        for (int i : hits[a]) {
          found[b][static_cast<std::size_t>(i)] = 1;
          bodyLabels[b].push_back(idx.first + i);
        }
        std::vector<collision::PlacementCandidate>& open = candidates[b];
        open.erase(std::remove_if(open.begin(), open.end(),
                                  [&](const collision::PlacementCandidate& c) {
                                    return found[b][static_cast<std::size_t>(c.placement)];
                                  }),
                   open.end());
        left -= open.empty();
      }
    }
  };
  const bool labelling = firstPose < endPose;
  checker.bodyAabbs(states.at(0), bodies, toBoxes);
  pieceBoxes.resize(pieces);
  for (int k0 = 0; k0 < n; k0 += kIntervalSteps) {
    const int k1 = std::min(k0 + kIntervalSteps, n);
    std::swap(fromBoxes, toBoxes);
    checker.bodyAabbs(states.at(k1), bodies, toBoxes);
    for (std::size_t piece = 0; piece < pieces; ++piece) {
      geometry::Aabb& box = pieceBoxes[piece];
      box = arm::ArmWorld::intervalRegion(fromBoxes[piece], toBoxes[piece], k1 - k0,
                                          states.stepReach());
      bodySwept[bodyOfPiece(piece)].extend(box);
    }
    if (labelling && collect()) check(k0, k1);
  }
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const auto b = static_cast<std::size_t>(bodyOfMode[m]);
    std::vector<PoseId>& out = labels[m];
    out = bodyLabels[0];
    if (b > 0) out.insert(out.end(), bodyLabels[b].begin(), bodyLabels[b].end());
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    if (swept) {
      (*swept)[m] = bodySwept[0];
      (*swept)[m].extend(bodySwept[b]);
    }
  }
}

void ArmLabels::blockedModes(EdgeId edge, const std::vector<roadmap::LabelMode>& modes,
                             std::vector<char>& blocked) const {
  blocked.assign(modes.size(), 0);
  const VertexId a = graph_.edgeSource(edge), b = graph_.edgeTarget(edge);
  std::vector<const collision::HeldObject*> held;
  std::vector<std::size_t> modeOfHeld;
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const roadmap::LabelMode& mode = modes[m];
    if (mode.kind == roadmap::MotionKind::Transit)
      continue;  // every graph edge is a valid arm motion
    // An approach of a pose of this type in a grasp of this grasp's class: checked at build.
    const world::GraspSet& grasps = armWorld_->graspSet(mode.heldType);
    bool approach = false;
    for (const VertexId v : {a, b})
      approach |= graph_.kind(v) == roadmap::VertexKind::Grasp &&
                  pool_.type(graph_.vertexPose(v)) == mode.heldType &&
                  grasps.graspClass(graph_.vertexGrasp(v)) == grasps.graspClass(mode.grasp);
    if (approach) continue;
    held.push_back(&armWorld_->heldObject(mode.heldType, mode.grasp));
    modeOfHeld.push_back(m);
  }
  if (held.empty()) return;
  std::vector<char> clear;
  armWorld_->heldMotionsClear(graph_.configuration(a), graph_.configuration(b), held, clear);
  for (std::size_t h = 0; h < held.size(); ++h) blocked[modeOfHeld[h]] = !clear[h];
}

bool ArmLabels::edgeBlocked(EdgeId edge, const roadmap::LabelMode& mode) const {
  std::vector<char> blocked;
  blockedModes(edge, {mode}, blocked);
  return blocked[0];
}

bool ArmLabels::motionBlocked(EdgeId edge, const roadmap::LabelMode& mode) {
  return edgeBlocked(edge, mode);
}

std::size_t ArmLabels::modeSlot(const roadmap::LabelMode& mode) const {
  return mode.kind == roadmap::MotionKind::Transit
             ? 0
             : 1 + static_cast<std::size_t>(mode.heldType) * armWorld_->maxGraspCount() +
                   static_cast<std::size_t>(mode.grasp);
}

geometry::Aabb& ArmLabels::sweptRegion(EdgeId edge, const roadmap::LabelMode& mode) {
  const std::size_t m = modeSlot(mode);
  if (swept_.size() <= m) swept_.resize(m + 1);
  std::vector<geometry::Aabb>& perEdge = swept_[m];
  if (perEdge.size() < graph_.edgeCount()) perEdge.resize(graph_.edgeCount());
  return perEdge[static_cast<std::size_t>(edge)];
}

const std::vector<roadmap::LabelMode>& ArmLabels::usedModes() const {
  const std::pair<std::size_t, std::size_t> shape{pool_.size(), graph_.vertexCount()};
  if (usedModesFor_ == shape && !usedModes_.empty()) return usedModes_;
  usedModesFor_ = shape;
  usedModes_.assign(1, roadmap::LabelMode::transit());
  const auto poses = static_cast<PoseId>(pool_.size());
  for (const roadmap::LabelMode& mode : modes()) {
    if (mode.kind != roadmap::MotionKind::Transfer) continue;
    const world::GraspSet& grasps = armWorld_->graspSet(mode.heldType);
    bool used = false;
    for (PoseId p = 0; p < poses && !used; ++p)
      if (pool_.type(p) == mode.heldType)
        for (const roadmap::GraspVertices& g : graph_.graspsAt(p))
          used |= grasps.graspClass(g.grasp) == mode.grasp;
    if (used) usedModes_.push_back(mode);
  }
  return usedModes_;
}

void ArmLabels::labelEdge(EdgeId edge, std::vector<ModeWork>& work, PoseId endPose) const {
  const Eigen::VectorXd qa = graph_.configuration(graph_.edgeSource(edge));
  const Eigen::VectorXd qb = graph_.configuration(graph_.edgeTarget(edge));
  thread_local std::vector<PoseId> near;
  // Modes labelled from the same first pose share one pass (usually all of them).
  std::vector<std::size_t> group;
  std::vector<roadmap::LabelMode> groupModes;
  std::vector<std::vector<PoseId>> found;
  std::vector<geometry::Aabb> regions;
  std::vector<char> done(work.size(), 0);
  // Whether the edge is blocked, in every mode not known yet at once.
  std::vector<roadmap::LabelMode> unknown;
  std::vector<char> blocked;
  for (const ModeWork& w : work)
    if (w.covered < 0) unknown.push_back(w.mode);
  blockedModes(edge, unknown, blocked);
  for (std::size_t i = 0, u = 0; i < work.size(); ++i)
    if (work[i].covered < 0) work[i].blocked = blocked[u++];
  for (std::size_t i = 0; i < work.size(); ++i) {
    ModeWork& w = work[i];
    const PoseId first = std::max<PoseId>(w.covered, 0);
    if (w.blocked || first >= endPose) done[i] = 1;
    if (!done[i] && !w.swept.empty()) {  // poses added since: only those the motion may reach
      index(first)->query(w.swept, first, endPose, near);
      if (near.empty()) done[i] = 1;
    }
  }
  for (std::size_t i = 0; i < work.size(); ++i) {
    if (done[i]) continue;
    const PoseId first = std::max<PoseId>(work[i].covered, 0);
    group.clear();
    groupModes.clear();
    for (std::size_t j = i; j < work.size(); ++j)
      if (!done[j] && std::max<PoseId>(work[j].covered, 0) == first) {
        group.push_back(j);
        groupModes.push_back(work[j].mode);
        done[j] = 1;
      }
    motionLabels(qa, qb, groupModes, first, endPose, found, &regions);
    for (std::size_t g = 0; g < group.size(); ++g) {
      ModeWork& w = work[group[g]];
      w.poses.insert(w.poses.end(), found[g].begin(), found[g].end());
      w.swept = regions[g];
    }
  }
}

std::vector<ArmLabels::ModeWork> ArmLabels::pendingModes(
    EdgeId edge, const std::vector<roadmap::LabelMode>& modes, PoseId endPose) {
  std::vector<ModeWork> work;
  for (const roadmap::LabelMode& mode : modes) {
    PoseId covered;
    const roadmap::EdgeLabels labels = cached(edge, mode, covered);
    if (covered >= 0 && (labels.blocked || covered >= endPose)) continue;
    work.push_back(ModeWork{mode, covered, covered >= 0 && labels.blocked,
                            std::vector<PoseId>(labels.poses.begin(), labels.poses.end()),
                            sweptRegion(edge, mode)});
  }
  return work;
}

void ArmLabels::store(EdgeId edge, const std::vector<ModeWork>& work, PoseId endPose) {
  for (const ModeWork& w : work) {
    preload(edge, w.mode, w.blocked, w.poses, endPose);
    sweptRegion(edge, w.mode) = w.swept;
  }
}

void ArmLabels::computeLabels(EdgeId edge, const roadmap::LabelMode& mode, PoseId firstPose,
                              PoseId endPose, std::vector<PoseId>& labels) {
  // The requested mode, and with it every other used mode of the edge not labelled yet: one
  // pass computes them all for little more than the arm's labels alone.
  std::vector<ModeWork> work{ModeWork{mode, firstPose, false, {}, sweptRegion(edge, mode)}};
  for (ModeWork& other : pendingModes(edge, usedModes(), endPose))
    if (other.mode != mode) work.push_back(std::move(other));
  labelEdge(edge, work, endPose);
  labels.insert(labels.end(), work[0].poses.begin(), work[0].poses.end());
  sweptRegion(edge, mode) = work[0].swept;
  work.erase(work.begin());
  store(edge, work, endPose);
}

void ArmLabels::beforeComputing(const Termination& termination) {
  if (lazyLimit_ == 0 || labelsComputed() < lazyLimit_) return;
  lazyLimit_ = 0;
  precompute(true, lazyThreads_, lazyLog_, 0, termination);
}

std::size_t ArmLabels::precompute(bool transfer, int threads, const ProgressLog& log,
                                  std::size_t computeFrom, const Termination& termination) {
  const auto poses = static_cast<PoseId>(pool_.size());
  index(0);  // built here, so the threads do not wait on its lock while one of them builds it
  const std::vector<roadmap::LabelMode> todo =
      transfer ? usedModes() : std::vector<roadmap::LabelMode>{roadmap::LabelMode::transit()};
  const auto edges = static_cast<EdgeId>(graph_.edgeCount());
  const auto started = std::chrono::steady_clock::now();
  std::size_t done = 0;
  // In chunks, to report progress on the long runs.
  constexpr EdgeId kChunk = 4096;
  std::vector<std::vector<ModeWork>> work;
  for (EdgeId begin = 0; begin < edges && !termination.shouldStop(); begin += kChunk) {
    const EdgeId end = std::min<EdgeId>(edges, begin + kChunk);
    work.clear();
    for (EdgeId e = begin; e < end; ++e) {
      work.push_back(pendingModes(e, todo, poses));
      if (static_cast<std::size_t>(e) < computeFrom) {
        std::vector<ModeWork>& pending = work.back();
        pending.erase(std::remove_if(pending.begin(), pending.end(),
                                     [](const ModeWork& w) { return w.covered < 0; }),
                      pending.end());
      }
    }
    parallelFor(work.size(), threads,
                [&](std::size_t i) { labelEdge(begin + static_cast<EdgeId>(i), work[i], poses); });
    for (std::size_t i = 0; i < work.size(); ++i) {
      store(begin + static_cast<EdgeId>(i), work[i], poses);
      done += work[i].size();
    }
    if (log)
      log("labels: " + std::to_string(end) + " of " + std::to_string(edges) + " edges in " +
          std::to_string(todo.size()) + " modes (" +
          std::to_string(
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()) +
          " s)");
  }
  return done;
}

std::vector<LabelRecord> ArmLabels::records(std::size_t edgeBegin, std::size_t edgeEnd,
                                            PoseId poseBegin, PoseId poseEnd) const {
  std::vector<LabelRecord> out;
  const auto end = static_cast<EdgeId>(std::min(edgeEnd, graph_.edgeCount()));
  for (const roadmap::LabelMode& mode : modes())
    for (auto e = static_cast<EdgeId>(edgeBegin); e < end; ++e) {
      PoseId covered;
      const roadmap::EdgeLabels labels = cached(e, mode, covered);
      if (covered < 0 || (covered < poseEnd && !labels.blocked)) continue;
      LabelRecord r;
      r.edge = e;
      r.mode = mode;
      r.blocked = labels.blocked;
      // The labels are ascending: the poses in [poseBegin, poseEnd) are one run of them.
      const PoseId* from = std::lower_bound(labels.poses.begin(), labels.poses.end(), poseBegin);
      r.poses.assign(from, std::lower_bound(from, labels.poses.end(), poseEnd));
      const std::size_t m = modeSlot(mode);
      if (m < swept_.size() && static_cast<std::size_t>(e) < swept_[m].size())
        r.swept = swept_[m][static_cast<std::size_t>(e)];
      out.push_back(std::move(r));
    }
  return out;
}

bool ArmLabels::covers(const roadmap::LabelMode& mode, std::size_t edgeEnd, PoseId poses) const {
  for (EdgeId e = 0; static_cast<std::size_t>(e) < edgeEnd; ++e) {
    PoseId covered;
    const roadmap::EdgeLabels labels = cached(e, mode, covered);
    if (covered < 0 || (covered < poses && !labels.blocked)) return false;
  }
  return true;
}

void ArmLabels::load(const std::vector<LabelRecord>& records, PoseId covered, bool missingOnly) {
  for (const LabelRecord& r : records) {
    PoseId have = -1;
    if (missingOnly) cached(r.edge, r.mode, have);
    if (have >= 0) continue;
    preload(r.edge, r.mode, r.blocked, r.poses, covered);
    sweptRegion(r.edge, r.mode) = r.swept;
  }
}

}  // namespace rearrange::arm
