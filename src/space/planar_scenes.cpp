// The planar test scenes (space/planar_scenes.hpp): the corridor swap and cycle, the open and
// the cluttered field.

#include "rearrange/space/planar_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "rearrange/core/error.hpp"
#include "rearrange/core/rng.hpp"

namespace rearrange {

using Vec2 = Eigen::Vector2d;

PlanarProblem planarCorridorCycle(int objects) {
  if (objects < 2)
    throw Error(ErrorKind::InvalidArgument, "planar scene",
                "a corridor cycle needs >= 2 objects, got " + std::to_string(objects));
  PlanarProblem problem;
  PlanarScene& s = problem.scene;
  // A corridor 0.12 m wide along y = 0.5 from x = 1.2 to the world's end, 0.3 m per slot.
  const double end = 1.4 + 0.3 * objects;
  s.bounds = {0.0, 0.0, end, 1.0};
  s.obstacles = {{1.2, 0.0, end, 0.44}, {1.2, 0.56, end, 1.0}};
  s.typeRadii = {0.05};
  s.options.gripperRadius = 0.04;
  s.options.clearance = 0.01;
  s.options.retreat = 0.05;
  s.options.grasps = 4;
  s.options.gridSpacing = 0.05;
  s.home = Vec2(0.1, 0.5);
  for (int slot = 0; slot < objects; ++slot)
    s.poses.push_back({0, end - 0.15 - 0.3 * slot, 0.5});  // slot 0 deepest, the last the mouth
  for (double x : {0.3, 0.5, 0.7, 0.9})
    for (double y : {0.2, 0.4, 0.6, 0.8}) s.poses.push_back({0, x, y});
  std::vector<PoseId> start, goal;
  for (int o = 0; o < objects; ++o) {
    start.push_back(o);
    goal.push_back((o + 1) % objects);
  }
  problem.instance.objectTypes.assign(objects, 0);
  problem.instance.start = Arrangement(start);
  problem.instance.goal = Arrangement(goal);
  return problem;
}

PlanarProblem planarCorridorSwap() { return planarCorridorCycle(2); }

namespace {

/// A valid, reachable position for an object of `type` at least `spacing` plus the radii away
/// from every pose of `placed`; nullopt after `attempts` failed draws.
std::optional<PlanarPose> drawPose(const PlanarSpace& space, TypeId type,
                                   const std::vector<PlanarPose>& placed, double spacing,
                                   int attempts, Rng& rng) {
  const PlanarRect& b = space.scene().bounds;
  const double r = space.radius(type);
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const PlanarPose p{type, rng.uniform(b.xmin + r, b.xmax - r),
                       rng.uniform(b.ymin + r, b.ymax - r)};
    bool apart = true;
    for (const PlanarPose& q : placed)
      apart &= std::hypot(p.x - q.x, p.y - q.y) >= r + space.radius(q.type) + spacing;
    if (apart && space.reachable(p)) return p;
  }
  return std::nullopt;
}

/// k objects of `types` (cycled) at random starts and goals: starts pairwise apart, goals
/// pairwise apart, and each object's move from start to goal possible when the others are out
/// of the way. Buffers every bufferStep for each type.
PlanarProblem randomField(PlanarScene scene, int objects, const std::vector<TypeId>& types,
                          double spacing, double bufferStep, std::uint64_t seed) {
  if (objects < 1)
    throw Error(ErrorKind::InvalidArgument, "planar scene",
                "objects must be >= 1, got " + std::to_string(objects));
  Rng rng(seed);
  PlanarSpace probe(scene);
  std::vector<PlanarPose> starts, goals;
  for (int o = 0; o < objects; ++o) {
    const TypeId type = types[static_cast<std::size_t>(o) % types.size()];
    bool placed = false;
    for (int attempt = 0; attempt < 50 && !placed; ++attempt) {
      const std::optional<PlanarPose> start = drawPose(probe, type, starts, spacing, 2000, rng);
      const std::optional<PlanarPose> goal = drawPose(probe, type, goals, spacing, 2000, rng);
      if (!start || !goal) break;
      const PoseId from = probe.addPose(*start), to = probe.addPose(*goal);
      placed = probe.findMove(MoveQuery{o, from, to, {}, {}}, Termination::never()).found;
      if (placed) {
        starts.push_back(*start);
        goals.push_back(*goal);
      }
    }
    if (!placed)
      throw Error(ErrorKind::InvalidArgument, "planar scene",
                  std::to_string(objects) + " objects do not fit");
  }
  PlanarProblem problem;
  std::vector<PoseId> start, goal;
  for (const PlanarPose& p : starts) {
    start.push_back(static_cast<PoseId>(scene.poses.size()));
    problem.instance.objectTypes.push_back(p.type);
    scene.poses.push_back(p);
  }
  for (const PlanarPose& p : goals) {
    goal.push_back(static_cast<PoseId>(scene.poses.size()));
    scene.poses.push_back(p);
  }
  const PlanarRect& b = scene.bounds;
  for (double x = b.xmin + bufferStep / 2; x < b.xmax; x += bufferStep)
    for (double y = b.ymin + bufferStep / 2; y < b.ymax; y += bufferStep)
      for (TypeId t : types)
        if (probe.reachable({t, x, y})) scene.poses.push_back({t, x, y});
  problem.instance.start = Arrangement(start);
  problem.instance.goal = Arrangement(goal);
  problem.scene = std::move(scene);
  return problem;
}

}  // namespace

PlanarProblem planarOpenField(int objects, std::uint64_t seed) {
  PlanarScene scene;
  scene.bounds = {0.0, 0.0, 1.0, 1.0};
  scene.typeRadii = {0.04};
  scene.home = Vec2(0.04, 0.04);
  scene.options.gripperRadius = 0.03;
  scene.options.gridSpacing = 0.05;
  return randomField(std::move(scene), objects, {0}, 0.02, 0.2, seed);
}

PlanarProblem planarClutteredField(int objects, std::uint64_t seed) {
  PlanarScene scene;
  scene.bounds = {0.0, 0.0, 1.0, 1.0};
  scene.obstacles = {{0.30, 0.30, 0.40, 0.55},
                     {0.60, 0.60, 0.75, 0.70},
                     {0.55, 0.12, 0.70, 0.22},
                     {0.12, 0.70, 0.22, 0.85}};
  scene.typeRadii = {0.04, 0.055};
  scene.home = Vec2(0.04, 0.04);
  scene.options.gripperRadius = 0.03;
  scene.options.gridSpacing = 0.04;
  return randomField(std::move(scene), objects, {0, 1}, 0.005, 0.16, seed);
}

}  // namespace rearrange
