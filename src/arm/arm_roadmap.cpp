#include "rearrange/arm/arm_roadmap.hpp"

#include <ompl/datastructures/NearestNeighborsGNAT.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "parallel.hpp"
#include "rearrange/collision/collision_free_ik.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/fnv_hash.hpp"
#include "rearrange/core/rng.hpp"

namespace rearrange::arm {

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void say(const ProgressLog& log, const std::string& line) {
  if (log) log(line);
}

void checkOptions(const ArmRoadmapOptions& o) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw Error(ErrorKind::InvalidArgument, "options", what);
  };
  require(o.vertices >= 1,
          "the roadmap needs at least one vertex, got " + std::to_string(o.vertices));
  require(o.neighbors >= 1 && o.neighbors <= kMaxNeighbors,
          "neighbors must be in [1, " + std::to_string(kMaxNeighbors) + "], got " +
              std::to_string(o.neighbors));
  require(o.ikAttempts >= 1, "ikAttempts must be >= 1, got " + std::to_string(o.ikAttempts));
  require(o.graspBias >= 0.0 && o.graspBias <= 1.0, "graspBias must be in [0, 1]");
  require(o.approachLift >= 0.0 && std::isfinite(o.approachLift), "approachLift must be >= 0");
  require(o.biasSigma > 0.0 && std::isfinite(o.biasSigma), "biasSigma must be > 0");
  require(o.retreatSteps >= 0, "retreatSteps must be >= 0");
  require(o.retreatStep > 0.0 && std::isfinite(o.retreatStep) && o.retreatLift >= 0.0 &&
              std::isfinite(o.retreatLift),
          "retreatStep must be > 0 and retreatLift >= 0");
}

/// True iff the approach qPre -> qGrasp is a valid motion, clear of the object at X_WO at every
/// checked state, and valid holding the object in `grasp` against the exact obstacles at
/// kApproachRefinement times as many states (the object slides off its support there).
bool approachClear(const arm::ArmWorld& armWorld, const Eigen::VectorXd& qPre,
                   const Eigen::VectorXd& qGrasp, TypeId type, GraspId grasp,
                   const Eigen::Isometry3d& X_WO) {
  if (!armWorld.motionValid(qPre, qGrasp)) return false;
  const collision::PreparedShape& object = armWorld.restingShape(type);
  const Eigen::Isometry3d X_WS = armWorld.restingShapePose(type, X_WO);
  const collision::HeldObject& held = armWorld.heldObject(type, grasp);
  const int n = armWorld.motionSteps(qPre, qGrasp);
  for (int k = 0; k <= n; ++k)
    if (armWorld.planningChecker().collidesWithObject(
            qPre + (qGrasp - qPre) * (static_cast<double>(k) / n), object, X_WS))
      return false;
  const int fine = kApproachRefinement * n;
  for (int k = 0; k <= fine; ++k)
    if (armWorld.exactChecker().collidesWithObstacles(
            qPre + (qGrasp - qPre) * (static_cast<double>(k) / fine), &held))
      return false;
  return true;
}

/// Adds the pairs of `pairs` whose motion is valid (checked on `threads` threads) as edges, in
/// increasing (smaller id, larger id) order, so the edge ids do not depend on the threads.
void connect(roadmap::LabeledGraph& graph, const arm::ArmWorld& armWorld,
             std::vector<std::pair<VertexId, VertexId>> pairs, int threads) {
  for (auto& p : pairs)
    if (p.first > p.second) std::swap(p.first, p.second);
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<char> valid(pairs.size(), 0);
  parallelFor(pairs.size(), threads, [&](std::size_t i) {
    const Eigen::VectorXd a = graph.configuration(pairs[i].first);
    const Eigen::VectorXd b = graph.configuration(pairs[i].second);
    valid[i] = armWorld.motionValid(a, b);
  });
  for (std::size_t i = 0; i < pairs.size(); ++i)
    if (valid[i]) graph.addEdge(pairs[i].first, pairs[i].second);
}

bool joinable(roadmap::VertexKind kind) { return kind != roadmap::VertexKind::Grasp; }

