#pragma once
/// @file
/// A benchmark environment: a manipulation space, the instances the benchmark draws in it, and an
/// independent validator of plans. ArmBenchmarkEnvironment (tabletop, shelf, beer) and
/// PlanarBenchmarkEnvironment (a disc gripper, for fast tests of the whole pipeline) implement it.

#include <cstdint>
#include <optional>
#include <string>

#include "rearrange/core/instance.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/space/manipulation_space.hpp"

namespace rearrange::bench {

/// @brief A benchmark environment: a manipulation space, the instances drawn in it and a validator
/// of plans.
class Environment {
 public:
  virtual ~Environment() = default;

  /// "tabletop", "shelf", "beer", "planar".
  virtual std::string name() const = 0;
  /// The space every method of this environment plans in.
  virtual ManipulationSpace& space() = 0;
  /// The largest k this environment can pose.
  virtual int maxObjects() const = 0;
  /// The instance with k objects drawn from `seed` (deterministic in (k, seed); every method is
  /// run on the same instance). @throws Error (InvalidArgument) if k is out of range.
  virtual Instance makeInstance(int k, std::uint64_t seed) = 0;
  /// nullopt if `plan` takes instance.start to instance.goal validly, else the first violation.
  /// Uses nothing of the planners' state.
  virtual std::optional<std::string> validate(const Instance& instance, const Plan& plan) = 0;
  /// Seconds of robot motion of `plan`, timed as `rearrange export` times it (within the
  /// velocity and acceleration limits); 0 for an environment without a robot.
  virtual double planDuration(const Plan& plan) const = 0;
  /// Writes `instance` as a problem file that `rearrange solve` accepts (atomically; a symbolic
  /// link at `path` is replaced, not followed: the files go into a folder the benchmark fills).
  virtual void writeProblem(const Instance& instance, const std::string& path) = 0;
  /// Wall time spent building (or loading) the environment: roadmap, grasps, labels.
  virtual double precomputeSeconds() const = 0;
};

}  // namespace rearrange::bench
