#include "rearrange/bench/arm_environment.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>

#include "rearrange/core/error.hpp"
#include "rearrange/space/arm_environment.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::bench {
namespace {

/// A goal grid on a support region: `rows` rows at x = backX, backX - pitch, ... (the back row,
/// farthest from the robot, first) of `columns` cells at y = firstY, firstY + pitch, ...
struct GoalGrid {
  const char* region;
  double backX;
  double firstY;
  double pitch;
  int rows;
  int columns;
};

// 0.09 m between centres leaves 3 cm between cylinders of radius 3 cm: room for the open fingers
// of a top grasp (8.6 cm apart), none for the arm to pass between two objects.
constexpr GoalGrid kTabletopGrid{"table_top", 0.81, 0.07, 0.09, 4, 4};
// Side grasps only: each row is reached from the open front before the rows in front of it fill.
constexpr GoalGrid kShelfGrid{"bin", 0.81, 0.15, 0.10, 3, 4};
// The beer's goal: the middle of the table beside the shelf.
constexpr const char* kBeerGoalRegion = "table_top";

constexpr double kTableSpacing = 0.14;  // minimum distance between starts (BENCHMARKS.md)
constexpr double kShelfSpacing = 0.10;
constexpr int kBeerObjects = 6;

int regionNamed(const world::Scene& scene, const std::string& name) {
  for (std::size_t r = 0; r < scene.regions.size(); ++r)
    if (scene.regions[r].name == name) return static_cast<int>(r);
  throw Error(ErrorKind::UnknownName, scene.source,
              "the scene has no support region '" + name + "'");
}

TypeId typeNamed(const world::Scene& scene, const std::string& name) {
  const TypeId type = scene.findType(name);
  if (type == kInvalidId)
    throw Error(ErrorKind::UnknownName, scene.source,
                "the scene has no object type '" + name + "'");
  return type;
}

bool contains(const std::vector<PoseId>& poses, PoseId pose) {
  return std::find(poses.begin(), poses.end(), pose) != poses.end();
}

}  // namespace

ArmEnvironment::ArmEnvironment(const std::string& name, const EnvironmentOptions& options)
    : name_(name) {
  if (name != "tabletop" && name != "shelf" && name != "beer")
    throw Error(ErrorKind::UnknownName, "--env",
                "'" + name + "' is not an arm environment; choose tabletop, shelf or beer");
  const auto start = std::chrono::steady_clock::now();
  ArmEnvironmentOptions environment;
  environment.cacheDirectory = options.cacheDir;
  if (options.roadmapVertices > 0) environment.roadmap.vertices = options.roadmapVertices;
  environment.roadmap.seed = options.seed;
  if (!options.quiet)
    environment.log = [](const std::string& line) { std::cerr << line << std::endl; };
  const std::string scenePath = options.dataDir + "/scenes/" + name + ".json";
  space_ = loadArmSpace(scenePath, environment);
  validator_.emplace(space_->setup().scenePtr(), space_->collisionChecker(), space_->home());

  const world::Scene& scene = space_->scene();
  cylinder_ = typeNamed(scene, "cylinder");
  // A goal pose of the benchmark, added to the pool; it must be reachable.
  const auto addGoal = [&](TypeId type, const world::SupportRegion& region, double x, double y) {
    const Eigen::Isometry3d X_WO = world::makePlacement(x, y, region.z);
    PoseId id = kInvalidId;
    try {
      id = space_->addPose(type, X_WO);
    } catch (const Error& e) {
      throw Error(ErrorKind::Unreachable, scene.source,
                  "the goal (" + std::to_string(x) + ", " + std::to_string(y) + ") of the " + name +
                      " benchmark cannot be used: " + e.reason());
    }
    if (!contains(space_->reachablePoses(type), id))
      throw Error(ErrorKind::Unreachable, scene.source,
                  "the goal (" + std::to_string(x) + ", " + std::to_string(y) + ") of the " + name +
                      " benchmark has no grasp joined to the roadmap's home");
    goals_.push_back(id);
  };

  if (name == "beer") {
    beer_ = typeNamed(scene, "beer");
    const world::SupportRegion& table = scene.regions[regionNamed(scene, kBeerGoalRegion)];
    addGoal(beer_, table, table.center.x(), table.center.y());
    // Starts in the bins (every region but the table).
    const int tableIndex = regionNamed(scene, kBeerGoalRegion);
    for (PoseId p : space_->reachablePoses(cylinder_))
      if (space_->posePool().region(p) != tableIndex) starts_.candidates.push_back(p);
    for (PoseId p : space_->reachablePoses(beer_))
      if (space_->posePool().region(p) != tableIndex) beerStarts_.candidates.push_back(p);
    starts_.minSpacing = beerStarts_.minSpacing = kShelfSpacing;
  } else {
    const GoalGrid& grid = name == "tabletop" ? kTabletopGrid : kShelfGrid;
    const world::SupportRegion& region = scene.regions[regionNamed(scene, grid.region)];
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.columns; ++c)
        addGoal(cylinder_, region, grid.backX - r * grid.pitch, grid.firstY + c * grid.pitch);
    starts_.candidates = space_->reachablePoses(cylinder_);
    starts_.minSpacing = name == "tabletop" ? kTableSpacing : kShelfSpacing;
  }
  precomputeSeconds_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int ArmEnvironment::maxObjects() const {
  return name_ == "beer" ? kBeerObjects : static_cast<int>(goals_.size());
}