/// Appends to `pairs` the pre-grasp of each grasp of `pose` paired with the pre-grasps of the
/// same grasp at the `k` poses of its type nearest to it in the plane: sliding an object between
/// neighbouring places without changing the grasp.
void sameGraspPairs(const roadmap::LabeledGraph& graph, const world::PosePool& pool, PoseId pose,
                    int k, std::vector<std::pair<VertexId, VertexId>>& pairs) {
  const Eigen::Vector2d at = pool.X_WO(pose).translation().head<2>();
  for (const roadmap::GraspVertices& g : graph.graspsAt(pose)) {
    std::vector<std::pair<double, VertexId>> near;
    for (PoseId other : pool.posesOfType(pool.type(pose))) {
      if (other == pose) continue;
      for (const roadmap::GraspVertices& h : graph.graspsAt(other))
        if (h.grasp == g.grasp)
          near.emplace_back((pool.X_WO(other).translation().head<2>() - at).norm(), h.preGrasp);
    }
    const std::size_t n = std::min(near.size(), static_cast<std::size_t>(k));
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(n), near.end());
    for (std::size_t i = 0; i < n; ++i) pairs.emplace_back(g.preGrasp, near[i].second);
  }
}

/// The retreat vertices behind the pre-grasp of `config` (pose `id` of `type` at X_WO): up to
/// options.retreatSteps configurations, each retreatStep further back along the approach axis and
/// retreatLift higher than the previous one, on its IK branch and joined to it by a valid motion.
std::vector<Eigen::VectorXd> retreatChain(const arm::ArmWorld& armWorld,
                                          const ArmRoadmapOptions& options, PoseId id, TypeId type,
                                          const Eigen::Isometry3d& X_WO,
                                          const GraspConfiguration& config) {
  const world::Grasp& grasp = armWorld.graspSet(type).grasp(config.grasp);
  Rng ikRng(Fnv1a()
                .u64(options.seed)
                .str("retreat")
                .u64(static_cast<std::uint64_t>(id))
                .u64(static_cast<std::uint64_t>(config.grasp))
                .value());
  robot::IkOptions ik;
  ik.maxAttempts = 1;  // the seed only: the chain stays on the pre-grasp's IK branch
  std::vector<Eigen::VectorXd> chain;
  Eigen::VectorXd previous = config.preGrasp;
  for (int k = 1; k <= options.retreatSteps; ++k) {
    const Eigen::Isometry3d X_WT =
        Eigen::Translation3d(0.0, 0.0, options.approachLift + k * options.retreatLift) * X_WO *
        grasp.X_OP * Eigen::Translation3d(0.0, 0.0, -k * options.retreatStep);
    const auto near = [&](const robot::GroupConfiguration& q) {
      return (q - previous).norm() <= kMaxApproachJump;
    };
    const std::vector<robot::GroupConfiguration> q = collision::collisionFreeIk(
        armWorld.planningChecker(), X_WT, ikRng, ik, {previous}, nullptr, near);
    if (q.empty() || !armWorld.motionValid(previous, q.front())) break;
    chain.push_back(q.front());
    previous = q.front();
  }
  return chain;
}

/// Appends to `pairs` vertex v paired with its k nearest roadmap, home and pre-grasp vertices
/// (brute force; for the few vertices added with a pose).
void nearestPairs(const roadmap::LabeledGraph& graph, VertexId v, int k,
                  std::vector<std::pair<VertexId, VertexId>>& pairs) {
  std::vector<std::pair<double, VertexId>> near;
  for (VertexId u = 0; u < static_cast<VertexId>(graph.vertexCount()); ++u)
    if (u != v && joinable(graph.kind(u))) near.emplace_back(graph.distance(u, v), u);
  const std::size_t n = std::min(near.size(), static_cast<std::size_t>(k));
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(n), near.end());
  for (std::size_t i = 0; i < n; ++i) pairs.emplace_back(v, near[i].second);
}

}  // namespace

