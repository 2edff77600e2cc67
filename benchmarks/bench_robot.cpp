// Kinematics kernels of the SDA10F left-arm planning group: forward kinematics (tip, every moving
// link, tip with Jacobian) and inverse kinematics of random reachable TCP poses.

#include <benchmark/benchmark.h>

#include "rearrange/robot/inverse_kinematics.hpp"
#include "rearrange/robot/robot_setup.hpp"

namespace {

using namespace rearrange;

const robot::RobotSetup& setup() {
  static const robot::RobotSetup s =
      robot::RobotSetup::load(std::string(REARRANGE_DATA_DIR) + "/robots/sda10f.planning.json");
  return s;
}

std::vector<robot::GroupConfiguration> configurations(int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<robot::GroupConfiguration> qs;
  for (int i = 0; i < n; ++i) qs.push_back(setup().group->sample(rng));
  return qs;
}

void BM_TipPose(benchmark::State& state) {
  const auto qs = configurations(1024, 1);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(setup().group->tipPose(qs[i++ & 1023].data()));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TipPose);

void BM_MovingLinkPoses(benchmark::State& state) {
  const auto qs = configurations(1024, 2);
  std::vector<Eigen::Isometry3d> poses(setup().group->movingLinks().size());
  std::size_t i = 0;
  for (auto _ : state) {
    setup().group->movingLinkPoses(qs[i++ & 1023].data(), poses.data());
    benchmark::DoNotOptimize(poses.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MovingLinkPoses);

void BM_TipPoseAndJacobian(benchmark::State& state) {
  const auto qs = configurations(1024, 3);
  Eigen::Isometry3d X;
  robot::Jacobian J;
  std::size_t i = 0;
  for (auto _ : state) {
    setup().group->tipPoseAndJacobian(qs[i++ & 1023].data(), X, J);
    benchmark::DoNotOptimize(J.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TipPoseAndJacobian);

/// One IK solve (first solution, random restarts) per iteration, over 1000 random reachable poses.
void BM_SolveIk(benchmark::State& state) {
  const auto qs = configurations(1000, 4);
  std::vector<Eigen::Isometry3d> targets;
  for (const auto& q : qs) targets.push_back(setup().group->tipPose(q));
  Rng rng(5);
  std::size_t i = 0, solved = 0;
  for (auto _ : state)
    solved += !robot::solveIk(*setup().group, targets[i++ % targets.size()], rng).empty();
  state.SetItemsProcessed(state.iterations());
  state.counters["success"] = static_cast<double>(solved) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SolveIk)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
