// Tests of the arm benchmark environments (bench/arm_benchmark_environment.hpp): instances per
// docs/benchmarks.md (reachable, non-overlapping starts at the minimum spacing; goals on the grid,
// 32 of them on the large tabletop; beer back in place), determinism, problem files that load
// back to the same instance, and the plan check.
//
// The environments are built with a small roadmap and cached in a directory under the system
// temporary folder, shared by runs (the cache is keyed by the files' contents).

#include "rearrange/bench/arm_benchmark_environment.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "rearrange/bench/environments.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::bench {
namespace {

namespace fs = std::filesystem;

EnvironmentOptions options() {
  EnvironmentOptions o;
  o.dataDir = REARRANGE_DATA_DIR;
  o.cacheDir = (fs::temp_directory_path() / "rearrange_cli_test_cache").string();
  o.roadmapVertices = 300;
  o.quiet = true;
  return o;
}

ArmBenchmarkEnvironment& environment(const std::string& name) {
  static std::map<std::string, std::unique_ptr<ArmBenchmarkEnvironment>> built;
  auto& env = built[name];
  if (!env) env = std::make_unique<ArmBenchmarkEnvironment>(name, options());
  return *env;
}

Eigen::Vector2d xy(ArmBenchmarkEnvironment& env, PoseId p) {
  return env.armSpace().posePool().X_WO(p).translation().head<2>();
}

/// Starts pairwise apart by `spacing` and not overlapping, every start reachable.
void expectValidStarts(ArmBenchmarkEnvironment& env, const Instance& instance, double spacing) {
  const std::size_t k = instance.objectCount();
  for (std::size_t i = 0; i < k; ++i) {
    const PoseId a = instance.start[static_cast<ObjectId>(i)];
    const auto& reachable = env.armSpace().reachablePoses(instance.objectTypes[i]);
    EXPECT_TRUE(std::find(reachable.begin(), reachable.end(), a) != reachable.end())
        << "start " << i;
    for (std::size_t j = i + 1; j < k; ++j) {
      const PoseId b = instance.start[static_cast<ObjectId>(j)];
      EXPECT_FALSE(env.space().posesOverlap(a, b)) << i << " " << j;
      EXPECT_GE((xy(env, a) - xy(env, b)).norm(), spacing - 1e-9) << i << " " << j;
    }
  }
}

/// The goal poses are a grid of `rows` x `columns`, `rowPitch` apart in x from the back row
/// (largest x) forwards and `pitch` apart in y, in that order.
void expectGoalGrid(ArmBenchmarkEnvironment& env, int rows, int columns, double rowPitch,
                    double pitch) {
  const std::vector<PoseId>& grid = env.goalPoses();
  ASSERT_EQ(grid.size(), static_cast<std::size_t>(rows * columns));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) {
      const Eigen::Vector2d d = xy(env, grid[columns * r + c]) - xy(env, grid[0]);
      EXPECT_NEAR(d.x(), -rowPitch * r, 1e-6);
      EXPECT_NEAR(d.y(), pitch * c, 1e-6);
    }
}

/// Every start of `instance` is where a top grasp reaches (the tabletops' rule).
void expectTopGraspStarts(ArmBenchmarkEnvironment& env, const Instance& instance) {
  for (ObjectId i = 0; i < static_cast<ObjectId>(instance.objectCount()); ++i)
    EXPECT_GT(env.armSpace().graspCount(instance.start[i], world::GraspKind::Top), 0) << i;
}

