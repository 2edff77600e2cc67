#include "rearrange/bench/environments.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "rearrange/bench/arm_benchmark_environment.hpp"
#include "rearrange/bench/planar_benchmark_environment.hpp"
#include "rearrange/core/error.hpp"

namespace rearrange::bench {

const std::vector<std::string>& environmentNames() {
  static const std::vector<std::string> names = {
      "tabletop", "tabletop-large", "shelf", "shelf-deep", "shelf-confined", "beer", "planar"};
  return names;
}

bool isSceneFile(const std::string& item) {
  return item.size() > 5 && item.compare(item.size() - 5, 5, ".json") == 0;
}

bool isSceneLabel(const std::string& label) {
  const auto& names = environmentNames();
  return !label.empty() && std::find(names.begin(), names.end(), label) == names.end() &&
         std::all_of(label.begin(), label.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
         });
}

std::string sceneEnvironmentLabel(const std::string& path) {
  const std::string label = std::filesystem::path(path).stem().string();
  const auto& names = environmentNames();
  if (std::find(names.begin(), names.end(), label) != names.end())
    throw Error(ErrorKind::InvalidArgument, "--env",
                "scene file '" + path + "' would run under the name '" + label +
                    "' of a named environment; rename the file");
  if (!isSceneLabel(label))
    throw Error(ErrorKind::InvalidArgument, "--env",
                "scene file '" + path + "': its name '" + label +
                    "' names the report files; use letters, digits, '-' and '_'");
  return label;
}

std::vector<int> defaultObjectCounts(const std::string& name, const EnvironmentOptions& options) {
  if (options.sceneFiles.count(name)) return {2, 4};
  if (name == "tabletop" || name == "planar") return {2, 4, 6, 8, 10, 12, 14, 16};
  if (name == "tabletop-large") return {16, 20, 24, 28, 32};
  if (name == "shelf" || name == "shelf-deep") return {2, 4, 6, 8, 10, 12};
  if (name == "shelf-confined") return {8, 10, 12, 14, 16};
  if (name == "beer") return {6};
  throw Error(ErrorKind::UnknownName, "--env",
              "'" + name + "' is not an environment; choose " + joinedNames(environmentNames()));
}

void checkObjectCounts(const std::string& name, const std::vector<int>& counts,
                       const EnvironmentOptions& options) {
  defaultObjectCounts(name, options);  // rejects unknown names with the list of valid ones
  const auto [least, most] =
      name == "planar"                 ? std::make_pair(1, PlanarBenchmarkEnvironment::kGoals)
      : options.sceneFiles.count(name) ? std::make_pair(1, ArmBenchmarkEnvironment::kMaxSceneGoals)
                                       : ArmBenchmarkEnvironment::objectCounts(name);
  for (int k : counts)
    if (k < least || k > most)
      throw Error(ErrorKind::InvalidArgument, "--objects",
                  "k = " + std::to_string(k) + " is out of range for " + name + " (" +
                      (least == most ? std::to_string(least) + " objects only"
                                     : std::to_string(least) + ".." + std::to_string(most)) +
                      ")");
}

std::unique_ptr<Environment> makeEnvironment(const std::string& name,
                                             const EnvironmentOptions& options) {
  if (const auto scene = options.sceneFiles.find(name); scene != options.sceneFiles.end())
    return std::make_unique<ArmBenchmarkEnvironment>(name, scene->second, options);
  defaultObjectCounts(name);  // rejects unknown names with the list of valid ones
  if (name == "planar") return std::make_unique<PlanarBenchmarkEnvironment>();
  return std::make_unique<ArmBenchmarkEnvironment>(name, options);
}

}  // namespace rearrange::bench
