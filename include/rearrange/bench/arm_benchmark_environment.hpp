#pragma once
/// @file
/// The arm benchmark environments of docs/benchmarks.md on ArmSpace: `grid@tabletop`, its larger
/// variant, `grid@shelf`, our deep shelf, the confined shelf of the later literature, and beer,
/// each on its scene `data/scenes/<name>.json`,
/// built or loaded from the disk cache by ArmSpace::load() (arm/arm_space.hpp).
///
/// Instances (deterministic in (k, seed); the same for every method):
///   - tabletop, tabletop-large: k random starts among the table poses a top grasp reaches, at
///     least 0.10 m (tabletop-large: 0.07 m) apart; goals the first k cells of a 4 x 4 grid at
///     0.11 m (tabletop-large: 4 x 8, 0.085 m across, 0.08 m deep), back row (far from the
///     robot) first;
///   - shelf, shelf-deep: k random starts among the reachable bin poses, at least 0.10 m apart;
///     goals the first k cells of the bin's grid (shelf: 2 x 6 at 0.15 m across, 0.12 m deep;
///     shelf-deep: 3 x 4 at 0.10 m), back row first, so the back-to-front order reaches every
///     goal with side grasps from the open front;
///   - shelf-confined: k random starts among the reachable area poses, at least 0.07 m apart;
///     goals the first k cells of a 3 x 6 grid (0.165 m across, 0.17 m deep), back row first;
///   - beer: 6 objects (the "beer" can and 5 cylinders) random among the reachable bin poses, at
///     least 0.10 m apart; goal: the beer at the middle of the table, every other object back at
///     its start (non-monotone whenever something blocks the beer).
/// The goal poses are added to the pool when the environment is made; an unreachable goal is an
/// Error (the scene no longer fits its benchmark).
///
/// Plans are checked by validate::PlanValidator with the scene's exact obstacles, independently
/// of the space; writeProblem() writes a world problem file that `rearrange solve` accepts.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/arm/arm_space.hpp"
#include "rearrange/bench/environment.hpp"
#include "rearrange/bench/environments.hpp"
#include "rearrange/bench/instance_generator.hpp"
#include "rearrange/trajectory/joint_trajectory.hpp"
#include "rearrange/validate/plan_validator.hpp"

namespace rearrange::bench {

/// @brief A benchmark environment of the arm (tabletop, tabletop-large, shelf, shelf-deep,
/// shelf-confined, beer):
/// its ArmSpace, its instance generator and a PlanValidator.
class ArmBenchmarkEnvironment final : public Environment {
 public:
  /// Builds (or loads) the environment `name` (one of the file comment's) from
  /// `options.dataDir/scenes/<name>.json`, with options.roadmapVertices samples (0: the roadmap's
  /// default), options.seed and options.cacheDir; progress on stderr unless options.quiet.
  /// @throws Error(UnknownName, "--env") for another name; the errors of ArmSpace::load();
  ///         Error(Unreachable, scene file) if a goal pose of the benchmark is not reachable.
  ArmBenchmarkEnvironment(const std::string& name, const EnvironmentOptions& options);

  /// The benchmark protocol on any scene file: `label` names it in reports. Its problems move
  /// objects of the scene's first object type; the goals are up to kMaxSceneGoals reachable
  /// poses of its pool taken in pool order (regions in order, grid rows from the back), each at
  /// least sceneGoalSpacing() from those before; starts are drawn from every reachable pose at
  /// the same spacing.
  /// @throws Error as the constructor above; Error(Unreachable, scenePath) when no pose is
  ///         reachable.
  ArmBenchmarkEnvironment(const std::string& label, const std::string& scenePath,
                          const EnvironmentOptions& options);

  /// Most objects of a scene file's benchmark (its goals), known before it is built.
  static constexpr int kMaxSceneGoals = 12;
  /// Metres between the goals (and the starts) of a scene file's benchmark for objects of radius
  /// `radius`: a gap of 5 cm between neighbours, room for open fingers.
  static double sceneGoalSpacing(double radius) { return 2.0 * radius + 0.05; }

  /// The object counts [least, most] the environment `name` takes, known before it is built:
  /// 1 to the cells of its goal grid; the beer's 6 alone.
  /// @throws Error(UnknownName, "--env") for another name.
  static std::pair<int, int> objectCounts(const std::string& name);

  std::string name() const override { return name_; }
  ManipulationSpace& space() override { return *space_; }
  int maxObjects() const override;
  /// @throws Error(InvalidArgument, "objects") for k out of [1, maxObjects()] (beer: k = 6
  ///         only) or when no starts could be drawn.
  Instance makeInstance(int k, std::uint64_t seed) override;
  std::optional<std::string> validate(const Instance& instance, const Plan& plan) override;
  double planDuration(const Plan& plan) const override;
  /// `instance` as a world problem of the scene (what writeProblem() writes).
  world::Problem problemOf(const Instance& instance) const;
  /// @throws Error(Io, path) when the file cannot be written.
  void writeProblem(const Instance& instance, const std::string& path) override;
  double precomputeSeconds() const override { return precomputeSeconds_; }

  ArmSpace& armSpace() { return *space_; }
  const validate::PlanValidator& validator() const { return *validator_; }
  /// The goal poses in the order instances take them (the grids), or the beer's goal.
  const std::vector<PoseId>& goalPoses() const { return goals_; }
  /// The names objects get in problem files: "c0", "c1", ... ("beer" for the beer).
  std::vector<std::string> objectNames(const Instance& instance) const;

 private:
  std::string name_;
  std::unique_ptr<ArmSpace> space_;
  std::optional<validate::PlanValidator> validator_;
  trajectory::TimingLimits timing_;  ///< the robot's limits, resolved as export resolves them
  std::vector<PoseId> goals_;
  StartSampling starts_;      ///< cylinder starts
  StartSampling beerStarts_;  ///< beer starts (beer only)
  TypeId objectType_ =
      kInvalidId;  ///< the type of the grid's objects: the cylinder, or a scene file's first type
  TypeId beer_ = kInvalidId;
  double precomputeSeconds_ = 0.0;

  /// The space of `scenePath` with the extra `poses`, its labels, validator and timing; progress
  /// as options say.
  void build(const std::string& scenePath,
             const std::vector<std::pair<TypeId, Eigen::Isometry3d>>& poses,
             const EnvironmentOptions& options);
};

}  // namespace rearrange::bench