TEST(ArmBenchmarkEnvironment, TabletopInstancesHaveRandomSpacedStartsAndGridGoals) {
  ArmBenchmarkEnvironment& env = environment("tabletop");
  EXPECT_EQ(env.name(), "tabletop");
  EXPECT_EQ(env.maxObjects(), 16);
  EXPECT_GT(env.precomputeSeconds(), 0.0);
  // The goal grid: 4 x 4 at 0.11 m, back row (largest x) first.
  expectGoalGrid(env, 4, 4, 0.11, 0.11);
  const std::vector<PoseId>& grid = env.goalPoses();
  for (int k : {2, 8, 13, 16}) {
    const Instance instance = env.makeInstance(k, 11);
    ASSERT_EQ(instance.objectCount(), static_cast<std::size_t>(k));
    expectValidStarts(env, instance, 0.10);
    expectTopGraspStarts(env, instance);
    for (int i = 0; i < k; ++i) EXPECT_EQ(instance.goal[i], grid[static_cast<std::size_t>(i)]);
    const Instance again = env.makeInstance(k, 11);
    EXPECT_EQ(again.start, instance.start);
    EXPECT_NE(env.makeInstance(k, 12).start, instance.start);
  }
  EXPECT_THROW(env.makeInstance(0, 1), Error);
  EXPECT_THROW(env.makeInstance(17, 1), Error);
}

TEST(ArmBenchmarkEnvironment, TheLargeTabletopHoldsThirtyTwoCupsOnAFourByEightGrid) {
  ArmBenchmarkEnvironment& env = environment("tabletop-large");
  EXPECT_EQ(env.maxObjects(), 32);
  expectGoalGrid(env, 4, 8, 0.08, 0.085);
  const Instance instance = env.makeInstance(32, 5);
  ASSERT_EQ(instance.objectCount(), 32u);
  expectValidStarts(env, instance, 0.07);
  expectTopGraspStarts(env, instance);
  EXPECT_EQ(defaultObjectCounts("tabletop-large"), (std::vector<int>{16, 20, 24, 28, 32}));
}

/// The first `columns` goals share the largest x, `pitch` apart in y; the others are more than
/// `rowGap` in front of them.
void expectBackRowFirst(ArmBenchmarkEnvironment& env, const Instance& instance, int columns,
                        double pitch, double rowGap) {
  const int k = static_cast<int>(instance.objectCount());
  const Eigen::Vector2d first = xy(env, instance.goal[0]);
  for (int i = 1; i < std::min(k, columns); ++i) {
    EXPECT_NEAR(xy(env, instance.goal[i]).x(), first.x(), 1e-9) << "goal " << i;
    EXPECT_NEAR(xy(env, instance.goal[i]).y() - xy(env, instance.goal[i - 1]).y(), pitch, 1e-9)
        << "goal " << i;
  }
  for (int i = columns; i < k; ++i)
    EXPECT_LT(xy(env, instance.goal[i]).x(), first.x() - rowGap) << "goal " << i;
}

TEST(ArmBenchmarkEnvironment, ShelfGoalsAreTwoRowsOfSixAcrossTheWideBin) {
  ArmBenchmarkEnvironment& env = environment("shelf");
  EXPECT_EQ(env.maxObjects(), 12);
  for (int k : {4, 12}) {
    const Instance instance = env.makeInstance(k, 3);
    expectValidStarts(env, instance, 0.10);
    // Back row first: six goals 0.15 m apart across the bin, the next row at least 0.1 m in front.
    expectBackRowFirst(env, instance, 6, 0.15, 0.1);
  }
}

TEST(ArmBenchmarkEnvironment, DeepShelfInstancesFillTheBinThreeDeep) {
  ArmBenchmarkEnvironment& env = environment("shelf-deep");
  EXPECT_EQ(env.maxObjects(), 12);
  for (int k : {4, 12}) {
    const Instance instance = env.makeInstance(k, 3);
    expectValidStarts(env, instance, 0.10);
    // Back row first: the first four goals share the largest x.
    for (int i = 1; i < std::min(k, 4); ++i)
      EXPECT_NEAR(xy(env, instance.goal[i]).x(), xy(env, instance.goal[0]).x(), 1e-9);
  }
}

TEST(ArmBenchmarkEnvironment, ConfinedShelfInstancesFillTheAreaThreeDeepFromTheBack) {
  ArmBenchmarkEnvironment& env = environment("shelf-confined");
  EXPECT_EQ(env.maxObjects(), 18);
  for (int k : {8, 16, 18}) {
    const Instance instance = env.makeInstance(k, 3);
    expectValidStarts(env, instance, 0.07);
    // Back row first: six goals 0.165 m apart across the area, the next row 0.17 m in front.
    expectBackRowFirst(env, instance, 6, 0.165, 0.16);
  }
}