namespace {

/// The index of the configuration among `solutions` (not empty) nearest `to`, of those at least
/// kGraspLimitMargin inside every joint limit if any is: a solution against a limit leaves no
/// room for the retreat behind it or for a blended corner.
std::size_t preferredSolution(const robot::PlanningGroup& group,
                              const std::vector<robot::GroupConfiguration>& solutions,
                              const Eigen::VectorXd& to) {
  const auto inside = [&](const Eigen::VectorXd& q) {
    return ((q - group.lower()).array() >= kGraspLimitMargin).all() &&
           ((group.upper() - q).array() >= kGraspLimitMargin).all();
  };
  std::size_t best = 0;
  for (std::size_t i = 1; i < solutions.size(); ++i) {
    const bool in = inside(solutions[i]), bestIn = inside(solutions[best]);
    if (in != bestIn ? in
                     : (solutions[i] - to).squaredNorm() < (solutions[best] - to).squaredNorm())
      best = i;
  }
  return best;
}

void checkRegion(const world::Scene& scene, int region) {
  if (region < 0 || static_cast<std::size_t>(region) >= scene.regions.size())
    throw Error(ErrorKind::InvalidArgument, "region",
                "support region " + std::to_string(region) + " out of range");
}

}  // namespace

GraspSeeds GraspSeeds::solve(const arm::ArmWorld& armWorld, TypeId type, int region,
                             const ArmRoadmapOptions& options) {
  const world::Scene& scene = armWorld.scene();
  checkRegion(scene, region);
  const world::SupportRegion& r = scene.regions[static_cast<std::size_t>(region)];
  const world::GraspSet& set = armWorld.graspSet(type);
  const std::vector<GraspId> allowed = set.allowedOn(r);
  // Cell centres of the grid over the region, from the centre outwards.
  GraspSeeds out;
  const auto cells = [](double size) {
    return std::max(1, static_cast<int>(std::round(size / kGraspSeedSpacing)));
  };
  const int nx = cells(r.size.x()), ny = cells(r.size.y());
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      out.points.push_back(
          r.toWorld({((i + 0.5) / nx - 0.5) * r.size.x(), ((j + 0.5) / ny - 0.5) * r.size.y()}));
  std::stable_sort(out.points.begin(), out.points.end(), [&](const auto& a, const auto& b) {
    return (a - r.center).squaredNorm() < (b - r.center).squaredNorm();
  });
  robot::IkOptions ik;
  ik.maxAttempts = options.ikAttempts;
  ik.maxSolutions = kGraspIkSolutions;
  out.q.resize(out.points.size());
  for (std::size_t p = 0; p < out.points.size(); ++p) {
    out.q[p].resize(set.size());
    const Eigen::Isometry3d X_WO =
        world::makePlacement(out.points[p].x(), out.points[p].y(), r.z, r.yaw);
    for (GraspId g : allowed) {
      std::vector<robot::GroupConfiguration> starts;
      if (Eigen::VectorXd near = out.nearest(out.points[p], g); near.size()) starts.push_back(near);
      starts.push_back(armWorld.home());
      Rng rng(Fnv1a()
                  .u64(options.seed)
                  .u64(static_cast<std::uint64_t>(type))
                  .u64(static_cast<std::uint64_t>(region))
                  .u64(p)
                  .u64(static_cast<std::uint64_t>(g))
                  .value());
      const std::vector<robot::GroupConfiguration> q = collision::collisionFreeIk(
          armWorld.planningChecker(), X_WO * set.grasp(g).X_OG, rng, ik, starts);
      if (q.empty()) continue;
      out.q[p][static_cast<std::size_t>(g)] =
          q[preferredSolution(armWorld.group(), q, starts.front())];
    }
  }
  return out;
}

const GraspSeeds& ArmRoadmap::graspSeeds(const arm::ArmWorld& armWorld, TypeId type, int region,
                                         const ArmRoadmapOptions& options) {
  const auto key = std::pair{type, region};
  auto found = seeds.find(key);
  if (found == seeds.end())
    found = seeds.emplace(key, GraspSeeds::solve(armWorld, type, region, options)).first;
  return found->second;
}

Eigen::VectorXd GraspSeeds::nearest(const Eigen::Vector2d& xy, GraspId g) const {
  const Eigen::VectorXd* best = nullptr;
  double distance = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < points.size(); ++p) {
    if (static_cast<std::size_t>(g) >= q[p].size() || !q[p][static_cast<std::size_t>(g)].size())
      continue;
    const double d = (points[p] - xy).squaredNorm();
    if (d < distance) distance = d, best = &q[p][static_cast<std::size_t>(g)];
  }
  return best ? *best : Eigen::VectorXd();
}

