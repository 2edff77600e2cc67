#pragma once
/// @file
/// The planar benchmark environment: `grid@tabletop`'s protocol (random starts, a grid of goals)
/// with a disc gripper in a 1 m square, on PlanarSpace. Exact labels and a fast, independent plan
/// check make it the environment for testing the benchmark pipeline and for comparing methods
/// at many more objects than the arm allows.

#include <memory>

#include "rearrange/bench/environment.hpp"
#include "rearrange/bench/instance_generator.hpp"
#include "rearrange/space/planar_space.hpp"

namespace rearrange::bench {

/// @brief A benchmark environment of the planar disc gripper, for fast pipeline tests and large k.
class PlanarBenchmarkEnvironment final : public Environment {
 public:
  /// Builds the space (a 0.05 m grid roadmap, a pool of grid poses, the goal grid).
  PlanarBenchmarkEnvironment();

  /// The cells of the goal grid: the most objects an instance has.
  static constexpr int kGoals = 16;

  std::string name() const override { return "planar"; }
  ManipulationSpace& space() override { return *space_; }
  int maxObjects() const override { return kGoals; }
  Instance makeInstance(int k, std::uint64_t seed) override;
  std::optional<std::string> validate(const Instance& instance, const Plan& plan) override {
    return space_->checkPlan(instance, plan);
  }
  /// A disc gripper has no joint limits to time it by.
  double planDuration(const Plan&) const override { return 0.0; }
  /// @throws Error (InvalidArgument): planar instances have no problem-file format.
  void writeProblem(const Instance& instance, const std::string& path) override;
  double precomputeSeconds() const override { return precomputeSeconds_; }

 private:
  std::unique_ptr<PlanarSpace> space_;
  std::vector<PoseId> goalGrid_;
  StartSampling starts_;
  double precomputeSeconds_ = 0.0;
};

}  // namespace rearrange::bench
