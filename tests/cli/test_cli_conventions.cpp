// The conventions of the `rearrange` CLI, run as a process: --version (the CMake project version
// and the build's git commit), an unknown subcommand named and the subcommands listed (exit 2),
// defaults and choices shown by --help.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "rearrange/core/version.hpp"
#include "support/cli_run.hpp"

namespace rearrange::testing {
namespace {

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const std::string kVersionLine =
    std::string("rearrange ") + kVersion + " (git " + kGitCommit + ")\n";

TEST(CliConventions, VersionPrintsTheVersionAndTheGitCommit) {
  const CliRun r = runCli("--version");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, kVersionLine);
  EXPECT_TRUE(r.err.empty()) << r.err;
  const CliRun sub = runCli("version");
  EXPECT_EQ(sub.exitCode, 0) << sub.err;
  EXPECT_EQ(sub.out, kVersionLine);
  // The version is MAJOR.MINOR.PATCH; the commit a short hash, "-dirty" after it for a tree with
  // uncommitted changes, or "unknown".
  const std::string version = kVersion, commit = kGitCommit;
  EXPECT_EQ(std::count(version.begin(), version.end(), '.'), 2) << version;
  const std::string hash = commit.substr(0, commit.rfind("-dirty"));
  EXPECT_TRUE(commit == "unknown" ||
              (hash.size() >= 7 && hash.find_first_not_of("0123456789abcdef") == std::string::npos &&
               (hash == commit || hash + "-dirty" == commit)))
      << commit;
}

TEST(CliConventions, AnUnknownSubcommandIsNamedAndTheSubcommandsListed) {
  const CliRun r = runCli("nosuch --flag");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(has(r.err, "'nosuch' is not a subcommand")) << r.err;
  for (const char* sub :
       {"bench", "solve", "validate", "roadmap", "explain", "scene", "robot", "version"})
    EXPECT_TRUE(has(r.err, sub)) << sub << " not listed: " << r.err;
  // No subcommand at all is a usage error too.
  EXPECT_EQ(runCli("").exitCode, 2);
}

TEST(CliConventions, HelpShowsDefaultsAndChoices) {
  const CliRun solve = runCli("solve --help");
  EXPECT_EQ(solve.exitCode, 0) << solve.err;
  EXPECT_TRUE(has(solve.out, "--mcr TEXT=greedy")) << solve.out;
  EXPECT_TRUE(has(solve.out, "--time-limit TEXT=60")) << solve.out;
  EXPECT_TRUE(has(solve.out, "mrs, fmrs, prm-mrs, prm-fmrs, birrt-pp, birrt-mrs, birrt-fmrs"))
      << solve.out;
  const CliRun bench = runCli("bench --help");
  EXPECT_EQ(bench.exitCode, 0) << bench.err;
  EXPECT_TRUE(
      has(bench.out, "tabletop, tabletop-large, shelf, shelf-deep, shelf-confined, beer, planar"))
      << bench.out;
  EXPECT_TRUE(has(bench.out, "--runs TEXT=15")) << bench.out;
}

}  // namespace
}  // namespace rearrange::testing