std::vector<GraspConfiguration> solveGraspConfigurations(const arm::ArmWorld& armWorld, TypeId type,
                                                         const Eigen::Isometry3d& X_WO, int region,
                                                         const ArmRoadmapOptions& options,
                                                         const GraspSeeds& seeds) {
  const world::Scene& scene = armWorld.scene();
  checkRegion(scene, region);
  const world::GraspSet& set = armWorld.graspSet(type);
  const collision::CollisionChecker& checker = armWorld.planningChecker();
  const collision::PreparedShape& own = armWorld.restingShape(type);
  const Eigen::Isometry3d X_WS = armWorld.restingShapePose(type, X_WO);
  const Eigen::Vector3d p = X_WO.translation();

  robot::IkOptions graspIk;
  graspIk.maxAttempts = options.ikAttempts;
  graspIk.maxSolutions = kGraspIkSolutions;
  robot::IkOptions preIk;
  preIk.maxAttempts = 1;  // the seed only: a start elsewhere would not be on the grasp's branch

  std::vector<GraspConfiguration> out;
  for (GraspId g : set.allowedOn(scene.regions[static_cast<std::size_t>(region)])) {
    const world::Grasp& grasp = set.grasp(g);
    Rng rng(Fnv1a()
                .u64(options.seed)
                .u64(static_cast<std::uint64_t>(type))
                .f64(p.x())
                .f64(p.y())
                .f64(p.z())
                .f64(world::placementYaw(X_WO))
                .u64(static_cast<std::uint64_t>(g))
                .value());
    // A grasp configuration is accepted only with its pre-grasp and approach, so that the IK
    // search goes on past grasp solutions whose pre-grasp fails (another IK branch).
    const Eigen::Isometry3d X_WP =
        Eigen::Translation3d(0.0, 0.0, options.approachLift) * X_WO * grasp.X_OP;
    std::vector<Eigen::VectorXd> preGrasps;  // of each solution accepted, in order
    const auto withApproach = [&](const robot::GroupConfiguration& q) {
      if (checker.collidesWithObject(q, own, X_WS)) return false;
      const auto sameBranch = [&](const robot::GroupConfiguration& qp) {
        return (qp - q).norm() <= kMaxApproachJump;
      };
      const std::vector<robot::GroupConfiguration> pre =
          collision::collisionFreeIk(checker, X_WP, rng, preIk, {q}, nullptr, sameBranch);
      if (pre.empty() || !approachClear(armWorld, pre.front(), q, type, g, X_WO)) return false;
      preGrasps.push_back(pre.front());
      return true;
    };
    std::vector<robot::GroupConfiguration> starts{armWorld.home()};
    if (Eigen::VectorXd near = seeds.nearest(p.head<2>(), g); near.size())
      starts.insert(starts.begin(), near);
    const std::vector<robot::GroupConfiguration> grasps = collision::collisionFreeIk(
        checker, X_WO * grasp.X_OG, rng, graspIk, starts, nullptr, withApproach);
    if (grasps.empty()) continue;
    const std::size_t nearest = preferredSolution(armWorld.group(), grasps, starts.front());
    out.push_back(GraspConfiguration{g, grasps[nearest], preGrasps[nearest]});
  }
  return out;
}

namespace {

/// Refuses a pool whose candidates ask for more than kMaxGraspSolves grasp IK solves, before
/// any is made.
void checkGraspSolves(const world::Scene& scene, const world::PosePool& candidates) {
  std::size_t solves = 0;
  for (PoseId id = 0; id < static_cast<PoseId>(candidates.size()); ++id) {
    const world::GraspParams& g = scene.types[static_cast<std::size_t>(candidates.type(id))].grasps;
    solves += static_cast<std::size_t>(std::max(0, g.sideCount) + std::max(0, g.topCount));
  }
  if (solves > kMaxGraspSolves)
    throw Error(ErrorKind::InvalidArgument, scene.source.empty() ? "pose_pool" : scene.source,
                std::string(scene.source.empty() ? "" : "pose_pool: ") + "its " +
                    std::to_string(candidates.size()) +
                    " candidate poses with the grasps of their types make " +
                    std::to_string(solves) + " grasp IK solves, more than the " +
                    std::to_string(kMaxGraspSolves) +
                    " a scene may ask for; increase grid_spacing, draw fewer random_samples or "
                    "give the object types fewer grasps");
}

}  // namespace

