// Collision kernels of the SDA10F left arm against a shelf-like scene: full state-validity checks
// (limits, self-collision, static obstacles), exact and through the batched sphere broad phase,
// the same holding an object, the batch query of which object placements (a pose grid in the
// shelf bin and on the table) collide with the arm, and the sphere model's fit.

#include <benchmark/benchmark.h>

#include "rearrange/collision/collision_free_ik.hpp"
#include "rearrange/robot/robot_setup.hpp"

namespace {

using namespace rearrange;

const robot::RobotSetup& setup() {
  static const robot::RobotSetup s =
      robot::RobotSetup::load(std::string(REARRANGE_DATA_DIR) + "/robots/sda10f.planning.json");
  return s;
}

geometry::PlacedShape box(const std::string& name, double x0, double x1, double y0, double y1,
                          double z0, double z1) {
  geometry::PlacedShape p;
  p.name = name;
  p.shape = geometry::Shape::box(Eigen::Vector3d(x1 - x0, y1 - y0, z1 - z0));
  p.X_FS = Eigen::Isometry3d::Identity();
  p.X_FS.translation() = Eigen::Vector3d(x0 + x1, y0 + y1, z0 + z1) / 2;
  return p;
}

/// A shelf bin open towards the robot (x 0.7-0.9, y 0.2-0.6, z 0.8-1.2: bottom, top, back and
/// side boards), on a stand, beside a table (top at z 0.75).
std::vector<geometry::PlacedShape> shelfScene() {
  const double t = 0.02;
  return {box("bin_bottom", 0.70, 0.90, 0.20, 0.60, 0.80 - t, 0.80),
          box("bin_top", 0.70, 0.90, 0.20, 0.60, 1.20, 1.20 + t),
          box("bin_back", 0.90, 0.90 + t, 0.20, 0.60, 0.80 - t, 1.20 + t),
          box("bin_left", 0.70, 0.90 + t, 0.60, 0.60 + t, 0.80 - t, 1.20 + t),
          box("bin_right", 0.70, 0.90 + t, 0.20 - t, 0.20, 0.80 - t, 1.20 + t),
          box("stand", 0.70, 0.92, 0.18, 0.62, 0.0, 0.78),
          box("table", 0.45, 1.05, -0.45, 0.15, 0.0, 0.75)};
}

const collision::CollisionChecker& checker() {
  static const collision::CollisionChecker c(
      setup().group, shelfScene(), collision::AllowedCollisions(setup().allowedCollisions));
  return c;
}

const geometry::Shape kCan = geometry::Shape::cylinder(0.03, 0.12);

/// Cans on a 2 cm grid in the bin and on the table (shape frame at mid-height).
collision::PlacementSet placements() {
  std::vector<Eigen::Isometry3d> poses;
  auto add = [&](double x0, double x1, double y0, double y1, double z) {
    for (double x = x0; x <= x1; x += 0.02)
      for (double y = y0; y <= y1; y += 0.02) {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.translation() = Eigen::Vector3d(x, y, z + 0.06);
        poses.push_back(X);
      }
  };
  add(0.74, 0.86, 0.24, 0.56, 0.80);
  add(0.50, 1.00, -0.40, 0.10, 0.75);
  return collision::PlacementSet(collision::PreparedShape(kCan), poses);
}

/// Configurations drawn in the limits, and (half of them) the valid ones of a larger draw, so the
/// mix has both early exits and full checks.
std::vector<robot::GroupConfiguration> configurations(std::uint64_t seed) {
  Rng rng(seed);
  std::vector<robot::GroupConfiguration> qs;
  while (qs.size() < 512) qs.push_back(setup().group->sample(rng));
  while (qs.size() < 1024) {
    const auto q = setup().group->sample(rng);
    if (checker().isValid(q)) qs.push_back(q);
  }
  return qs;
}

void BM_StateValidity(benchmark::State& state) {
  const auto qs = configurations(1);
  std::size_t i = 0, valid = 0;
  for (auto _ : state) valid += checker().isValid(qs[i++ & 1023]);
  state.SetItemsProcessed(state.iterations());
  state.counters["valid"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_StateValidity);

/// The valid half of configurations(): the states a roadmap edge mostly checks.
std::vector<robot::GroupConfiguration> freeConfigurations(std::uint64_t seed) {
  const auto qs = configurations(seed);
  return {qs.begin() + 512, qs.end()};
}

void BM_StateValidityFree(benchmark::State& state) {
  const auto qs = freeConfigurations(1);
  std::size_t i = 0, valid = 0;
  for (auto _ : state) valid += checker().isValid(qs[i++ % qs.size()]);
  state.SetItemsProcessed(state.iterations());
  state.counters["valid"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_StateValidityFree);

/// areValid() over batches of kSphereLanes states: the sphere broad phase, the exact test where
/// spheres meet. Items are states, so the rate compares with BM_StateValidity's.
void batchedValidity(benchmark::State& state, const std::vector<robot::GroupConfiguration>& qs) {
  constexpr std::size_t lanes = collision::kSphereLanes;
  char valid[lanes];
  std::size_t first = 0, total = 0;
  for (auto _ : state) {
    checker().areValid(qs.data() + first, lanes, valid);
    for (char v : valid) total += v;
    first = (first + lanes) % qs.size();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(lanes));
  state.counters["valid"] =
      static_cast<double>(total) / static_cast<double>(state.iterations() * lanes);
}
void BM_StateValidityBatched(benchmark::State& state) { batchedValidity(state, configurations(1)); }
BENCHMARK(BM_StateValidityBatched);
void BM_StateValidityBatchedFree(benchmark::State& state) {
  batchedValidity(state, freeConfigurations(1));
}
BENCHMARK(BM_StateValidityBatchedFree);

/// The sphere broad phase alone, on the valid states: the share it clears is final.
void BM_SphereBroadPhaseFree(benchmark::State& state) {
  const auto qs = freeConfigurations(1);
  constexpr std::size_t lanes = collision::kSphereLanes;
  char mayCollide[lanes];
  std::size_t first = 0, cleared = 0;
  for (auto _ : state) {
    checker().sphereMayCollide(qs.data() + first, lanes, checker().allContacts(), mayCollide);
    for (char m : mayCollide) cleared += !m;
    first = (first + lanes) % qs.size();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(lanes));
  state.counters["cleared"] =
      static_cast<double>(cleared) / static_cast<double>(state.iterations() * lanes);
}
BENCHMARK(BM_SphereBroadPhaseFree);

/// Fitting the sphere model of every moving link shape (what a checker does once at load), with
/// the fit's sphere count and worst overshoot (mm) over the shapes and over a can held upright.
void BM_SphereFit(benchmark::State& state) {
  const std::vector<geometry::Shape> shapes = checker().movingShapes();
  std::size_t spheres = 0;
  for (auto _ : state) {
    spheres = 0;
    for (const geometry::Shape& shape : shapes) spheres += collision::coveringSpheres(shape).size();
  }
  double overshoot = 0.0;
  for (const geometry::Shape& shape : shapes)
    overshoot = std::max(overshoot,
                         collision::sphereOvershoot(shape, collision::coveringSpheres(shape)));
  state.counters["shapes"] = static_cast<double>(shapes.size());
  state.counters["spheres"] = static_cast<double>(spheres);
  state.counters["overshoot_mm"] = 1e3 * overshoot;
  state.counters["can_spheres"] = static_cast<double>(collision::coveringSpheres(kCan).size());
  state.counters["can_overshoot_mm"] =
      1e3 * collision::sphereOvershoot(kCan, collision::coveringSpheres(kCan));
}
BENCHMARK(BM_SphereFit);

void BM_StateValidityHolding(benchmark::State& state) {
  const auto qs = configurations(2);
  Eigen::Isometry3d X_GO = Eigen::Isometry3d::Identity();
  X_GO.translation() = Eigen::Vector3d(0, 0, 0.02);
  const collision::HeldObject held{collision::PreparedShape(kCan), X_GO};
  std::size_t i = 0, valid = 0;
  for (auto _ : state) valid += checker().isValid(qs[i++ & 1023], &held);
  state.SetItemsProcessed(state.iterations());
  state.counters["valid"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_StateValidityHolding);

void BM_SelfCollision(benchmark::State& state) {
  const auto qs = configurations(3);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(checker().inSelfCollision(qs[i++ & 1023]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SelfCollision);

/// Valid configurations with the TCP among the placements (gripper horizontal, pointing away from
/// the robot, 0-8 cm behind a placement), where the batch query finds collisions.
std::vector<robot::GroupConfiguration> nearPlacements(const collision::PlacementSet& set) {
  Rng rng(6);
  std::vector<robot::GroupConfiguration> qs;
  while (qs.size() < 256) {
    Eigen::Isometry3d X_WG = set.placement(rng.index(set.size())).X_WO;
    X_WG.linear().col(0) = Eigen::Vector3d::UnitZ();
    X_WG.linear().col(1) = -Eigen::Vector3d::UnitY();
    X_WG.linear().col(2) = Eigen::Vector3d::UnitX();
    X_WG.translation().x() -= rng.uniform(0.0, 0.08);
    const auto solutions = collision::collisionFreeIk(checker(), X_WG, rng);
    if (!solutions.empty()) qs.push_back(solutions[0]);
  }
  return qs;
}

/// One batch query per iteration: which of the placements collide with the arm at one valid
/// configuration near them (the roadmap's edge labels).
void BM_CollidingPlacements(benchmark::State& state) {
  const collision::PlacementSet set = placements();
  const auto qs = nearPlacements(set);
  std::vector<int> hits;
  std::size_t i = 0, total = 0;
  for (auto _ : state) {
    checker().collidingPlacements(qs[i++ & 255], set, hits);
    total += hits.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["placements"] = static_cast<double>(set.size());
  state.counters["hits"] = static_cast<double>(total) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_CollidingPlacements);

/// The same holding a can (transfer labels).
void BM_CollidingPlacementsHolding(benchmark::State& state) {
  const collision::PlacementSet set = placements();
  const auto qs = nearPlacements(set);
  Eigen::Isometry3d X_GO = Eigen::Isometry3d::Identity();
  X_GO.linear() =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // upright in G
  const collision::HeldObject held{collision::PreparedShape(kCan), X_GO};
  std::vector<int> hits;
  std::size_t i = 0, total = 0;
  for (auto _ : state) {
    checker().collidingPlacements(qs[i++ & 255], set, hits, &held);
    total += hits.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["hits"] = static_cast<double>(total) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_CollidingPlacementsHolding);

void BM_ArmAabbs(benchmark::State& state) {
  const auto qs = configurations(5);
  std::vector<geometry::Aabb> boxes;
  std::size_t i = 0;
  for (auto _ : state) {
    checker().armAabbs(qs[i++ & 1023], boxes);
    benchmark::DoNotOptimize(boxes.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ArmAabbs);

}  // namespace

BENCHMARK_MAIN();
