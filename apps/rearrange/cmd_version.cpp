// `rearrange version` (as `rearrange --version`): prints the version and the git commit.
#include <iostream>

#include "command.hpp"

namespace rearrange::cli {
namespace {

const CommandRegistrar registrar([](CLI::App& app) -> std::function<int()> {
  app.add_subcommand("version", "Print the version and git commit (as --version)");
  return [] {
    std::cout << versionText() << "\n";
    return 0;
  };
});

}  // namespace
}  // namespace rearrange::cli