std::unique_ptr<ArmRoadmap> buildArmPosePool(const arm::ArmWorld& armWorld,
                                             const ArmRoadmapOptions& options,
                                             const ProgressLog& log) {
  checkOptions(options);
  const auto start = std::chrono::steady_clock::now();
  auto roadmap = std::make_unique<ArmRoadmap>(armWorld.scenePtr(), armWorld.group().dof());

  // Pose pool: the candidates first, their grasp IK on every thread, then the pool keeping the
  // reachable ones (generate() visits candidates in the same order both times).
  const world::PosePool candidates = world::PosePool::generate(armWorld.scenePtr());
  checkGraspSolves(armWorld.scene(), candidates);
  say(log,
      "pose pool: solving grasp IK for " + std::to_string(candidates.size()) + " candidate poses");
  // The references of every (type, region), each solved once.
  const world::Scene& scene = armWorld.scene();
  const std::size_t regions = scene.regions.size();
  std::vector<GraspSeeds> seeds(scene.types.size() * regions);
  parallelFor(seeds.size(), options.threads, [&](std::size_t i) {
    seeds[i] = GraspSeeds::solve(armWorld, static_cast<TypeId>(i / regions),
                                 static_cast<int>(i % regions), options);
  });
  std::vector<std::vector<GraspConfiguration>> solved(candidates.size());
  parallelFor(candidates.size(), options.threads, [&](std::size_t i) {
    const auto id = static_cast<PoseId>(i);
    solved[i] = solveGraspConfigurations(
        armWorld, candidates.type(id), candidates.X_WO(id), candidates.region(id), options,
        seeds[static_cast<std::size_t>(candidates.type(id)) * regions +
              static_cast<std::size_t>(candidates.region(id))]);
  });
  for (std::size_t i = 0; i < seeds.size(); ++i)
    roadmap->seeds.emplace(
        std::pair{static_cast<TypeId>(i / regions), static_cast<int>(i % regions)},
        std::move(seeds[i]));
  roadmap->pool = world::PosePool::generate(
      armWorld.scenePtr(), [&](TypeId type, const Eigen::Isometry3d& X_WO) {
        const PoseId id = candidates.findPose(type, X_WO);
        return id != kInvalidId && !solved[static_cast<std::size_t>(id)].empty();
      });
  const world::PosePool& pool = roadmap->pool;
  std::size_t graspCount = 0;
  for (PoseId id = 0; id < static_cast<PoseId>(pool.size()); ++id) {
    roadmap->grasps.push_back(
        solved[static_cast<std::size_t>(candidates.findPose(pool.type(id), pool.X_WO(id)))]);
    graspCount += roadmap->grasps.back().size();
  }
  roadmap->stats.candidatePoses = candidates.size();
  roadmap->stats.poolSeconds = secondsSince(start);
  say(log, "pose pool: " + std::to_string(pool.size()) + " reachable poses of " +
               std::to_string(candidates.size()) + ", " + std::to_string(graspCount) +
               " grasp configurations (" + std::to_string(roadmap->stats.poolSeconds) + " s)");
  return roadmap;
}

