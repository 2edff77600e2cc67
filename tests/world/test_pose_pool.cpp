#include "rearrange/world/pose_pool.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "rearrange/core/error.hpp"
#include "rearrange/geometry/shape_collision.hpp"
#include "support/error_of.hpp"

using namespace rearrange;
using namespace rearrange::world;

namespace {

const std::string kData = REARRANGE_DATA_DIR;

std::shared_ptr<const Scene> loadScene(const std::string& name, int randomSamples = -1,
                                       std::uint64_t seed = 0) {
  Scene scene = Scene::load(kData + "/scenes/" + name + ".json");
  if (randomSamples >= 0) scene.posePool.randomSamples = randomSamples;
  if (seed != 0) scene.posePool.seed = seed;
  return std::make_shared<const Scene>(std::move(scene));
}

using rearrange::testing::kindOf;

/// Overlap of two poses computed from scratch: distance of the axes against the radii, with the
/// height intervals intersecting.
bool bruteOverlap(const PosePool& pool, PoseId a, PoseId b) {
  const ObjectType& ta = pool.scene().type(pool.type(a));
  const ObjectType& tb = pool.scene().type(pool.type(b));
  const Eigen::Vector3d pa = pool.X_WO(a).translation(), pb = pool.X_WO(b).translation();
  const bool vertical = pa.z() < pb.z() + tb.height && pb.z() < pa.z() + ta.height;
  return vertical && (pa - pb).head<2>().norm() < ta.radius + tb.radius - 1e-9;
}

void expectNeighbourListsMatchBruteForce(const PosePool& pool) {
  std::size_t pairs = 0;
  for (PoseId a = 0; a < static_cast<PoseId>(pool.size()); ++a) {
    std::vector<PoseId> expected;
    for (PoseId b = 0; b < static_cast<PoseId>(pool.size()); ++b)
      if (a != b && bruteOverlap(pool, a, b)) expected.push_back(b);
    ASSERT_EQ(pool.overlapping(a), expected) << "pose " << a;
    pairs += expected.size();
    for (PoseId b : expected) EXPECT_TRUE(pool.overlap(a, b));
    EXPECT_TRUE(pool.overlap(a, a));
  }
  EXPECT_GT(pairs, 0u);
}

}  // namespace

TEST(PosePool, TabletopPosesAreInsideTheRegionAndClearOfObstacles) {
  const auto scene = loadScene("tabletop");
  const PosePool pool = PosePool::generate(scene);
  ASSERT_GT(pool.size(), 100u);
  const SupportRegion& region = scene->regions[0];
  const ObjectType& cyl = scene->types[0];
  for (PoseId id = 0; id < static_cast<PoseId>(pool.size()); ++id) {
    const PoseEntry& e = pool.entry(id);
    EXPECT_EQ(e.region, 0);
    EXPECT_EQ(e.type, 0);
    EXPECT_NEAR(e.X_WO.translation().z(), region.z, 1e-12);
    EXPECT_TRUE(e.X_WO.linear().col(2).isApprox(Eigen::Vector3d::UnitZ()));
    EXPECT_TRUE(region.holdsDisc(e.X_WO.translation().head<2>(), cyl.radius, region.margin));
    // Independently of Scene::obstacleHit: the cylinder, lifted off the table, touches nothing.
    const Eigen::Isometry3d X_WS = Eigen::Translation3d(0, 0, 1e-3) * e.X_WO * cyl.X_OS;
    for (const StaticObstacle& o : scene->obstacles)
      EXPECT_FALSE(geometry::shapesCollide(cyl.shape, X_WS, o.shape, o.X_WS))
          << id << " " << o.name;
    // The AABB bounds the cylinder.
    EXPECT_NEAR(e.aabb.min.z(), region.z, 1e-9);
    EXPECT_NEAR(e.aabb.max.z(), region.z + cyl.height, 1e-9);
    EXPECT_NEAR(e.aabb.max.x() - e.aabb.min.x(), 2 * cyl.radius, 1e-9);
  }
  EXPECT_EQ(pool.posesOfType(0).size(), pool.size());
}

