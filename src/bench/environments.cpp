#include "rearrange/bench/environments.hpp"

#include "rearrange/bench/arm_benchmark_environment.hpp"
#include "rearrange/bench/planar_benchmark_environment.hpp"
#include "rearrange/core/error.hpp"

namespace rearrange::bench {

const std::vector<std::string>& environmentNames() {
  static const std::vector<std::string> names = {
      "tabletop", "tabletop-large", "shelf", "shelf-deep", "shelf-confined", "beer", "planar"};
  return names;
}

std::vector<int> defaultObjectCounts(const std::string& name) {
  if (name == "tabletop" || name == "planar") return {2, 4, 6, 8, 10, 12, 14, 16};
  if (name == "tabletop-large") return {16, 20, 24, 28, 32};
  if (name == "shelf" || name == "shelf-deep") return {2, 4, 6, 8, 10, 12};
  if (name == "shelf-confined") return {8, 10, 12, 14, 16};
  if (name == "beer") return {6};
  throw Error(ErrorKind::UnknownName, "--env",
              "'" + name + "' is not an environment; choose " + joinedNames(environmentNames()));
}

void checkObjectCounts(const std::string& name, const std::vector<int>& counts) {
  defaultObjectCounts(name);  // rejects unknown names with the list of valid ones
  const auto [least, most] = name == "planar"
                                 ? std::make_pair(1, PlanarBenchmarkEnvironment::kGoals)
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
  defaultObjectCounts(name);  // rejects unknown names with the list of valid ones
  if (name == "planar") return std::make_unique<PlanarBenchmarkEnvironment>();
  return std::make_unique<ArmBenchmarkEnvironment>(name, options);
}

}  // namespace rearrange::bench
