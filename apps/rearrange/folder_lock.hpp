#pragma once
// The output folder of a bench held by one process at a time: two benches writing into one
// folder would interleave their reports (each runs.json naming only its own runs, the summary
// the last one's). An advisory flock(2) on the folder itself, so nothing is left in it, released
// by the kernel when the process ends however it ends.

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

#include "rearrange/core/error.hpp"

namespace rearrange::cli {

/// @brief Holds `dir` (made if missing) for this process; the folders it made and left empty (a
/// bench that failed before writing) are removed again.
class FolderLock {
 public:
  /// @throws Error(Io, dir) when the folder cannot be made or opened; Error(InvalidArgument, dir)
  ///         when another process holds it.
  explicit FolderLock(const std::string& dir)
      : dir_(std::filesystem::path(dir).lexically_normal()) {
    if (dir_.filename().empty()) dir_ = dir_.parent_path();  // "out/a/" is "out/a"
    std::error_code ec;
    // The outermost folder this lock makes: what a failed bench removes again, parents included.
    for (std::filesystem::path p = dir_; !p.empty() && !std::filesystem::exists(p, ec);
         p = p.parent_path()) {
      topMade_ = p;
      if (p == p.parent_path()) break;
    }
    std::filesystem::create_directories(dir_, ec);
    if (ec) {
      release();
      throw Error(ErrorKind::Io, dir, "cannot create the folder: " + ec.message());
    }
    // A link to a folder is followed, as for every output path named directly.
    fd_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0) {
      const std::string why = std::strerror(errno);
      release();
      throw Error(ErrorKind::Io, dir, "cannot open the folder: " + why);
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const bool busy = errno == EWOULDBLOCK;
      const std::string why = std::strerror(errno);
      // Another bench may have made the folder since it was found missing: it is theirs.
      topMade_.clear();
      release();
      throw Error(busy ? ErrorKind::InvalidArgument : ErrorKind::Io, dir,
                  busy ? "another rearrange bench is writing into this folder; wait for it to "
                         "end or choose another --out"
                       : "cannot lock the folder: " + why);
    }
  }
  ~FolderLock() { release(); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  void release() {
    // The folders are removed while the lock is still held: no other bench is writing there.
    std::error_code ec;
    if (!topMade_.empty())
      for (std::filesystem::path p = dir_; std::filesystem::is_empty(p, ec); p = p.parent_path()) {
        std::filesystem::remove(p, ec);
        if (ec || p == topMade_) break;
      }
    topMade_.clear();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  std::filesystem::path dir_;
  int fd_ = -1;
  std::filesystem::path topMade_;  ///< empty: the folder existed
};

}  // namespace rearrange::cli
