#include "rearrange/bench/arm_benchmark_environment.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>

#include "rearrange/arm/arm_space.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/world/problem.hpp"

namespace rearrange::bench {
namespace {

/// A goal grid on a support region: `rows` rows at x = backX, backX - rowPitch, ... (the back
/// row, farthest from the robot, first) of `columns` cells at y = firstY, firstY + pitch, ...
struct GoalGrid {
  const char* region;
  double backX;
  double firstY;
  double pitch;
  int rows;
  int columns;
  double rowPitch = pitch;
};

// 0.11 m between centres leaves 5 cm between cylinders of radius 3 cm: room for the open
// fingers (8.6 cm apart) of a grasp beside a placed neighbour, none for the arm to pass between
// two objects. The cells are where top grasps reach (probed with `rearrange explain`; `rearrange
// scene` maps it): rows nearer than x = 0.40 lose them in front of the shoulder.
constexpr GoalGrid kTabletopGrid{"table_top", 0.73, 0.225, 0.11, 4, 4};
// The wide, shallow shelf: two rows of six across the bin, side grasps from the open front. The
// lateral pitch, 0.15 m, is the wrist's radius (0.07 m) plus a cup's (0.02 m) plus 0.06 m: the
// wrist passes beside a placed neighbour. The back row fills first; the rows are 0.12 m apart.
constexpr GoalGrid kShelfGrid{"bin", 0.72, -0.075, 0.15, 2, 6, 0.12};
// The deep bin: three rows of four, each reached from the open front before the rows in front
// of it fill.
constexpr GoalGrid kShelfDeepGrid{"bin", 0.81, 0.15, 0.10, 3, 4};
// The confined shelf: three rows of six, 0.17 m deep and 0.165 m across, from the back row
// (x = 0.82 m) to the front one (0.48 m, 4 cm inside the open edge). The published area asks
// 0.18 m and 0.24 m; at 0.24 m only five columns fit its 1.215 m, fifteen goals for the sixteen
// objects its benchmark runs, and the arm's reach (`rearrange scene`: nothing at y < -0.1 m
// behind x = 0.78 m) keeps the columns from y = -0.02 m.
constexpr GoalGrid kShelfConfinedGrid{"bin", 0.82, -0.02, 0.165, 3, 6, 0.17};
// The large tabletop: the authors' cups (radius 0.02 m) on a 4 x 8 grid, 0.085 m across and
// 0.08 m deep, inside the part of the table top grasps reach (`rearrange scene`: x 0.40-0.65 m
// over y 0.05-0.70 m).
constexpr GoalGrid kTabletopLargeGrid{"table_top", 0.65, 0.10, 0.085, 4, 8, 0.08};
// The beer's goal: the middle of the table beside the shelf.
constexpr const char* kBeerGoalRegion = "table_top";
constexpr int kBeerObjects = 6;

/// What makes one arm benchmark besides its scene: its goals (a grid; none for the beer, whose
/// goal is kBeerGoalRegion's centre), the minimum distance between starts, and whether a start
/// needs a top grasp.
struct BenchmarkLayout {
  const char* name;
  const GoalGrid* grid;
  double startSpacing;
  bool topGraspStarts;
};
// Start spacing: the authors' 0.14 m (docs/benchmarks.md) was for cups of radius 2 cm; 0.10 m
// leaves our 3 cm cylinders 4 cm gaps, room for open top-grasp fingers (4.9 cm from the axis),
// and lets 16 starts fit on the part of the table that top grasps reach; 0.07 m does the same
// for 32 of the 2 cm cups and, on the confined shelf, leaves the 3 cm cylinders 1 cm apart
// (its published starts: sampled without overlap). On the tabletops only poses a top grasp
// reaches start: from the few others (the table's far corners) only side grasps reach, which
// carry the arm through most of the table (`rearrange explain`: 10-13 of the other 27 start and
// goal poses at k = 14), unlike the paper's tabletop.
constexpr BenchmarkLayout kLayouts[] = {
    {"tabletop", &kTabletopGrid, 0.10, true}, {"tabletop-large", &kTabletopLargeGrid, 0.07, true},
    {"shelf", &kShelfGrid, 0.10, false},      {"shelf-deep", &kShelfDeepGrid, 0.10, false},
    {"shelf-confined", &kShelfConfinedGrid, 0.07, false}, {"beer", nullptr, 0.10, false},
};

/// The layout of the arm benchmark `name`. @throws Error(UnknownName, "--env") naming them all.
const BenchmarkLayout& layoutNamed(const std::string& name) {
  std::vector<std::string> names;
  for (const BenchmarkLayout& layout : kLayouts) {
    if (name == layout.name) return layout;
    names.emplace_back(layout.name);
  }
  throw Error(ErrorKind::UnknownName, "--env",
              "'" + name + "' is not an arm environment; choose " + joinedNames(names));
}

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

void ArmBenchmarkEnvironment::build(const std::string& scenePath,
                                    const std::vector<std::pair<TypeId, Eigen::Isometry3d>>& poses,
                                    const EnvironmentOptions& options) {
  ArmSpaceOptions environment;
  environment.cacheDirectory = options.cacheDir;
  if (options.roadmapVertices > 0) environment.roadmap.vertices = options.roadmapVertices;
  environment.roadmap.seed = options.seed;
  if (!options.quiet)
    environment.log = [](const std::string& line) { std::cerr << line << std::endl; };
  // The benchmark's goal placements, added to the environment as it is made (their labels then
  // belong to its label cache).
  environment.poses = poses;
  try {
    space_ = ArmSpace::load(scenePath, environment);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Unreachable && e.kind() != ErrorKind::OffSurface &&
        e.kind() != ErrorKind::Overlap)
      throw;
    throw Error(e.kind(), scenePath,
                "a goal of the " + name_ + " benchmark cannot be used: " + e.what());
  }
  // Every label up front (and in the cache): the runs then do no geometric checks at all, as in
  // the paper, and their times do not depend on which run first touched an edge.
  const ArmSpace::PreparedLabels labels =
      space_->prepareLabels(ArmSpace::LabelPolicy::Everything, environment.log);
  if (labels.environmentSaved > 0 && environment.log)
    environment.log("cache: saved " + std::to_string(labels.environmentSaved) + " label entries");
  // The search heuristic's landmark distances belong to the environment's build, not to
  // whichever run queries first.
  space_->graph().prepareDistanceBounds();
  validator_.emplace(space_->armWorld());
  timing_ = trajectory::timingLimits(space_->armWorld());
  for (const auto& [type, X_WO] : poses) {
    const PoseId id = space_->posePool().findPose(type, X_WO);
    if (id == kInvalidId || !contains(space_->reachablePoses(type), id))
      throw Error(ErrorKind::Unreachable, scenePath,
                  "the goal (" + std::to_string(X_WO.translation().x()) + ", " +
                      std::to_string(X_WO.translation().y()) + ") of the " + name_ +
                      " benchmark has no grasp joined to the roadmap's home");
    goals_.push_back(id);
  }
}

ArmBenchmarkEnvironment::ArmBenchmarkEnvironment(const std::string& name,
                                                 const EnvironmentOptions& options)
    : name_(name) {
  const BenchmarkLayout& layout = layoutNamed(name);
  const auto start = std::chrono::steady_clock::now();
  const std::string scenePath = options.dataDir + "/scenes/" + name + ".json";

  const world::Scene scene = world::Scene::load(scenePath);
  objectType_ = typeNamed(scene, "cylinder");
  std::vector<std::pair<TypeId, Eigen::Isometry3d>> poses;
  if (!layout.grid) {
    beer_ = typeNamed(scene, "beer");
    const world::SupportRegion& table = scene.regions[regionNamed(scene, kBeerGoalRegion)];
    poses.emplace_back(beer_, world::makePlacement(table.center.x(), table.center.y(), table.z));
  } else {
    const GoalGrid& grid = *layout.grid;
    const world::SupportRegion& region = scene.regions[regionNamed(scene, grid.region)];
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.columns; ++c)
        poses.emplace_back(objectType_,
                           world::makePlacement(grid.backX - r * grid.rowPitch,
                                                grid.firstY + c * grid.pitch, region.z));
  }
  build(scenePath, poses, options);
  // Start candidates: every reachable pose (beer: in the bins, not on the table; tabletops: with
  // a top grasp).
  const int table = beer_ != kInvalidId ? regionNamed(scene, kBeerGoalRegion) : -1;
  const auto candidates = [&](TypeId type) {
    std::vector<PoseId> out;
    for (PoseId p : space_->reachablePoses(type))
      if (space_->posePool().region(p) != table &&
          (!layout.topGraspStarts || space_->graspCount(p, world::GraspKind::Top) > 0))
        out.push_back(p);
    return out;
  };
  starts_.candidates = candidates(objectType_);
  starts_.minSpacing = layout.startSpacing;
  if (beer_ != kInvalidId) {
    // Only starts from which the beer, alone in the scene, has a move to the table: from the
    // others (bin corners whose few reachable grasps lead nowhere) no method can solve the
    // instance, and the benchmark would measure the pose pool, not the planners.
    for (PoseId p : candidates(beer_))
      if (space_->findMove(MoveQuery{0, p, goals_[0], {}, {}}, Termination::never()).found)
        beerStarts_.candidates.push_back(p);
    beerStarts_.minSpacing = layout.startSpacing;
  }
  precomputeSeconds_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

ArmBenchmarkEnvironment::ArmBenchmarkEnvironment(const std::string& label,
                                                 const std::string& scenePath,
                                                 const EnvironmentOptions& options)
    : name_(label) {
  const auto start = std::chrono::steady_clock::now();
  build(scenePath, {}, options);
  objectType_ = 0;
  const double spacing = sceneGoalSpacing(space_->armWorld().scene().types[0].radius);
  starts_.candidates = space_->reachablePoses(objectType_);
  starts_.minSpacing = spacing;
  for (PoseId p : starts_.candidates) {
    if (static_cast<int>(goals_.size()) == kMaxSceneGoals) break;
    bool apart = true;
    for (PoseId g : goals_) apart = apart && space_->poseDistance(p, g) >= spacing;
    if (apart) goals_.push_back(p);
  }
  if (goals_.empty())
    throw Error(ErrorKind::Unreachable, scenePath,
                "no pose of object type '" + space_->armWorld().scene().types[0].name +
                    "' is reachable: the benchmark has no goal");
  precomputeSeconds_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int ArmBenchmarkEnvironment::maxObjects() const {
  return beer_ != kInvalidId ? kBeerObjects : static_cast<int>(goals_.size());
}

std::pair<int, int> ArmBenchmarkEnvironment::objectCounts(const std::string& name) {
  const BenchmarkLayout& layout = layoutNamed(name);
  if (!layout.grid) return {kBeerObjects, kBeerObjects};
  return {1, layout.grid->rows * layout.grid->columns};
}

Instance ArmBenchmarkEnvironment::makeInstance(int k, std::uint64_t seed) {
  if (beer_ == kInvalidId) return gridInstance(*space_, objectType_, goals_, starts_, k, seed);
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
    instance.objectTypes.push_back(objectType_);
    start.push_back(p);
    goal.push_back(p);  // back at its start
  }
  instance.start = Arrangement(start);
  instance.goal = Arrangement(goal);
  return instance;
}

std::vector<std::string> ArmBenchmarkEnvironment::objectNames(const Instance& instance) const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < instance.objectCount(); ++i)
    names.push_back(instance.objectTypes[i] == beer_ ? std::string("beer")
                                                     : "c" + std::to_string(i));
  return names;
}

double ArmBenchmarkEnvironment::planDuration(const Plan& plan) const {
  return trajectory::planDuration(plan, timing_);
}

std::optional<std::string> ArmBenchmarkEnvironment::validate(const Instance& instance,
                                                             const Plan& plan) {
  const validate::ValidationReport report =
      validator_->validate(instance, plan, space_->posePool(), objectNames(instance));
  if (report.valid()) return std::nullopt;
  return report.violation->message();
}

world::Problem ArmBenchmarkEnvironment::problemOf(const Instance& instance) const {
  world::Problem problem;
  problem.scene = space_->armWorld().scenePtr();
  const std::vector<std::string> names = objectNames(instance);
  const world::PosePool& pool = space_->posePool();
  for (std::size_t i = 0; i < instance.objectCount(); ++i) {
    const auto o = static_cast<ObjectId>(i);
    problem.objects.push_back({names[i], instance.objectTypes[i], pool.X_WO(instance.start[o]),
                               pool.X_WO(instance.goal[o])});
  }
  problem.validate();
  return problem;
}

void ArmBenchmarkEnvironment::writeProblem(const Instance& instance, const std::string& path) {
  problemOf(instance).save(path, Links::NoFollow);
}

}  // namespace rearrange::bench