TEST(PosePool, TheBowlRemovesPoses) {
  auto withBowl = loadScene("tabletop", 0);
  Scene noBowl = *withBowl;
  noBowl.obstacles.erase(noBowl.obstacles.begin() + 1);
  ASSERT_EQ(withBowl->obstacles[1].name, "bowl");
  const PosePool a = PosePool::generate(withBowl);
  const PosePool b = PosePool::generate(std::make_shared<const Scene>(noBowl));
  EXPECT_LT(a.size(), b.size());
  EXPECT_GT(a.size(), b.size() / 2);
}

TEST(PosePool, NeighbourListsEqualBruteForce) {
  const PosePool pool = PosePool::generate(loadScene("tabletop", 60));
  expectNeighbourListsMatchBruteForce(pool);
}

TEST(PosePool, NeighbourListsOfSeveralTypesAndHeights) {
  // The beer scene: two types, bins stacked at two heights (no overlap across them).
  const PosePool pool = PosePool::generate(loadScene("beer", 10));
  const Scene& scene = pool.scene();
  std::vector<int> perRegion(scene.regions.size(), 0);
  for (PoseId id = 0; id < static_cast<PoseId>(pool.size()); ++id)
    ++perRegion[static_cast<std::size_t>(pool.region(id))];
  for (int n : perRegion) EXPECT_GT(n, 0);
  EXPECT_EQ(pool.posesOfType(0).size() + pool.posesOfType(1).size(), pool.size());
  expectNeighbourListsMatchBruteForce(pool);
}

TEST(PosePool, GenerationIsDeterministicPerSeed) {
  const PosePool a = PosePool::generate(loadScene("shelf-deep", 40, 7));
  const PosePool b = PosePool::generate(loadScene("shelf-deep", 40, 7));
  const PosePool c = PosePool::generate(loadScene("shelf-deep", 40, 8));
  ASSERT_EQ(a.size(), b.size());
  for (PoseId id = 0; id < static_cast<PoseId>(a.size()); ++id)
    EXPECT_TRUE(a.X_WO(id).isApprox(b.X_WO(id), 0.0)) << id;
  bool differs = a.size() != c.size();
  for (PoseId id = 0; !differs && id < static_cast<PoseId>(a.size()); ++id)
    differs = !a.X_WO(id).isApprox(c.X_WO(id));
  EXPECT_TRUE(differs);
}

TEST(PosePool, ReachabilityFilters) {
  const auto scene = loadScene("tabletop", 20);
  std::size_t calls = 0;
  const PosePool all = PosePool::generate(scene);
  const PosePool near = PosePool::generate(scene, [&](TypeId type, const Eigen::Isometry3d& X_WO) {
    ++calls;
    EXPECT_EQ(type, 0);
    return X_WO.translation().x() < 0.7;
  });
  EXPECT_GE(calls, near.size());
  EXPECT_GT(near.size(), 0u);
  EXPECT_LT(near.size(), all.size());
  for (PoseId id = 0; id < static_cast<PoseId>(near.size()); ++id)
    EXPECT_LT(near.X_WO(id).translation().x(), 0.7);
}

TEST(PosePool, AddPoseReusesMatchesAndLinksOverlaps) {
  auto pool = PosePool::generate(loadScene("tabletop", 0));
  const std::size_t before = pool.size();
  const Eigen::Isometry3d existing = pool.X_WO(5);
  const Eigen::Vector3d p = existing.translation();
  // Within the tolerance: the same pose.
  EXPECT_EQ(pool.addPose(0, makePlacement(p.x() + 5e-5, p.y(), p.z(), placementYaw(existing))), 5);
  EXPECT_EQ(pool.findPose(0, existing), 5);
  EXPECT_EQ(pool.size(), before);
  // A different yaw, or a shifted position, is a new pose.
  const PoseId turned =
      pool.addPose(0, makePlacement(p.x(), p.y(), p.z(), placementYaw(existing) + 0.5));
  EXPECT_EQ(turned, static_cast<PoseId>(before));
  const PoseId shifted = pool.addPose(0, makePlacement(p.x() + 0.013, p.y() + 0.007, p.z()));
  EXPECT_EQ(shifted, static_cast<PoseId>(before + 1));
  EXPECT_EQ(pool.addPose(0, makePlacement(p.x() + 0.013, p.y() + 0.007, p.z())), shifted);
  EXPECT_TRUE(pool.overlap(turned, 5));
  EXPECT_TRUE(pool.overlap(shifted, 5));
  EXPECT_EQ(pool.posesOfType(0).back(), shifted);
  expectNeighbourListsMatchBruteForce(pool);
}