std::unique_ptr<ArmRoadmap> buildArmRoadmap(const arm::ArmWorld& armWorld,
                                            const ArmRoadmapOptions& options,
                                            const ProgressLog& log) {
  std::unique_ptr<ArmRoadmap> roadmap = buildArmPosePool(armWorld, options, log);
  const robot::PlanningGroup& group = armWorld.group();
  const world::PosePool& pool = roadmap->pool;

  // Samples: uniform, or around a pre-grasp configuration; validity checked in parallel batches
  // drawn serially, so the accepted sequence depends only on the seed.
  const auto roadmapStart = std::chrono::steady_clock::now();
  std::vector<const GraspConfiguration*> biasTargets;
  for (const auto& perPose : roadmap->grasps)
    for (const GraspConfiguration& g : perPose) biasTargets.push_back(&g);
  Rng rng(Fnv1a().u64(options.seed).str("roadmap samples").value());
  const auto wanted = static_cast<std::size_t>(options.vertices);
  const std::size_t maxAttempts = 200 * wanted;
  std::vector<Eigen::VectorXd> samples;
  std::vector<Eigen::VectorXd> batch;
  std::vector<char> valid;
  std::size_t attempts = 0;
  while (samples.size() < wanted && attempts < maxAttempts) {
    batch.clear();
    const std::size_t size = std::min<std::size_t>(512, maxAttempts - attempts);
    for (std::size_t i = 0; i < size; ++i) {
      if (!biasTargets.empty() && rng.bernoulli(options.graspBias)) {
        Eigen::VectorXd q = biasTargets[rng.index(biasTargets.size())]->preGrasp;
        for (int j = 0; j < q.size(); ++j) q[j] += options.biasSigma * rng.normal();
        batch.push_back(group.clamp(q));
      } else {
        batch.push_back(group.sample(rng));
      }
    }
    valid.assign(batch.size(), 0);
    // In runs of the sphere broad phase's lanes (CollisionChecker::areValid()).
    constexpr auto lanes = static_cast<std::size_t>(collision::kSphereLanes);
    parallelFor((batch.size() + lanes - 1) / lanes, options.threads, [&](std::size_t run) {
      const std::size_t first = run * lanes;
      armWorld.planningChecker().areValid(batch.data() + first,
                                          std::min(lanes, batch.size() - first),
                                          valid.data() + first);
    });
    for (std::size_t i = 0; i < batch.size() && samples.size() < wanted; ++i) {
      ++attempts;
      if (valid[i]) samples.push_back(batch[i]);
    }
  }
  roadmap->stats.roadmapVertices = samples.size();
  roadmap->stats.sampleAttempts = attempts;
  say(log, "roadmap: " + std::to_string(samples.size()) + " valid samples of " +
               std::to_string(attempts) + " drawn");

  // Retreat vertices: from each pre-grasp further back along the approach axis and up, the way
  // out of clutter holding the object upright.
  std::vector<std::pair<PoseId, const GraspConfiguration*>> configs;
  for (PoseId id = 0; id < static_cast<PoseId>(pool.size()); ++id)
    for (const GraspConfiguration& g : roadmap->grasps[static_cast<std::size_t>(id)])
      configs.emplace_back(id, &g);
  std::vector<std::vector<Eigen::VectorXd>> retreats(configs.size());
  parallelFor(configs.size(), options.threads, [&](std::size_t i) {
    const auto [id, config] = configs[i];
    retreats[i] = retreatChain(armWorld, options, id, pool.type(id), pool.X_WO(id), *config);
  });
  std::size_t retreatCount = 0;
  for (const auto& chain : retreats) retreatCount += chain.size();
  roadmap->stats.retreatVertices = retreatCount;
  say(log, "roadmap: " + std::to_string(retreatCount) + " retreat vertices");

  roadmap::LabeledGraph& graph = roadmap->graph;
  for (const Eigen::VectorXd& q : samples) graph.addVertex(q);
  for (const auto& chain : retreats)
    for (const Eigen::VectorXd& q : chain) graph.addVertex(q);
  const VertexId home = graph.setHome(armWorld.home());
  for (PoseId id = 0; id < static_cast<PoseId>(pool.size()); ++id)
    for (const GraspConfiguration& g : roadmap->grasps[static_cast<std::size_t>(id)])
      graph.addGrasp(id, g.grasp, g.q, g.preGrasp);

  // k nearest among the roadmap, home and pre-grasp vertices.
  std::vector<VertexId> nodes;
  for (VertexId v = 0; v < static_cast<VertexId>(graph.vertexCount()); ++v)
    if (joinable(graph.kind(v))) nodes.push_back(v);
  ompl::NearestNeighborsGNAT<VertexId> nn;
  nn.setDistanceFunction(
      [&graph](const VertexId& a, const VertexId& b) { return graph.distance(a, b); });
  nn.add(nodes);
  std::vector<std::pair<VertexId, VertexId>> pairs;
  std::vector<VertexId> near;
  for (VertexId v : nodes) {
    const std::size_t k = static_cast<std::size_t>(options.neighbors) * (v == home ? 3 : 1);
    nn.nearestK(v, k + 1, near);
    for (VertexId u : near)
      if (u != v) pairs.emplace_back(v, u);
  }
  for (PoseId id = 0; id < static_cast<PoseId>(pool.size()); ++id)
    sameGraspPairs(graph, pool, id, options.neighbors, pairs);
  say(log, "roadmap: checking " + std::to_string(pairs.size()) + " candidate edges");
  connect(graph, armWorld, std::move(pairs), options.threads);
  graph.finalize();
  roadmap->stats.roadmapSeconds = secondsSince(roadmapStart);
  say(log, "roadmap: " + std::to_string(graph.vertexCount()) + " vertices, " +
               std::to_string(graph.edgeCount()) + " edges (" +
               std::to_string(roadmap->stats.roadmapSeconds) + " s)");
  return roadmap;
}

