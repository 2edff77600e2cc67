#pragma once
// The output folder of a bench held by one process at a time: two benches writing into one
// folder would interleave their reports (each runs.json naming only its own runs, the summary
// the last one's). A bench writes by path, so what it holds is the folder's name as a user means
// it: its real path (links, `.` and `..` resolved), by an advisory flock(2) on a lock file beside
// the folder, `.<name>.lock`, removed when the bench ends (the kernel releases the lock however
// the process ends: one a killed bench left is taken over by the next). The lock was the folder's
// inode alone: a folder renamed away and made again under a bench was a new folder to a second
// bench, and both wrote into it. The folder itself is locked too, which is all there is where its
// parent cannot be written (nobody who cannot write the parent can replace the folder either).

#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "rearrange/core/error.hpp"
#include "rearrange/core/fnv_hash.hpp"

namespace rearrange::cli {

/// @brief Holds `dir` (made if missing) for this process; the folders it made and left empty (a
/// bench that failed before writing) are removed again.
class FolderLock {
 public:
  /// @throws Error(Io, dir) when the folder cannot be made, opened or locked, or its lock file
  ///         is not a regular file; Error(InvalidArgument, dir) when another process holds it.
  explicit FolderLock(const std::string& dir) : name_(dir) {
    // A stop signal waits until the lock is whole (or refused): the handler releases what
    // releaseAtExit() finds, and a SIGTERM between the lock file's creation and `held_` left the
    // folder and its lock file behind.
    const SignalsDeferred deferred;
    std::error_code ec;
    // Resolved as the kernel resolves it before anything is made: the lexical `L/../o` is `./o`,
    // while the kernel writes through the link L; the lock made and held `./o`, not the folder
    // written.
    dir_ = std::filesystem::weakly_canonical(dir, ec);
    if (ec) fail(ErrorKind::Io, "cannot resolve the folder's path: " + ec.message());
    refuseDotDotAfterAMissingFolder(dir);
    if (dir_.filename().empty()) dir_ = dir_.parent_path();  // "out/a/" is "out/a"
    // The folders this lock makes: what a failed bench removes again, parents included.
    for (std::filesystem::path p = dir_; !p.empty() && !std::filesystem::exists(p, ec);
         p = p.parent_path()) {
      made_.push_back(p.string());
      if (p == p.parent_path()) break;
    }
    std::filesystem::create_directories(dir_, ec);
    if (ec) fail(ErrorKind::Io, "cannot create the folder: " + ec.message());
    // A link to a folder is followed, as for every output path named directly.
    const std::filesystem::path real = std::filesystem::canonical(dir_, ec);
    if (ec) fail(ErrorKind::Io, "cannot resolve the folder's path: " + ec.message());
    if (real.has_parent_path() && real != real.root_path()) lockName(real);
    fd_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0)
      fail(ErrorKind::Io, std::string("cannot open the folder: ") + std::strerror(errno));
    lock(fd_);
    // Replaced between its creation and its lock: the folder named is not the one held.
    if (!sameFile(dir_, fd_, true))
      fail(ErrorKind::Io, "the folder was replaced while it was locked");
    held_ = this;
  }
  ~FolderLock() { release(); }

  /// Releases the folder this process holds as the destructor does, with system calls alone: for
  /// a signal handler that ends the process at once (_exit() runs no destructor, and a bench
  /// stopped while it prepared its environments left its empty folder and lock file).
  static void releaseAtExit() {
    if (FolderLock* lock = held_.exchange(nullptr)) lock->removeMade();
  }
  /// The folder held, resolved: the one path everything written into it goes by.
  const std::filesystem::path& path() const { return dir_; }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  /// Blocks every signal that can be blocked in this thread while it lives; those that came are
  /// delivered when it ends.
  class SignalsDeferred {
   public:
    SignalsDeferred() {
      sigset_t all;
      sigfillset(&all);
      pthread_sigmask(SIG_BLOCK, &all, &before_);
    }
    ~SignalsDeferred() { pthread_sigmask(SIG_SETMASK, &before_, nullptr); }
    SignalsDeferred(const SignalsDeferred&) = delete;
    SignalsDeferred& operator=(const SignalsDeferred&) = delete;

   private:
    sigset_t before_;
  };