TEST(PosePool, AddPoseRejectsBadPlacements) {
  auto pool = PosePool::generate(loadScene("tabletop", 0));
  const Scene& scene = pool.scene();
  const double z = scene.regions[0].z;
  EXPECT_EQ(kindOf([&] { pool.addPose(0, makePlacement(2.0, 0.0, z)); }), ErrorKind::OffSurface);
  EXPECT_EQ(kindOf([&] { pool.addPose(0, makePlacement(0.7, 0.2, z + 0.05)); }),
            ErrorKind::OffSurface);
  const Eigen::Vector3d bowl = scene.obstacles[1].X_WS.translation();
  EXPECT_EQ(kindOf([&] { pool.addPose(0, makePlacement(bowl.x(), bowl.y(), z)); }),
            ErrorKind::Overlap);
  Eigen::Isometry3d tilted = makePlacement(0.7, 0.2, z);
  tilted.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_EQ(kindOf([&] { pool.addPose(0, tilted); }), ErrorKind::InvalidArgument);
  EXPECT_EQ(kindOf([&] { pool.addPose(3, makePlacement(0.7, 0.2, z)); }),
            ErrorKind::InvalidArgument);
  EXPECT_EQ(kindOf([&] { pool.entry(static_cast<PoseId>(pool.size())); }),
            ErrorKind::InvalidArgument);
}

// An object radius of 1e-300 m made the spatial-hash cell index overflow its integer (undefined
// behaviour; the scene is in the fuzz corpus, tests/fuzz/corpus/scene/). Cells are clamped now.
TEST(PosePool, AbsurdlySmallRadiusDoesNotOverflowTheCellIndex) {
  // A scene file may no longer give such a radius (below kMinShapeLength: refused with its path);
  // the pool's cell arithmetic must still hold for one built in code.
  const std::string file =
      std::string(REARRANGE_TEST_DIR) + "/fuzz/corpus/scene/ub_tiny_radius_cell_overflow.json";
  EXPECT_EQ(kindOf([&] { Scene::load(file); }), ErrorKind::Schema);
  Scene tiny;
  tiny.types.push_back(ObjectType::cylinder("c", 1e-300, 0.1));
  SupportRegion r;
  r.name = "r";
  r.center = Eigen::Vector2d(0.5, 0.0);
  r.size = Eigen::Vector2d(0.2, 0.2);
  r.z = 0.8;
  tiny.regions.push_back(r);
  const auto scene = std::make_shared<const Scene>(tiny);
  PosePool pool(scene);
  const double z = scene->regions[0].z;
  const PoseId a = pool.addPose(0, makePlacement(0.5, 0.0, z));
  const PoseId b = pool.addPose(0, makePlacement(0.55, 0.05, z, 1.0));
  EXPECT_NE(a, b);
  EXPECT_EQ(pool.addPose(0, makePlacement(0.5, 0.0, z)), a);
  EXPECT_EQ(pool.findPose(0, makePlacement(0.55, 0.05, z, 1.0)), b);
  EXPECT_EQ(pool.findPose(0, makePlacement(0.45, 0.0, z)), kInvalidId);
  EXPECT_FALSE(pool.overlap(a, b));
  EXPECT_EQ(kindOf([&] { pool.addPose(0, makePlacement(1e5, 0.0, z)); }), ErrorKind::OffSurface);
}