TEST(ArmBenchmarkEnvironment, BeerGoesToTheTableAndEverythingElseBackInPlace) {
  ArmBenchmarkEnvironment& env = environment("beer");
  EXPECT_EQ(env.maxObjects(), 6);
  const world::Scene& scene = env.armSpace().scene();
  const TypeId beer = scene.findType("beer");
  const Instance instance = env.makeInstance(6, 5);
  ASSERT_EQ(instance.objectCount(), 6u);
  expectValidStarts(env, instance, 0.10);
  EXPECT_EQ(instance.objectTypes[0], beer);
  const world::PosePool& pool = env.armSpace().posePool();
  EXPECT_EQ(scene.regions[static_cast<std::size_t>(pool.region(instance.goal[0]))].name,
            "table_top");
  EXPECT_NE(scene.regions[static_cast<std::size_t>(pool.region(instance.start[0]))].name,
            "table_top");
  for (ObjectId o = 1; o < 6; ++o) {
    EXPECT_EQ(instance.objectTypes[static_cast<std::size_t>(o)], scene.findType("cylinder"));
    EXPECT_EQ(instance.goal[o], instance.start[o]);
  }
  EXPECT_EQ(env.objectNames(instance).front(), "beer");
  EXPECT_THROW(env.makeInstance(4, 5), Error);
  // Every beer start has a move to the table with the other objects out of the way.
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Instance i = env.makeInstance(6, seed);
    EXPECT_TRUE(env.space()
                    .findMove(MoveQuery{0, i.start[0], i.goal[0], {}, {}}, Termination::never())
                    .found)
        << "seed " << seed;
  }
}

TEST(ArmBenchmarkEnvironment, ProblemFilesLoadBackToTheSameInstance) {
  const fs::path dir =
      fs::temp_directory_path() / ("rearrange_arm_environment_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const std::string name : {"tabletop", "beer"}) {
    ArmBenchmarkEnvironment& env = environment(name);
    const Instance instance = env.makeInstance(name == "beer" ? 6 : 4, 7);
    const std::string path = (dir / (name + ".json")).string();
    env.writeProblem(instance, path);
    const world::Problem problem = world::Problem::load(path);
    ASSERT_EQ(problem.objects.size(), instance.objectCount());
    EXPECT_EQ(problem.objects[1].name, "c1");
    const Instance loaded = env.armSpace().instance(problem);
    EXPECT_EQ(loaded.start, instance.start) << name;
    EXPECT_EQ(loaded.goal, instance.goal) << name;
    EXPECT_EQ(loaded.objectTypes, instance.objectTypes) << name;
  }
  fs::remove_all(dir);
}

TEST(ArmBenchmarkEnvironment, ValidateReplaysPlansIndependently) {
  ArmBenchmarkEnvironment& env = environment("tabletop");
  const Instance instance = env.makeInstance(3, 2);
  // No moves: the objects are not at their goals (unless a start happens to be one).
  const std::optional<std::string> violation = env.validate(instance, Plan());
  ASSERT_TRUE(violation.has_value());
  EXPECT_NE(violation->find("after the last move: object 'c"), std::string::npos) << *violation;
  // A move of an object from where it is not.
  Plan plan;
  Move m;
  m.object = 0;
  m.from = instance.goal[0];
  m.to = instance.goal[0];
  m.grasp = m.placeGrasp = 0;
  plan.moves.push_back(m);
  const std::optional<std::string> moved = env.validate(instance, plan);
  ASSERT_TRUE(moved.has_value());
  EXPECT_NE(moved->find("move 0: object 'c0' rests at"), std::string::npos) << *moved;
}

TEST(ArmBenchmarkEnvironment, MakeEnvironmentBuildsArmEnvironmentsByName) {
  EXPECT_EQ(makeEnvironment("shelf", options())->name(), "shelf");
  try {
    ArmBenchmarkEnvironment("planar", options());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::UnknownName);
    EXPECT_NE(std::string(e.what())
                  .find("tabletop, tabletop-large, shelf, shelf-deep, shelf-confined, beer"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rearrange::bench
