// Fuzzes the scene loader (Scene::parse, the body of Scene::load) and the pose pool's additions
// on the scenes it accepts. Every input must either load or raise rearrange::Error; any other
// exception, crash, leak or undefined behaviour is a bug.
// The input is read as a file of data/scenes/, so the relative robot and mesh paths of the seeds
// resolve to the project's data.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "rearrange/core/error.hpp"
#include "rearrange/world/pose_pool.hpp"
#include "rearrange/world/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto scene = std::make_shared<const rearrange::world::Scene>(
        rearrange::world::Scene::parse(text, REARRANGE_DATA_DIR "/scenes/fuzz_input.json"));
    // What the problem loader and the pose pool ask of a loaded scene, at each region's centre
    // and corners (poses named by a problem are added to the pool one by one).
    rearrange::world::PosePool pool(scene);
    for (std::size_t t = 0; t < scene->types.size(); ++t) {
      const auto type = static_cast<rearrange::TypeId>(t);
      for (const auto& region : scene->regions)
        for (const Eigen::Vector2d& corner :
             {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(-0.5, 0.5)}) {
          const Eigen::Vector2d xy = region.toWorld(corner.cwiseProduct(region.size));
          const Eigen::Isometry3d X_WO =
              rearrange::world::makePlacement(xy.x(), xy.y(), region.z, region.yaw);
          scene->regionsUnder(type, xy);
          scene->objectsOverlap(type, X_WO, type, X_WO);
          scene->objectAabb(type, X_WO);
          try {
            pool.addPose(type, X_WO);
          } catch (const rearrange::Error&) {
          }
        }
    }
  } catch (const rearrange::Error&) {
  }
  return 0;
}
