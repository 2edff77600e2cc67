// `rearrange version`: prints the library version.
#include <iostream>

#include "command.hpp"
#include "rearrange/core/version.hpp"

namespace rearrange::cli {
namespace {

const CommandRegistrar registrar([](CLI::App& app) -> std::function<int()> {
  app.add_subcommand("version", "Print the version");
  return [] {
    std::cout << "rearrange " << kVersion << "\n";
    return 0;
  };
});

}  // namespace
}  // namespace rearrange::cli