  /// Holds the lock file of the folder at the real path `real`, made if missing, unless its parent
  /// cannot be written. A lock file removed by its holder after this process opened it is
  /// another file than the one at the name now: opened again.
  void lockName(const std::filesystem::path& real) {
    std::string name = "." + real.filename().string() + ".lock";
    if (name.size() > NAME_MAX) {
      char hash[17];
      std::snprintf(
          hash, sizeof hash, "%016llx",
          static_cast<unsigned long long>(Fnv1a().bytes(name.data(), name.size()).value()));
      name = name.substr(0, NAME_MAX - 22) + "-" + hash + ".lock";
    }
    lockFile_ = real.parent_path() / name;
    for (;;) {
      const int fd =
          ::open(lockFile_.c_str(), O_RDONLY | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
      if (fd < 0 && (errno == EACCES || errno == EROFS || errno == EPERM)) return;
      // O_NOFOLLOW's ELOOP said "Too many levels of symbolic links" of one link.
      if (fd < 0 && errno == ELOOP)
        fail(ErrorKind::Io, "its lock file '" + lockFile_.string() +
                                "' is a symbolic link: a lock file is never one; remove it");
      if (fd < 0)
        fail(ErrorKind::Io,
             "cannot open its lock file '" + lockFile_.string() + "': " + std::strerror(errno));
      struct stat st {};
      const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
      if (regular && ::flock(fd, LOCK_EX | LOCK_NB) == 0) {
        if (sameFile(lockFile_, fd, false)) {
          lockFd_ = fd;
          return;
        }
        ::close(fd);
        continue;
      }
      const int error = errno;
      ::close(fd);
      if (!regular)
        fail(ErrorKind::Io, "its lock file '" + lockFile_.string() + "' is not a regular file");
      refuseLocked(error);
    }
  }

  /// A `..` after a folder that does not exist names no folder to the kernel (`x/../o` is ENOENT
  /// while x is missing); weakly_canonical() drops both lexically, and the bench wrote `./o`.
  void refuseDotDotAfterAMissingFolder(const std::filesystem::path& given) {
    std::error_code ec;
    std::filesystem::path walked;
    bool missing = false;
    for (const std::filesystem::path& part : given) {
      if (part == ".." && missing)
        fail(ErrorKind::Io,
             "'" + walked.string() + "' does not exist, so the '..' after it names no folder");
      walked /= part;
      missing = missing || !std::filesystem::exists(walked, ec);
    }
  }

  /// flock(2) on the folder, refused when another process holds it.
  void lock(int fd) {
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) refuseLocked(errno);
  }

  [[noreturn]] void refuseLocked(int error) {
    const bool busy = error == EWOULDBLOCK;
    // Another bench may have made the folder since it was found missing: it is theirs.
    if (busy) made_.clear();
    fail(busy ? ErrorKind::InvalidArgument : ErrorKind::Io,
         busy ? "another rearrange bench is writing into this folder; wait for it to end or "
                "choose another --out"
              : std::string("cannot lock the folder: ") + std::strerror(error));
  }

  /// True when `path` (links followed if `follow`) is the file open as `fd`.
  static bool sameFile(const std::filesystem::path& path, int fd, bool follow) {
    struct stat named {};
    struct stat held {};
    return (follow ? ::stat(path.c_str(), &named) : ::lstat(path.c_str(), &named)) == 0 &&
           ::fstat(fd, &held) == 0 && named.st_dev == held.st_dev && named.st_ino == held.st_ino;
  }

  [[noreturn]] void fail(ErrorKind kind, const std::string& why) {
    release();
    throw Error(kind, name_, why);
  }

  void release() {
    FolderLock* self = this;
    held_.compare_exchange_strong(self, nullptr);
    removeMade();
  }

  /// Removes each folder this lock made while it is empty, innermost first, and the lock file,
  /// while the lock is still held (no other bench is writing there); then closes the folder.
  /// Once, with system calls alone: releaseAtExit() calls it in a signal handler.
  void removeMade() {
    for (std::size_t i = 0; i < made_.size() && ::rmdir(made_[i].c_str()) == 0; ++i)
      if (i == 0) removeLockFile();  // it may be all the folder above holds: it goes first
    removeLockFile();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  /// Removed while still held, and only if it is the one held: a process that opened it before
  /// takes a file no longer at the name, and opens the name again (lockName()).
  void removeLockFile() {
    if (lockFd_ < 0) return;
    if (sameFile(lockFile_, lockFd_, false)) ::unlink(lockFile_.c_str());
    ::close(lockFd_);
    lockFd_ = -1;
  }

  std::filesystem::path dir_;
  std::string name_;  ///< as the user gave it, for errors
  std::filesystem::path lockFile_;
  int fd_ = -1;
  int lockFd_ = -1;  ///< -1 unless the lock file is held (its parent may not be writable)
  std::vector<std::string> made_;  ///< the folders made, innermost first; empty: it existed
  /// The lock this process holds (a bench holds one), for releaseAtExit().
  inline static std::atomic<FolderLock*> held_{nullptr};
};

}  // namespace rearrange::cli
