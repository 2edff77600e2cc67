#pragma once
// Starting child processes. Every process the CLI starts goes through startProcess(): the
// program and its arguments are an argument vector handed to posix_spawn, never a command line,
// so no user-supplied string (an output folder, a file name) ever reaches a shell.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "rearrange/core/error.hpp"

extern char** environ;

namespace rearrange::cli {

/// Where a child's standard output goes.
enum class ChildStdout { Inherit, ToStderr, Discard };

/// Starts `argv[0]` (an absolute path, or a name searched in PATH) with the arguments `argv`
/// and returns its process id.
/// @throws Error(Io, argv[0]) if it cannot be started.
inline pid_t startProcess(const std::vector<std::string>& argv, ChildStdout out) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (out == ChildStdout::ToStderr) posix_spawn_file_actions_adddup2(&actions, 2, 1);
  if (out == ChildStdout::Discard)
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int error = argv[0].find('/') == std::string::npos
                        ? posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ)
                        : posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0)
    throw Error(ErrorKind::Io, argv[0],
                std::string("cannot start the process: ") + std::strerror(error));
  return pid;
}

/// Waits for the process `pid` to end: its exit code, or 128 + the signal that killed it.
inline int waitForProcess(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace rearrange::cli