PoseId addRoadmapPose(ArmRoadmap& roadmap, const arm::ArmWorld& armWorld,
                      const ArmRoadmapOptions& options, TypeId type,
                      const Eigen::Isometry3d& X_WO) {
  world::PosePool& pool = roadmap.pool;
  if (const PoseId existing = pool.findPose(type, X_WO); existing != kInvalidId) return existing;
  const world::Scene& scene = armWorld.scene();
  const Eigen::Vector3d p = X_WO.translation();
  const Eigen::Isometry3d placement =
      world::makePlacement(p.x(), p.y(), p.z(), world::placementYaw(X_WO));
  const int region = scene.supportRegionOf(type, placement);
  std::vector<GraspConfiguration> configs;
  if (region >= 0 && scene.obstacleHit(type, placement) < 0 && placement.isApprox(X_WO, 1e-9)) {
    configs = solveGraspConfigurations(armWorld, type, placement, region, options,
                                       roadmap.graspSeeds(armWorld, type, region, options));
    if (configs.empty())
      throw Error(ErrorKind::Unreachable, "pose",
                  "no grasp of object type '" + armWorld.scene().type(type).name + "' at (" +
                      std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " +
                      std::to_string(p.z()) +
                      ") has a collision-free IK solution with a clear approach");
  }
  const PoseId id = pool.addPose(type, X_WO);  // raises the pool's errors for a bad placement
  roadmap.grasps.resize(pool.size());
  if (configs.empty()) {
    configs =
        solveGraspConfigurations(armWorld, type, pool.X_WO(id), pool.region(id), options,
                                 roadmap.graspSeeds(armWorld, type, pool.region(id), options));
    if (configs.empty())
      throw Error(ErrorKind::Unreachable, "pose",
                  "pose " + std::to_string(id) + " has no reachable grasp");
  }
  roadmap.grasps[static_cast<std::size_t>(id)] = configs;

  // The grasp vertices, and retreat vertices as the build makes them, each joined to its nearest
  // vertices; a retreat chain's own links are valid motions already.
  roadmap::LabeledGraph& graph = roadmap.graph;
  std::vector<std::pair<VertexId, VertexId>> pairs;
  for (const GraspConfiguration& g : configs) {
    const roadmap::GraspVertices added = graph.addGrasp(id, g.grasp, g.q, g.preGrasp);
    nearestPairs(graph, added.preGrasp, options.neighbors, pairs);
    VertexId previous = added.preGrasp;
    for (const Eigen::VectorXd& q : retreatChain(armWorld, options, id, type, pool.X_WO(id), g)) {
      const VertexId v = graph.addVertex(q);
      graph.addEdge(previous, v);
      nearestPairs(graph, v, options.neighbors, pairs);
      previous = v;
    }
  }
  sameGraspPairs(graph, pool, id, options.neighbors, pairs);
  connect(graph, armWorld, std::move(pairs), options.threads);
  graph.finalize();
  return id;
}

}  // namespace rearrange::arm
