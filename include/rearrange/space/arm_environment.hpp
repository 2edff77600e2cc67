#pragma once
/// @file
/// Turning a scene file into a ready ArmSpace: the setup (scene, robot, checkers, grasp sets),
/// then the roadmap (pose pool, grasp IK, C-space roadmap) loaded from the disk cache or built and
/// saved there, then the extra poses of the options, then the labels saved in the cache, and
/// optionally every edge's labels precomputed and saved back.
///
/// The cache (roadmap/roadmap_cache.hpp) is keyed by the scene, robot and mesh files' contents
/// and every option that changes the result; a missing, corrupt or mismatched file is reported
/// through the log (on stderr when no log is given) and the environment is rebuilt.

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/roadmap/arm_roadmap.hpp"
#include "rearrange/roadmap/arm_setup.hpp"
#include "rearrange/space/arm_space.hpp"

namespace rearrange {

/// What loadArmSpace() builds: setup, roadmap and cache options, the extra poses to add, whether to
/// precompute every label.
struct ArmEnvironmentOptions {
  roadmap::ArmSetupOptions setup;
  roadmap::ArmRoadmapOptions roadmap;
  bool useCache = true;
  /// Cache directory; empty: roadmap::RoadmapCache::defaultDirectory().
  std::string cacheDirectory;
  /// Precompute the transit labels of every edge (and save them to the cache).
  bool precomputeTransitLabels = false;
  /// Precompute the transfer labels of every edge in every (type, grasp) too.
  bool precomputeTransferLabels = false;
  /// Poses added to the pool right after the roadmap, before labels are loaded or precomputed
  /// (a benchmark's goals): their labels are part of the environment's label cache, in a file
  /// keyed by them too. Each must be reachable (ArmSpace::addPose()).
  std::vector<std::pair<TypeId, Eigen::Isometry3d>> poses;
  /// Progress lines (building, loading, cache reports); null: cache reports go to stderr only.
  roadmap::ProgressLog log;
};

/// The ArmSpace of the scene at `scenePath` (see the file comment). Its info() tells whether the
/// roadmap came from the cache and how long building or loading took.
/// A cache directory that cannot be written is warned about once and otherwise ignored.
/// @throws Error as roadmap::ArmSetup::load() and roadmap::buildArmRoadmap() do.
std::unique_ptr<ArmSpace> loadArmSpace(const std::string& scenePath,
                                       const ArmEnvironmentOptions& options = {});

}  // namespace rearrange
