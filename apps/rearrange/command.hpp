#pragma once
// Subcommands register themselves here; main() parses and runs the chosen one.
// Exit codes (docs/cli.md): 0 success, 1 not solved / invalid plan, 2 bad input or usage,
// 3 a returned plan the validator rejected, 4 an internal error.

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "rearrange/core/error.hpp"
#include "rearrange/core/version.hpp"

namespace rearrange::cli {

/// "rearrange 0.1.0 (git 8c14883)": `rearrange --version` and `rearrange version`.
inline std::string versionText() {
  return std::string("rearrange ") + kVersion + " (git " + kGitCommit + ")";
}

/// Adds a subcommand to `app` and returns the function that runs it (its exit code).
using CommandSetup = std::function<std::function<int()>(CLI::App& app)>;

struct CommandRegistry {
  static std::vector<CommandSetup>& commands() {
    static std::vector<CommandSetup> list;
    return list;
  }
};

/// Static registration: `static const CommandRegistrar reg(setupFunction);` in each cmd_*.cpp.
struct CommandRegistrar {
  explicit CommandRegistrar(CommandSetup setup) {
    CommandRegistry::commands().push_back(std::move(setup));
  }
};

/// The command line as given to main() (argv[0] first).
std::vector<std::string>& commandLine();

/// The data directory (robots, scenes, problems): $REARRANGE_DATA_DIR, else the source tree's.
std::string dataDir();

/// Adds `--cache-dir` to `command`: every command that builds or reads an environment takes it,
/// with the default of arm::RoadmapCache::defaultDirectory().
inline CLI::Option* addCacheDirOption(CLI::App& command, std::string& directory) {
  return command.add_option("--cache-dir", directory,
                            "Environment cache folder (default $XDG_CACHE_HOME/rearrange, else "
                            "~/.cache/rearrange, else ./.rearrange-cache)");
}

/// The progress log of every command (arm::ProgressLog): each line to stderr, escaped.
inline void progressToStderr(const std::string& line) { std::cerr << printable(line) << std::endl; }

}  // namespace rearrange::cli
