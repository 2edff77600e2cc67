// ArmSpace::load (arm/arm_space.hpp): a scene file to a ready ArmSpace through the roadmap
// cache.

#include "rearrange/arm/arm_space.hpp"

#include <chrono>
#include <iostream>
#include <optional>

#include "rearrange/arm/roadmap_cache.hpp"

namespace rearrange {

std::unique_ptr<ArmSpace> ArmSpace::load(const std::string& scenePath,
                                         const ArmSpaceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const arm::ProgressLog log = options.log;
  const arm::ProgressLog report =
      log ? log : arm::ProgressLog([](const std::string& line) { std::cerr << line << "\n"; });
  auto say = [&](const std::string& line) {
    if (log) log(line);
  };

  std::shared_ptr<const arm::ArmWorld> armWorld = arm::ArmWorld::load(scenePath, options.world);
  std::optional<arm::RoadmapCache> cache;
  std::unique_ptr<arm::ArmRoadmap> built;
  bool fromCache = false;
  if (options.useCache) {
    const std::string directory = options.cacheDirectory.empty()
                                      ? arm::RoadmapCache::defaultDirectory()
                                      : options.cacheDirectory;
    cache.emplace(directory, arm::RoadmapCache::environmentKey(*armWorld, options.roadmap), report);
    built = cache->loadRoadmap(*armWorld);
    fromCache = built != nullptr;
    if (fromCache) say("cache: loaded " + cache->roadmapPath());
  }
  if (!built) {
    built = arm::buildArmRoadmap(*armWorld, options.roadmap, log);
    if (cache && cache->saveRoadmap(*built)) say("cache: saved " + cache->roadmapPath());
  }

  const auto builtPoses = static_cast<PoseId>(built->pool.size());
  auto space = std::make_unique<ArmSpace>(armWorld, std::move(built), options.roadmap);
  for (const auto& [type, X_WO] : options.poses) space->addPose(type, X_WO);
  if (cache)
    space->setLabelCache(arm::RoadmapCache(
        cache->directory(),
        arm::RoadmapCache::labelsKey(cache->key(), space->posePool(), builtPoses), report));
  ArmSpaceInfo& info = space->info_;
  info.fromCache = fromCache;
  info.cacheFile = cache ? cache->roadmapPath() : std::string();
  info.labelsLoaded = space->loadLabels();
  if (info.labelsLoaded > 0)
    say("cache: loaded " + std::to_string(info.labelsLoaded) + " label entries");
  info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return space;
}

}  // namespace rearrange
