#pragma once
// The shard processes of `bench --jobs J`: their output folders OUT/shards/<i>, starting them and
// passing a stop on to them. Each shard is this command on one shard (`--shard I/J`), tied to the
// bench that started it (process.hpp): it dies with it and is signalled by it alone.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "folder_lock.hpp"
#include "process.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"

namespace rearrange::cli {

namespace fs = std::filesystem;

// Set by a stop signal (kStopSignals: SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2,
// SIGALRM) or by a failure after the runs began: no further run starts, and the reports of the
// finished runs are written. The signal also goes on to the shard processes, as SIGTERM, which
// stop the same way. A second Ctrl-C (SIGINT) or Ctrl-\ (SIGQUIT) ends the process at once
// (SA_RESETHAND); the others never do: `timeout`, job schedulers and service managers send
// SIGTERM to the process and again to its group, and the copy must not lose the reports (SIGKILL
// ends at once). SIGHUP (the terminal closed) and the signals whose default ended the process
// (SIGUSR2 left the folder and its lock) are stops as SIGTERM is.
// Before the runs (`stopEndsAtOnceSaying` set: the environments are prepared, or a merge is under
// way) there is nothing to write: a stop ends the process at once, saying so, and removes the
// output folder it made if still empty and its lock file, as a failure does (the build does not
// look at the flag, and took minutes).
inline std::atomic<bool> stopRequested{false};
inline std::atomic<const char*> stopEndsAtOnceSaying{nullptr};
inline volatile std::sig_atomic_t stopSignal = 0;
inline std::array<pid_t, 64> shardPids{};  // --jobs is at most 64
inline std::array<std::atomic<bool>, 64> shardStopped{};
inline std::atomic<int> shardCount{0};

// Passes SIGTERM on to shard `i` once: a second one would end it before it writes its reports.
inline void stopShard(int i) {
  const auto at = static_cast<std::size_t>(i);
  if (!shardStopped[at].exchange(true)) ::kill(shardPids[at], SIGTERM);
}

extern "C" inline void onStopSignal(int signal) {
  stopSignal = signal;
  stopRequested = true;
  // Async-signal-safe: write(), the system calls of FolderLock::releaseAtExit() and _exit() only.
  if (const char* tail = stopEndsAtOnceSaying.load()) {
    const char head[] = "interrupted (signal ";
    char digits[2] = {static_cast<char>('0' + signal / 10 % 10),
                      static_cast<char>('0' + signal % 10)};
    const bool one = signal < 10;
    ssize_t ignored = ::write(2, head, sizeof head - 1);
    ignored = ::write(2, digits + (one ? 1 : 0), one ? 1 : 2);
    ignored = ::write(2, tail, std::strlen(tail));
    (void)ignored;
    FolderLock::releaseAtExit();
    ::_exit(128 + signal);
  }
  for (int i = 0; i < shardCount; ++i) stopShard(i);
}

// Installs the stop handler; until `stopEndsAtOnceSaying` is cleared, a stop ends the process at
// once with `atOnce` ("interrupted (signal N)" and `atOnce`, e.g. ") while ...\n").
inline void stopOnSignals(const char* atOnce) {
  stopEndsAtOnceSaying = atOnce;
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  for (int signal : kStopSignals) {
    action.sa_flags = signal == SIGINT || signal == SIGQUIT ? SA_RESETHAND : 0;
    ::sigaction(signal, &action, nullptr);
  }
}

// Gives the stop signals their default actions back (main() installs the handler for every
// command until its arguments are read; only bench keeps it).
inline void defaultStopActions() {
  for (int signal : kStopSignals) std::signal(signal, SIG_DFL);
}

// A folder bench fills inside --out (views, shards, shards/<i>) is made a directory: a symbolic
// link put there is replaced, not followed (the user named --out, not the link).
inline void makeFolderInside(const fs::path& folder) {
  std::error_code ignored, ec;
  if (fs::is_symlink(fs::symlink_status(folder, ignored))) fs::remove(folder, ignored);
  fs::create_directories(folder, ec);
  if (ec)
    throw Error(ErrorKind::Io, folder.string(), "cannot create the directory: " + ec.message());
}

// Removes `what`, a file an earlier bench left where this one writes (nothing if none is there).
inline void removeEarlierOutput(const std::string& what) {
  std::error_code ec;
  if (!fs::remove(what, ec) && ec)
    throw Error(ErrorKind::Io, what, "cannot remove the output of an earlier run: " + ec.message());
}

// OUT/shards/<i>, the output folder of shard i.
inline std::string shardFolder(const std::string& out, int i) {
  return (fs::path(out) / "shards" / std::to_string(i)).string();
}

// Runs `jobs` copies of this command, each on one shard, and waits for them all: the wait status
// of each (waitForStatus()).
inline std::vector<int> runShards(const std::vector<std::string>& baseArgs, int jobs,
                                  const std::string& out) {
  // This very executable, even if its file was replaced (rebuilt) since it started.
  const std::string self = "/proc/self/exe";
  makeFolderInside(fs::path(out) / "shards");
  std::vector<pid_t> children;
  for (int i = 0; i < jobs; ++i) {
    makeFolderInside(shardFolder(out, i));
    // A report an earlier benchmark left there is not this one's: a shard stopped before it
    // writes its own is merged as none.
    removeEarlierOutput((fs::path(shardFolder(out, i)) / "runs.json").string());
    std::vector<std::string> args = baseArgs;
    args.front() = self;
    args.insert(args.end(), {"--shard", std::to_string(i) + "/" + std::to_string(jobs), "--out",
                             shardFolder(out, i), "--no-plots"});
    children.push_back(startProcess(args, ChildStdout::Discard, Tie::ToParent));
    shardPids[static_cast<std::size_t>(i)] = children.back();
    shardCount = i + 1;
  }
  if (stopRequested)  // a signal that came before the last shard started
    for (int i = 0; i < jobs; ++i) stopShard(i);
  std::vector<int> statuses;
  for (pid_t pid : children) statuses.push_back(waitForStatus(pid));
  return statuses;
}

// Whether a shard of wait status `status` ended as it should: it finished (exit 0, or 3 when a
// plan it returned was invalid), or it stopped, writing its report, on the stop this bench
// passed on (exit 128 + SIGTERM).
inline bool shardEndedWell(int status) {
  if (status < 0 || !WIFEXITED(status)) return false;
  const int code = WEXITSTATUS(status);
  return code == 0 || code == 3 || (stopRequested && code == 128 + SIGTERM);
}

}  // namespace rearrange::cli
