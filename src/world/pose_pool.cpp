#include "rearrange/world/pose_pool.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "rearrange/core/error.hpp"
#include "rearrange/core/rng.hpp"
#include "text.hpp"

namespace rearrange::world {

namespace {

/// Angle difference wrapped to [-π, π].
double angleDifference(double a, double b) { return std::remainder(a - b, 2.0 * EIGEN_PI); }

std::string describePlacement(const Scene& scene, TypeId type, const Eigen::Isometry3d& X_WO) {
  return "a '" + scene.types[static_cast<std::size_t>(type)].name + "' at " +
         formatPosition(X_WO.translation());
}

/// The grid cell of coordinate `v`. Clamped to ±1e15 cells, so that an absurdly small cell (a
/// scene's object radius of 1e-300 m) or a non-finite coordinate cannot overflow the integer;
/// the clamped positions share the end cells, which only makes those cells' lists longer.
std::int64_t cellIndex(double v, double cellSize) {
  constexpr double kMaxCell = 1e15;
  const double cell = std::floor(v / cellSize);
  if (!(std::abs(cell) <= kMaxCell))
    return static_cast<std::int64_t>(cell < 0.0 ? -kMaxCell : kMaxCell);
  return static_cast<std::int64_t>(cell);
}

}  // namespace

PosePool::PosePool(std::shared_ptr<const Scene> scene) : scene_(std::move(scene)) {
  if (!scene_ || scene_->types.empty())
    throw Error(ErrorKind::InvalidArgument, "scene", "a pose pool needs a scene with object types");
  double maxRadius = 0.0;
  for (const ObjectType& t : scene_->types) maxRadius = std::max(maxRadius, t.radius);
  if (!(maxRadius > 0.0) || !std::isfinite(maxRadius))
    throw Error(ErrorKind::InvalidArgument, "scene", "object types need positive radii");
  // Two overlapping objects are less than 2 * maxRadius apart: neighbouring cells hold them.
  cellSize_ = 2.0 * maxRadius;
  byType_.resize(scene_->types.size());
}

PosePool::CellKey PosePool::cellKey(const Eigen::Vector2d& xy, int dx, int dy) const {
  const auto ix = static_cast<std::uint64_t>(cellIndex(xy.x(), cellSize_) + dx);
  const auto iy = static_cast<std::uint64_t>(cellIndex(xy.y(), cellSize_) + dy);
  return (ix << 32) ^ (iy & 0xffffffffu);
}

template <typename Visit>
void PosePool::forEachNear(const Eigen::Vector2d& xy, Visit visit) const {
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy) {
      const auto it = cells_.find(cellKey(xy, dx, dy));
      if (it == cells_.end()) continue;
      for (PoseId id : it->second) visit(id);
    }
}

