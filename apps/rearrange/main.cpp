// rearrange: the command-line tool. Subcommands live in cmd_*.cpp and register themselves.

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "rearrange/core/error.hpp"

namespace rearrange::cli {

std::vector<std::string>& commandLine() {
  static std::vector<std::string> args;
  return args;
}

std::string dataDir() {
  if (const char* env = std::getenv("REARRANGE_DATA_DIR")) return env;
  // An installed binary finds its data beside it: <prefix>/bin/rearrange, <prefix>/share/rearrange/data.
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "rearrange" / "data";
    if (std::filesystem::is_directory(installed / "scenes", ec)) return installed.string();
  }
  return REARRANGE_DATA_DIR;
}

}  // namespace rearrange::cli

int main(int argc, char** argv) {
  CLI::App app{"rearrange: multi-object rearrangement planning for a robot arm (mRS, fmRS, Bi-RRT, PRM)"};
  app.require_subcommand(1);
  rearrange::cli::commandLine().assign(argv, argv + argc);
  std::vector<std::pair<CLI::App*, std::function<int()>>> runners;
  for (const auto& setup : rearrange::cli::CommandRegistry::commands()) {
    const std::size_t before = app.get_subcommands({}).size();
    auto run = setup(app);
    auto subs = app.get_subcommands({});
    if (subs.size() > before) runners.emplace_back(subs.back(), std::move(run));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const rearrange::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 4;
  }
  return 2;
}