TEST(PosePool, GridIsCentredAndSpaced) {
  Scene scene;
  scene.types.push_back(ObjectType::cylinder("c", 0.03, 0.2));
  SupportRegion r;
  r.name = "r";
  r.center = Eigen::Vector2d(1.0, 0.0);
  r.size = Eigen::Vector2d(0.26, 0.16);  // usable 0.20 x 0.10 for r = 0.03
  r.z = 0.5;
  scene.regions.push_back(r);
  scene.posePool.gridSpacing = 0.05;
  const PosePool pool = PosePool::generate(std::make_shared<const Scene>(scene));
  ASSERT_EQ(pool.size(), 15u);  // 5 x 3
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (PoseId id = 0; id < 15; ++id) {
    lo = lo.cwiseMin(pool.X_WO(id).translation().head<2>());
    hi = hi.cwiseMax(pool.X_WO(id).translation().head<2>());
  }
  EXPECT_TRUE(lo.isApprox(Eigen::Vector2d(0.9, -0.05)));
  EXPECT_TRUE(hi.isApprox(Eigen::Vector2d(1.1, 0.05)));
  // Neighbours along x are 0.05 apart (< 2r): they overlap; diagonal ones (0.0707) do not.
  EXPECT_EQ(pool.overlapping(7).size(), 4u);  // the centre pose
}

TEST(PosePool, RefusesAGridTooFine) {
  Scene scene = *loadScene("tabletop");
  scene.posePool.gridSpacing = 1e-4;
  EXPECT_EQ(kindOf([&] { PosePool::generate(std::make_shared<const Scene>(scene)); }),
            ErrorKind::InvalidArgument);
}

TEST(PosePool, DataScenesKeepPlacementsWithinReachOfTheLeftArm) {
  // The left shoulder is at (0.10, 0.265, 1.20) in the base frame; shoulder to TCP is about 1 m.
  // Every side-grasp point of every pool pose stays 0.40-0.95 m from it, in front of the robot.
  const Eigen::Vector3d shoulder(0.10, 0.265, 1.20);
  for (const char* name : {"tabletop", "shelf", "shelf-deep", "beer"}) {
    SCOPED_TRACE(name);
    const PosePool pool = PosePool::generate(loadScene(name));
    ASSERT_GT(pool.size(), 0u);
    for (PoseId id = 0; id < static_cast<PoseId>(pool.size()); ++id) {
      const ObjectType& type = pool.scene().type(pool.type(id));
      const Eigen::Vector3d grasp =
          pool.X_WO(id).translation() + Eigen::Vector3d(0, 0, type.grasps.sideHeight);
      const double d = (grasp - shoulder).norm();
      EXPECT_GE(d, 0.40) << id;
      EXPECT_LE(d, 0.95) << id;
      EXPECT_GT(grasp.x(), 0.35) << id;
    }
  }
}

TEST(PosePool, ThreadsGiveTheSamePool) {
  const auto scene = loadScene("beer", 20);
  const auto reachable = [](TypeId type, const Eigen::Isometry3d& X_WO) {
    return type == 1 || X_WO.translation().y() > 0.3;
  };
  const PosePool one = PosePool::generate(scene, reachable, 1);
  const PosePool two = PosePool::generate(scene, reachable, 2);
  ASSERT_EQ(one.size(), two.size());
  for (PoseId id = 0; id < static_cast<PoseId>(one.size()); ++id) {
    EXPECT_EQ(one.type(id), two.type(id));
    EXPECT_TRUE(one.X_WO(id).isApprox(two.X_WO(id), 0.0)) << id;
    EXPECT_EQ(one.overlapping(id), two.overlapping(id));
  }
}

TEST(PosePool, ReachabilityErrorsPropagateFromEveryThread) {
  const auto scene = loadScene("shelf-deep", 0);
  const auto throwing = [](TypeId, const Eigen::Isometry3d&) -> bool {
    throw Error(ErrorKind::Robot, "ik", "broken");
  };
  for (unsigned threads : {1u, 2u})
    EXPECT_EQ(kindOf([&] { PosePool::generate(scene, throwing, threads); }), ErrorKind::Robot);
}