PosePool PosePool::generate(std::shared_ptr<const Scene> scene, const ReachableFn& reachable,
                            unsigned threads) {
  PosePool pool(std::move(scene));
  const Scene& s = *pool.scene_;
  const PosePoolParams& params = s.posePool;
  if (!(params.gridSpacing > 0.0) || !std::isfinite(params.gridSpacing) || params.randomSamples < 0)
    throw Error(ErrorKind::InvalidArgument, "pose_pool",
                "the grid spacing must be positive and the random sample count not negative");

  // Per region and type: the extent of footprint centres, and the grid counts along x and y.
  struct Layout {
    Eigen::Vector2d usable;
    std::int64_t nx = 0, ny = 0;
  };
  std::vector<Layout> layouts;
  double candidateCount = 0.0;
  for (const SupportRegion& region : s.regions)
    for (const ObjectType& type : s.types) {
      Layout l;
      l.usable = region.size.array() - 2.0 * (region.margin + type.radius);
      if ((l.usable.array() >= 0.0).all()) {
        const Eigen::Vector2d n = (l.usable / params.gridSpacing).array().floor() + 1.0;
        candidateCount += n.x() * n.y() + params.randomSamples;
        if (candidateCount > static_cast<double>(kMaxCandidates))
          throw Error(ErrorKind::InvalidArgument, s.source.empty() ? "pose_pool" : s.source,
                      std::string(s.source.empty() ? "" : "pose_pool: ") + "a grid spacing of " +
                          std::to_string(params.gridSpacing) + " m and " +
                          std::to_string(params.randomSamples) +
                          " random samples per region and type would make more than " +
                          std::to_string(kMaxCandidates) +
                          " candidate poses; increase the spacing or draw fewer");
        l.nx = static_cast<std::int64_t>(n.x());
        l.ny = static_cast<std::int64_t>(n.y());
      }
      layouts.push_back(l);
    }

  // Candidates in a fixed order: regions, then types, then the grid, then the random draws.
  struct Candidate {
    TypeId type;
    Eigen::Isometry3d X_WO;
    int region;
  };
  std::vector<Candidate> candidates;
  Rng master(params.seed);
  std::size_t layout = 0;
  for (std::size_t r = 0; r < s.regions.size(); ++r) {
    const SupportRegion& region = s.regions[r];
    for (std::size_t t = 0; t < s.types.size(); ++t) {
      const Layout& l = layouts[layout++];
      // One stream per (region, type), drawn even when unused, so streams do not shift.
      Rng rng(master.fork());
      if (l.nx == 0) continue;
      const auto add = [&](const Eigen::Vector2d& xy_R, double yaw) {
        const Eigen::Vector2d xy_W = region.toWorld(xy_R);
        candidates.push_back(Candidate{static_cast<TypeId>(t),
                                       makePlacement(xy_W.x(), xy_W.y(), region.z, yaw),
                                       static_cast<int>(r)});
      };
      const Eigen::Vector2d first =
          -0.5 * Eigen::Vector2d((l.nx - 1) * params.gridSpacing, (l.ny - 1) * params.gridSpacing);
      for (std::int64_t ix = 0; ix < l.nx; ++ix)
        for (std::int64_t iy = 0; iy < l.ny; ++iy)
          add(first + params.gridSpacing * Eigen::Vector2d(ix, iy), region.yaw);
      for (int k = 0; k < params.randomSamples; ++k) {
        const double x = rng.uniform(-0.5 * l.usable.x(), 0.5 * l.usable.x());
        const double y = rng.uniform(-0.5 * l.usable.y(), 0.5 * l.usable.y());
        add(Eigen::Vector2d(x, y), region.yaw);
      }
    }
  }

  // The static-obstacle and reachability tests, spread over the threads; the results do not
  // depend on the order in which they are computed.
  std::vector<char> keep(candidates.size(), 0);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex errorMutex;
  const auto work = [&] {
    try {
      for (std::size_t i; !failed && (i = next.fetch_add(1)) < candidates.size();) {
        const Candidate& c = candidates[i];
        keep[i] = s.obstacleHit(c.type, c.X_WO) < 0 && (!reachable || reachable(c.type, c.X_WO));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> helpers;
  for (unsigned k = 1; k < std::max(1u, threads); ++k) helpers.emplace_back(work);
  work();
  for (std::thread& h : helpers) h.join();
  if (error) std::rethrow_exception(error);

  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Candidate& c = candidates[i];
    if (keep[i] && pool.findPose(c.type, c.X_WO) == kInvalidId)
      pool.append(c.type, c.X_WO, c.region);
  }
  return pool;
}

PoseId PosePool::findPose(TypeId type, const Eigen::Isometry3d& X_WO) const {
  const Eigen::Vector3d p = X_WO.translation();
  const double yaw = placementYaw(X_WO);
  PoseId best = kInvalidId;
  forEachNear(p.head<2>(), [&](PoseId id) {
    const PoseEntry& e = entries_[static_cast<std::size_t>(id)];
    if (e.type == type && (e.X_WO.translation() - p).norm() <= kPositionMatchTolerance &&
        std::abs(angleDifference(placementYaw(e.X_WO), yaw)) <= kYawMatchTolerance &&
        (best == kInvalidId || id < best))
      best = id;
  });
  return best;
}

PoseId PosePool::addPose(TypeId type, const Eigen::Isometry3d& X_WO) {
  if (type < 0 || static_cast<std::size_t>(type) >= scene_->types.size())
    throw Error(ErrorKind::InvalidArgument, "pose",
                "object type id " + std::to_string(type) + " is out of range");
  const Eigen::Matrix3d& R = X_WO.linear();
  if (!X_WO.matrix().allFinite() || std::abs(R(2, 2) - 1.0) > 1e-9 || !R.isUnitary(1e-9) ||
      R.determinant() < 0.0)
    throw Error(ErrorKind::InvalidArgument, "pose",
                describePlacement(*scene_, type, X_WO) +
                    " is not a placement (finite, rotated about the vertical only)");
  const Eigen::Vector3d p = X_WO.translation();
  const Eigen::Isometry3d placement = makePlacement(p.x(), p.y(), p.z(), placementYaw(X_WO));
  if (const PoseId existing = findPose(type, placement); existing != kInvalidId) return existing;
  const int region = scene_->supportRegionOf(type, placement);
  if (region < 0)
    throw Error(ErrorKind::OffSurface, "pose",
                describePlacement(*scene_, type, placement) + " rests on no support region");
  if (const int hit = scene_->obstacleHit(type, placement); hit >= 0)
    throw Error(ErrorKind::Overlap, "pose",
                describePlacement(*scene_, type, placement) + " touches static obstacle '" +
                    scene_->obstacles[static_cast<std::size_t>(hit)].name + "'");
  return append(type, placement, region);
}

PoseId PosePool::append(TypeId type, const Eigen::Isometry3d& X_WO, int region) {
  const auto id = static_cast<PoseId>(entries_.size());
  entries_.push_back(PoseEntry{type, X_WO, region, scene_->objectAabb(type, X_WO)});
  overlaps_.emplace_back();
  std::vector<PoseId>& mine = overlaps_.back();
  const Eigen::Vector3d p = X_WO.translation();
  forEachNear(p.head<2>(), [&](PoseId other) {
    const PoseEntry& e = entries_[static_cast<std::size_t>(other)];
    if (!scene_->objectsOverlap(type, X_WO, e.type, e.X_WO)) return;
    mine.push_back(other);
    overlaps_[static_cast<std::size_t>(other)].push_back(id);  // id is the largest: stays sorted
  });
  std::sort(mine.begin(), mine.end());
  cells_[cellKey(p.head<2>(), 0, 0)].push_back(id);
  byType_[static_cast<std::size_t>(type)].push_back(id);
  return id;
}

const PoseEntry& PosePool::entry(PoseId id) const {
  if (id < 0 || static_cast<std::size_t>(id) >= entries_.size())
    throw Error(ErrorKind::InvalidArgument, "pose",
                "pose id " + std::to_string(id) + " is out of range (the pool has " +
                    std::to_string(entries_.size()) + " poses)");
  return entries_[static_cast<std::size_t>(id)];
}

const std::vector<PoseId>& PosePool::posesOfType(TypeId type) const {
  if (type < 0 || static_cast<std::size_t>(type) >= byType_.size())
    throw Error(ErrorKind::InvalidArgument, "type",
                "object type id " + std::to_string(type) + " is out of range");
  return byType_[static_cast<std::size_t>(type)];
}

const std::vector<PoseId>& PosePool::overlapping(PoseId id) const {
  entry(id);
  return overlaps_[static_cast<std::size_t>(id)];
}

bool PosePool::overlap(PoseId a, PoseId b) const {
  const std::vector<PoseId>& la = overlapping(a);
  const std::vector<PoseId>& lb = overlapping(b);
  if (a == b) return true;
  return la.size() <= lb.size() ? std::binary_search(la.begin(), la.end(), b)
                                : std::binary_search(lb.begin(), lb.end(), a);
}

}  // namespace rearrange::world