Instance ArmEnvironment::makeInstance(int k, std::uint64_t seed) {
  if (name_ != "beer") return gridInstance(*space_, cylinder_, goals_, starts_, k, seed);
  if (k != kBeerObjects)
    throw Error(ErrorKind::InvalidArgument, "objects",
                "the beer benchmark has " + std::to_string(kBeerObjects) + " objects, not " +
                    std::to_string(k));
  Rng rng(seed);
  const PoseId beerStart = drawStarts(*space_, beerStarts_, 1, rng)[0];
  StartSampling others = starts_;
  others.candidates.clear();
  for (PoseId p : starts_.candidates)
    if (!space_->posesOverlap(p, beerStart) &&
        space_->poseDistance(p, beerStart) >= starts_.minSpacing)
      others.candidates.push_back(p);
  const Arrangement cylinders = drawStarts(*space_, others, kBeerObjects - 1, rng);
  Instance instance;
  instance.objectTypes.push_back(beer_);
  std::vector<PoseId> start{beerStart}, goal{goals_[0]};
  for (PoseId p : cylinders.poses()) {
    instance.objectTypes.push_back(cylinder_);
    start.push_back(p);
    goal.push_back(p);  // back at its start
  }
  instance.start = Arrangement(start);
  instance.goal = Arrangement(goal);
  return instance;
}

std::vector<std::string> ArmEnvironment::objectNames(const Instance& instance) const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < instance.objectCount(); ++i)
    names.push_back(instance.objectTypes[i] == beer_ ? std::string("beer")
                                                     : "c" + std::to_string(i));
  return names;
}

std::optional<std::string> ArmEnvironment::validate(const Instance& instance, const Plan& plan) {
  const validate::ValidationReport report =
      validator_->validate(instance, plan, space_->posePool(), objectNames(instance));
  if (report.valid()) return std::nullopt;
  return report.violation->message();
}

void ArmEnvironment::writeProblem(const Instance& instance, const std::string& path) {
  world::Problem problem;
  problem.scene = space_->setup().scenePtr();
  const std::vector<std::string> names = objectNames(instance);
  const world::PosePool& pool = space_->posePool();
  for (std::size_t i = 0; i < instance.objectCount(); ++i) {
    const auto o = static_cast<ObjectId>(i);
    problem.objects.push_back({names[i], instance.objectTypes[i], pool.X_WO(instance.start[o]),
                               pool.X_WO(instance.goal[o])});
  }
  problem.validate();
  problem.save(path);
}

}  // namespace rearrange::bench
