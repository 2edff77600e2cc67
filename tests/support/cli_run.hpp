#pragma once
// Runs the `rearrange` CLI as a child process for the tests that exercise it: its exit code,
// stdout and stderr apart, and the JSON object its commands print as the last line of stdout.
// A CliProcess starts at construction, so several can run at once (cache races).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace rearrange::testing {

/// The roadmap cache shared by every CLI test (keyed by file contents, so runs of different tests
/// and builds reuse each other's environments).
inline std::string sharedCliCacheDir() {
  return (std::filesystem::temp_directory_path() / "rearrange_cli_test_cache").string();
}

struct CliRun {
  int exitCode = -1;  ///< -1 if the process did not exit normally (a crash)
  std::string out;    ///< stdout
  std::string err;    ///< stderr
};

/// `rearrange ARGUMENTS`, started at construction; wait() collects it.
class CliProcess {
 public:
  /// ARGUMENTS as one string split by the shell (test-written text only: it is shell syntax).
  explicit CliProcess(const std::string& arguments)
      : CliProcess(
            std::vector<std::string>{"/bin/sh", "-c", std::string(REARRANGE_CLI) + " " + arguments},
            true) {}
  /// ARGUMENTS as an argument vector, passed to the CLI as they are (no shell).
  explicit CliProcess(const std::vector<std::string>& arguments)
      : CliProcess(withCli(arguments), true) {}

 private:
  static std::vector<std::string> withCli(std::vector<std::string> arguments) {
    arguments.insert(arguments.begin(), REARRANGE_CLI);
    return arguments;
  }
  CliProcess(const std::vector<std::string>& argv, bool) {
    EXPECT_TRUE(std::filesystem::exists(REARRANGE_CLI))
        << "build the rearrange_cli target first: " << REARRANGE_CLI;
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    outFile_ = temporaryFile();
    errFile_ = temporaryFile();
    pid_ = ::fork();
    if (pid_ == 0) {
      if (!std::freopen(outFile_.c_str(), "w", stdout) ||
          !std::freopen(errFile_.c_str(), "w", stderr))
        ::_exit(127);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    EXPECT_GT(pid_, 0) << "cannot start " << argv.back();
  }

 public:
  ~CliProcess() {
    if (pid_ > 0) wait();
  }
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;

  /// Waits for the process to end and returns what it did.
  CliRun wait() {
    CliRun result;
    if (pid_ > 0) {
      int status = 0;
      ::waitpid(pid_, &status, 0);
      pid_ = -1;
      result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    result.out = readAndRemove(outFile_);
    result.err = readAndRemove(errFile_);
    return result;
  }

 private:
  static std::string temporaryFile() {
    std::string name =
        (std::filesystem::temp_directory_path() / "rearrange_cli_run_XXXXXX").string();
    const int fd = ::mkstemp(name.data());
    EXPECT_GE(fd, 0) << "cannot create " << name;
    if (fd >= 0) ::close(fd);
    return name;
  }
  static std::string readAndRemove(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::error_code ec;
    std::filesystem::remove(path, ec);
    return text;
  }

  std::string outFile_, errFile_;
  pid_t pid_ = -1;
};

/// Runs `rearrange ARGUMENTS` to its end.
inline CliRun runCli(const std::string& arguments) { return CliProcess(arguments).wait(); }
/// Runs `rearrange` with exactly these arguments (no shell) to its end.
inline CliRun runCli(const std::vector<std::string>& arguments) {
  return CliProcess(arguments).wait();
}

/// The last non-empty line of `out` as JSON; an empty object if it is not JSON.
inline nlohmann::json lastJsonLine(const std::string& out) {
  std::istringstream in(out);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  const nlohmann::json parsed = nlohmann::json::parse(last, nullptr, false);
  return parsed.is_discarded() ? nlohmann::json::object() : parsed;
}

}  // namespace rearrange::testing
