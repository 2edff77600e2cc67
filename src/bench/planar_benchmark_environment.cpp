#include "rearrange/bench/planar_benchmark_environment.hpp"

#include <chrono>
#include <cmath>

#include "rearrange/core/error.hpp"

namespace rearrange::bench {
namespace {

constexpr double kObjectRadius = 0.035;
constexpr double kGoalSpacing = 0.10;  // centre to centre: 3 cm gaps, the gripper (6 cm) cannot pass
constexpr int kGoalRows = 4;
constexpr int kGoalColumns = 4;
static_assert(kGoalRows * kGoalColumns == PlanarBenchmarkEnvironment::kGoals);

}  // namespace

PlanarBenchmarkEnvironment::PlanarBenchmarkEnvironment() {
  const auto t0 = std::chrono::steady_clock::now();
  PlanarScene scene;
  scene.bounds = {0.0, 0.0, 1.0, 1.0};
  scene.typeRadii = {kObjectRadius};
  scene.home = {0.04, 0.04};
  // The goal grid, centred in the upper half, back rows first so that goal i fills row-major.
  std::vector<PlanarPose> goals;
  for (int r = 0; r < kGoalRows; ++r)
    for (int c = 0; c < kGoalColumns; ++c)
      goals.push_back({0, 0.5 + (c - 1.5) * kGoalSpacing, 0.85 - r * kGoalSpacing});
  // Start and buffer poses on a 0.09 m lattice avoiding the home corner.
  std::vector<PlanarPose> lattice;
  for (double x = 0.06; x < 0.95; x += 0.09)
    for (double y = 0.06; y < 0.95; y += 0.09)
      if (std::hypot(x - scene.home.x(), y - scene.home.y()) > 0.15) lattice.push_back({0, x, y});
  scene.poses = goals;
  scene.poses.insert(scene.poses.end(), lattice.begin(), lattice.end());
  space_ = std::make_unique<PlanarSpace>(scene);
  space_->graph().prepareDistanceBounds();  // part of the build, not of the first run
  for (PoseId p = 0; p < static_cast<PoseId>(goals.size()); ++p) goalGrid_.push_back(p);
  for (PoseId p : space_->reachablePoses(0))
    if (p >= static_cast<PoseId>(goals.size())) starts_.candidates.push_back(p);
  starts_.minSpacing = 0.09;
  precomputeSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Instance PlanarBenchmarkEnvironment::makeInstance(int k, std::uint64_t seed) {
  return gridInstance(*space_, 0, goalGrid_, starts_, k, seed);
}

void PlanarBenchmarkEnvironment::writeProblem(const Instance&, const std::string& path) {
  throw Error(ErrorKind::InvalidArgument, path,
              "the planar environment has no problem-file format; --emit-problems needs an arm environment");
}

}  // namespace rearrange::bench
