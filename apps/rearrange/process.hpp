#pragma once
// Starting child processes. Every process the CLI starts goes through startProcess(): the
// program and its arguments are an argument vector handed to posix_spawn, never a command line,
// so no user-supplied string (an output folder, a file name) ever reaches a shell. A child
// started tied to its parent (the `bench --jobs` shards) dies with it, however the parent ends,
// and gets signals from it alone.

#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "rearrange/core/error.hpp"

extern char** environ;

namespace rearrange::cli {

/// Where a child's standard output goes.
enum class ChildStdout { Inherit, ToStderr, Discard };

/// Whether a child (this CLI) is to die with the process that started it.
enum class Tie { None, ToParent };

/// The environment variable that tells a tied child its parent's pid (tieToParent()).
constexpr const char* kParentVariable = "REARRANGE_PARENT_PID";

/// Called first by the CLI: in a child started with Tie::ToParent, asks the kernel for SIGKILL
/// when the parent ends (PR_SET_PDEATHSIG: a parent killed by SIGKILL included). SIGKILL, not
/// SIGTERM: a shard stops gracefully on SIGTERM (after its current run, writing its reports),
/// which only a parent still there to gather them asks for. When the variable names another
/// process than the parent, either the parent ended before the request was made or the variable
/// was inherited from elsewhere (a copied environment): the command is not run, and says why.
/// @returns false (the message printed) in that case: the CLI exits 2.
inline bool tieToParent() {
  const char* parent = std::getenv(kParentVariable);
  if (!parent) return true;
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  const std::string actual = std::to_string(::getppid());
  if (actual == parent) return true;
  const std::string text = parent;
  const bool pid = !text.empty() && text.size() <= 19 && text[0] != '0' &&
                   text.find_first_not_of("0123456789") == std::string::npos;
  std::cerr << "error: " << kParentVariable << "=" << printable(parent)
            << (pid ? " names a process that is not this one's parent (" + actual + ")"
                    : " is not a process id (digits, as " + actual + ", this one's parent)")
            << ": the variable ties a `bench --jobs` shard to the bench that started it, which "
               "has ended or is not this one's parent; unset it to run the command\n";
  return false;
}

/// Starts `argv[0]` (an absolute path, or a name searched in PATH) with the arguments `argv`
/// and returns its process id. Only a Tie::ToParent child is told this process's pid.
/// @throws Error(Io, argv[0]) if it cannot be started.
inline pid_t startProcess(const std::vector<std::string>& argv, ChildStdout out,
                          Tie tie = Tie::None) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string name = std::string(kParentVariable) + "=";
  std::string parent = name + std::to_string(::getpid());
  std::vector<char*> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, name.c_str(), name.size()) != 0) env.push_back(*e);
  if (tie == Tie::ToParent) env.push_back(parent.data());
  env.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (out == ChildStdout::ToStderr) posix_spawn_file_actions_adddup2(&actions, 2, 1);
  if (out == ChildStdout::Discard)
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  // A tied child is signalled by its parent alone, in a process group of its own: a signal to
  // the parent's group (Ctrl-C, `kill -- -PGID`, a service manager's stop) would otherwise reach
  // it twice, once from the sender and once passed on by the parent.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  if (tie == Tie::ToParent) {
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
  }
  pid_t pid = -1;
  const int error =
      argv[0].find('/') == std::string::npos
          ? posix_spawnp(&pid, args[0], &actions, &attributes, args.data(), env.data())
          : posix_spawn(&pid, args[0], &actions, &attributes, args.data(), env.data());
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0)
    throw Error(ErrorKind::Io, argv[0],
                std::string("cannot start the process: ") + std::strerror(error));
  return pid;
}

/// Waits for the process `pid` to end: its wait status (WIFEXITED, WTERMSIG), or -1 if it
/// cannot be waited for.
inline int waitForStatus(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return status;
}

/// Waits for the process `pid` to end: its exit code, or 128 + the signal that killed it.
inline int waitForProcess(pid_t pid) {
  const int status = waitForStatus(pid);
  if (status < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// How a process of wait status `status` ended: "exited 2", "was killed by signal 9 (Killed)".
inline std::string describeStatus(int status) {
  if (status < 0) return "could not be waited for";
  if (WIFEXITED(status)) return "exited " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           ::strsignal(WTERMSIG(status)) + ")";
  return "ended with status " + std::to_string(status);
}

}  // namespace rearrange::cli
