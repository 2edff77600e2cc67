// `rearrange scene SCENE.json`: loads and validates a scene, prints its static obstacles, support
// regions, object types and grasps, solves the grasp IK of every pose-pool candidate, prints per
// region a map of where top grasps reach and where only side grasps do, and prints as the last
// line of stdout one JSON object: poses (pool candidates), reachable (candidates some grasp
// reaches), top_reachable (those a top grasp reaches), grasps_per_pose (mean grasp
// configurations of a reachable pose), seconds.

#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.hpp"
#include "numeric_options.hpp"
#include "rearrange/arm/arm_roadmap.hpp"
#include "rearrange/arm/arm_world.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/world/json_text.hpp"

namespace rearrange::cli {
namespace {

struct SceneCommandOptions {
  std::string scene;
  std::uint64_t seed = arm::ArmRoadmapOptions().seed;
  int threads = arm::ArmRoadmapOptions().threads;
};

std::string xyz(const Eigen::Vector3d& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
  return text;
}

int run(const SceneCommandOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::shared_ptr<const arm::ArmWorld> armWorld = arm::ArmWorld::load(o.scene);
  const world::Scene& scene = armWorld->scene();
  // Printed once the pool is built: a scene the pool refuses printed its listing, then failed.
  std::ostringstream listing;
  listing << "scene " << printable(scene.name.empty() ? o.scene : scene.name) << "\n";
  listing << "robot " << printable(armWorld->model().source()) << " (planning "
            << printable(armWorld->planningFile()) << ", " << armWorld->group().dof()
            << " joints)\n";
  listing << "static obstacles: " << scene.obstacles.size() << "\n";
  for (const world::StaticObstacle& ob : scene.obstacles)
    listing << "  " << printable(ob.name) << ": " << printable(geometry::shapeText(ob.shape))
              << " at " << xyz(ob.X_WS.translation()) << "\n";
  listing << "support regions: " << scene.regions.size() << "\n";
  for (const world::SupportRegion& r : scene.regions) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "  %s: centre (%.3f, %.3f) size %.3f x %.3f yaw %.3f z %.3f margin %.3f%s",
                  printable(r.name).c_str(), r.center.x(), r.center.y(), r.size.x(), r.size.y(),
                  r.yaw, r.z, r.margin, r.topGraspsAllowed ? "" : " (no top grasps)");
    listing << text << "\n";
  }
  listing << "object types: " << scene.types.size() << "\n";
  for (std::size_t t = 0; t < scene.types.size(); ++t) {
    const world::ObjectType& type = scene.types[t];
    const world::GraspSet& grasps = armWorld->graspSet(static_cast<TypeId>(t));
    char text[160];
    std::snprintf(text, sizeof text,
                  "  %s: %s, placement r %.3f h %.3f, %zu grasps, pre-grasp %.3f m",
                  printable(type.name).c_str(), printable(geometry::shapeText(type.shape)).c_str(),
                  type.radius, type.height, grasps.size(), grasps.preGraspDistance());
    listing << text << "\n";
    for (std::size_t g = 0; g < grasps.size(); ++g) {
      const world::Grasp& grasp = grasps.grasp(static_cast<GraspId>(g));
      std::snprintf(text, sizeof text, "    grasp %zu: %s at %.3f rad, TCP %s in the object frame",
                    g, grasp.kind == world::GraspKind::Side ? "side" : "top", grasp.angle,
                    xyz(grasp.X_OG.translation()).c_str());
      listing << text << "\n";
    }
  }

  arm::ArmRoadmapOptions options;
  options.seed = o.seed;
  options.threads = o.threads;
  const std::unique_ptr<arm::ArmRoadmap> pool = arm::buildArmPosePool(
      *armWorld, options,
      progressToStderr);
  std::cout << listing.str();
  std::size_t grasps = 0, topReachable = 0;
  for (const auto& perPose : pool->grasps) grasps += perPose.size();
  // Per region a map of its poses, back (largest x) row first: which grasps reach each one. Top
  // grasps pass over the neighbours; side grasps sweep the arm through them, so where only side
  // grasps reach, a cluttered surface is hard.
  for (std::size_t r = 0; r < scene.regions.size(); ++r) {
    // Cells of the pool's grid spacing (its random poses fall into them too).
    const double cellSize = scene.posePool.gridSpacing;
    std::map<long, std::map<long, char>> cells;  // -x, y in cells
    for (PoseId p = 0; p < static_cast<PoseId>(pool->pool.size()); ++p) {
      if (pool->pool.region(p) != static_cast<int>(r)) continue;
      bool top = false;
      for (const arm::GraspConfiguration& g : pool->grasps[p])
        top |= armWorld->graspSet(pool->pool.type(p)).grasp(g.grasp).kind == world::GraspKind::Top;
      topReachable += top ? 1 : 0;
      const Eigen::Vector3d xyzW = pool->pool.X_WO(p).translation();
      char& cell = cells[-std::lround(xyzW.x() / cellSize)][std::lround(xyzW.y() / cellSize)];
      if (top) {
        cell = 'T';
      } else if (cell == 0) {
        cell = 's';
      }
    }
    if (cells.empty()) continue;
    std::cout << "reachability of " << printable(scene.regions[r].name)
              << " (T: a top grasp reaches, s: side grasps only; back row first, y growing "
                 "to the right):\n";
    long minY = std::numeric_limits<long>::max(), maxY = std::numeric_limits<long>::min();
    for (const auto& [minusX, row] : cells) {
      minY = std::min(minY, row.begin()->first);
      maxY = std::max(maxY, row.rbegin()->first);
    }
    for (const auto& [minusX, row] : cells) {
      char text[64];
      std::snprintf(text, sizeof text, "  x %6.3f  ", -minusX * cellSize);
      std::string line(static_cast<std::size_t>(maxY - minY + 1), ' ');
      for (const auto& [y, cell] : row) line[static_cast<std::size_t>(y - minY)] = cell;
      std::cout << text << line << "\n";
    }
    char text[64];
    std::snprintf(text, sizeof text, "  columns from y %.3f every %.3f m\n", minY * cellSize,
                  cellSize);
    std::cout << text;
  }
  const std::size_t reachable = pool->pool.size();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const nlohmann::json out = {
      {"scene", o.scene},
      {"poses", pool->stats.candidatePoses},
      {"reachable", reachable},
      {"top_reachable", topReachable},
      {"grasps_per_pose",
       reachable > 0 ? static_cast<double>(grasps) / static_cast<double>(reachable) : 0.0},
      {"seconds", seconds},
  };
  std::cout << world::jsonText(out) << std::endl;
  return 0;
}

const CommandRegistrar registrar([](CLI::App& app) -> std::function<int()> {
  auto options = std::make_shared<SceneCommandOptions>();
  CLI::App* sub =
      app.add_subcommand("scene", "Print a scene and the reachability of its pose pool");
  sub->add_option("scene", options->scene, "Scene file (JSON)")->required();
  addInteger(*sub, "--seed", options->seed, "Seed of the grasp IK");
  addInteger(*sub, "--threads", options->threads, "Worker threads", 1, 1024);
  return [options] { return run(*options); };
});

}  // namespace
}  // namespace rearrange::cli
