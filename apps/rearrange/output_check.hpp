#pragma once
// The rule that an output never replaces an input of the same command (`solve P --out P`,
// `export ... --out PLAN`, `solve P --out` P's scene or robot files, `bench merge D --out D`):
// writeFileAtomically() would put the result in the input's place.

#include <sys/stat.h>

#include <string>
#include <vector>

#include "rearrange/core/error.hpp"
#include "rearrange/robot/joint_limits.hpp"
#include "rearrange/robot/robot_model.hpp"
#include "rearrange/world/scene.hpp"

namespace rearrange::cli {

/// Refuses `output` when it is the same file as one of `inputs` (the same inode: a symbolic
/// link or another name of it included). Inputs that are empty or do not exist are skipped.
/// @throws Error(ErrorKind::InvalidArgument, option, reason) naming both paths.
inline void checkOutputIsNoInput(const std::string& option, const std::string& output,
                                 const std::vector<std::string>& inputs) {
  struct stat out {};
  if (output.empty() || ::stat(output.c_str(), &out) != 0) return;
  for (const std::string& input : inputs) {
    struct stat in {};
    if (!input.empty() && ::stat(input.c_str(), &in) == 0 && in.st_dev == out.st_dev &&
        in.st_ino == out.st_ino)
      throw Error(ErrorKind::InvalidArgument, option,
                  "'" + output + "' is the input " + (S_ISDIR(in.st_mode) ? "folder" : "file") +
                      " '" + input + "', which the output would replace; write elsewhere");
  }
}

/// The files `scene` reads: the scene file, its URDF, planning file and joint_limits.yaml, and
/// its mesh files with every file they read (an OBJ's materials).
inline std::vector<std::string> sceneInputFiles(const world::Scene& scene) {
  std::vector<std::string> files = {scene.source, scene.robot.urdf, scene.robot.planning,
                                    scene.robot.jointLimits.empty()
                                        ? robot::jointLimitsYamlPath(scene.robot.planning)
                                        : scene.robot.jointLimits};
  const auto addMesh = [&](const geometry::Shape& shape) {
    if (shape.mesh) files.insert(files.end(), shape.mesh->files.begin(), shape.mesh->files.end());
  };
  for (const world::StaticObstacle& obstacle : scene.obstacles) {
    files.push_back(obstacle.meshFile);
    addMesh(obstacle.shape);
  }
  for (const world::ObjectType& type : scene.types) {
    files.push_back(type.meshFile);
    addMesh(type.shape);
  }
  return files;
}

/// The files `model` was read from: its URDF, the package.xml files its package search read and
/// every file its collision meshes read.
inline std::vector<std::string> robotInputFiles(const robot::RobotModel& model) {
  std::vector<std::string> files = {model.source()};
  files.insert(files.end(), model.packageFiles().begin(), model.packageFiles().end());
  for (const robot::Link& link : model.links())
    for (const geometry::PlacedShape& placed : link.collision)
      if (placed.shape.mesh)
        files.insert(files.end(), placed.shape.mesh->files.begin(), placed.shape.mesh->files.end());
  return files;
}

}  // namespace rearrange::cli
