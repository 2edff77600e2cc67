#pragma once
/// @file
/// The one way files cross the library's boundary (docs/architecture.md, "Bad input").
///
/// Input: every file the library reads (scene, problem, plan, planning description, URDF, mesh,
/// cache file, benchmark runs) must be a regular file of at most kMaxInputFileBytes (64 MiB);
/// FIFOs, devices, sockets and directories are refused without being opened for reading, so a
/// named pipe or /dev/zero neither hangs nor eats memory. Messages say what is wrong: a missing
/// file, a symbolic-link loop, a path component that is a file, a special file, a size.
///
/// Output: files are written atomically: the contents go to a temporary file in the same
/// directory, which is flushed to disk and then renamed over the target, so a reader sees either
/// the old file or the complete new one, never a half-written one. Only a regular file (or a
/// new path) is replaced: an existing device, FIFO or socket is refused, never clobbered.
/// checkOutputFile() and checkOutputDirectory() run the same checks up front, so commands refuse
/// a bad output path before the expensive work.
///
/// A symbolic link at the path itself is followed (Links::Follow): a user's link to their own
/// file is theirs to make. In a directory the program fills (the roadmap cache) a link was put
/// there by someone else: with Links::NoFollow reading refuses it (O_NOFOLLOW) and writing
/// replaces the link itself, never the file it names.

#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>
#include <system_error>

#include "rearrange/core/error.hpp"

namespace rearrange {

/// Largest input file read (bytes): 64 MiB, far above any scene, problem, plan, URDF or mesh.
constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{64} << 20;

/// Whether a symbolic link at the path itself is followed (see the file comment).
enum class Links { Follow, NoFollow };

/// The signals that ask a process to stop, each of which ends it unless handled: from the keyboard
/// (SIGINT, SIGQUIT), the terminal (SIGHUP), a user, a tool or a service manager (SIGTERM,
/// SIGUSR1, SIGUSR2, SIGALRM). The atomic writer holds them while its temporary file exists, and
/// `rearrange bench` takes each as a stop. SIGPIPE is not one (the CLI ignores it: the write
/// fails instead), nor are those of a crash (SIGSEGV, SIGABRT) or SIGKILL, which none handles.
inline constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM};

namespace file_io_detail {

/// "a file", "a directory", "a FIFO (named pipe)", "a character device", ... for a file mode.
inline std::string kindOf(mode_t mode) {
  if (S_ISREG(mode)) return "a file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

/// The first proper ancestor of `path` that exists and is not a directory, or "".
inline std::string fileAncestor(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path prefix;
  for (auto it = path.begin(); it != path.end(); ++it) {
    if (std::next(it) == path.end()) break;
    prefix /= *it;
    const auto s = std::filesystem::status(prefix, ec);
    if (!ec && std::filesystem::exists(s) && !std::filesystem::is_directory(s))
      return prefix.string();
  }
  return "";
}

/// Why `path` cannot be reached, for the errno of a failed stat() or open().
inline std::string reachError(const std::string& path, int error) {
  switch (error) {
    case ENOENT:
      return "it does not exist";
    case ELOOP:
      return "a symbolic link loop (too many levels of symbolic links)";
    case ENOTDIR: {
      const std::string file = fileAncestor(path);
      return file.empty() ? std::string("a component of the path is not a directory")
                          : "'" + file + "' is a file, not a directory";
    }
    case ENAMETOOLONG:
      return "the path is too long";
    default:
      return std::strerror(error);
  }
}

constexpr const char* kLinkNotFollowed =
    "cannot read the file: it is a symbolic link, which is not followed here";

/// Opens `path` for reading after checking it is a regular file of at most the size bound.
inline int openInput(const std::string& path, std::uintmax_t& size, Links links) {
  const bool follow = links == Links::Follow;
  struct stat st {};
  if ((follow ? ::stat(path.c_str(), &st) : ::lstat(path.c_str(), &st)) != 0)
    throw Error(ErrorKind::Io, path, "cannot open the file: " + reachError(path, errno));
  const auto refuse = [&](const struct stat& s) {
    if (S_ISLNK(s.st_mode)) throw Error(ErrorKind::Io, path, kLinkNotFollowed);
    if (S_ISDIR(s.st_mode))
      throw Error(ErrorKind::Io, path, "cannot read the file: it is a directory");
    if (!S_ISREG(s.st_mode))
      throw Error(ErrorKind::Io, path,
                  "cannot read the file: it is " + kindOf(s.st_mode) +
                      "; input files must be regular files");
    if (static_cast<std::uintmax_t>(s.st_size) > kMaxInputFileBytes)
      throw Error(ErrorKind::Io, path,
                  "cannot read the file: it has " + std::to_string(s.st_size) +
                      " bytes, more than the 64 MiB input files may have");
  };
  refuse(st);
  // O_NONBLOCK: should the path be swapped for a FIFO after the check, open() does not wait.
  // O_NOFOLLOW: nor is a link put there since.
  const int fd =
      ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | (follow ? 0 : O_NOFOLLOW));
  if (fd < 0 && !follow && errno == ELOOP) throw Error(ErrorKind::Io, path, kLinkNotFollowed);
  if (fd < 0) throw Error(ErrorKind::Io, path, "cannot open the file: " + reachError(path, errno));
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    throw Error(ErrorKind::Io, path, std::string("cannot read the file: ") + std::strerror(errno));
  }
  try {
    refuse(st);
  } catch (...) {
    ::close(fd);
    throw;
  }
  size = static_cast<std::uintmax_t>(st.st_size);
  return fd;
}

/// Blocks kStopSignals in the calling thread while it lives; the signals that came meanwhile are
/// delivered when it ends.
class StopSignalsHeld {
 public:
  StopSignalsHeld() {
    sigset_t stops;
    sigemptyset(&stops);
    for (int signal : kStopSignals) sigaddset(&stops, signal);
    held_ = ::pthread_sigmask(SIG_BLOCK, &stops, &before_) == 0;
  }
  ~StopSignalsHeld() {
    if (held_) ::pthread_sigmask(SIG_SETMASK, &before_, nullptr);
  }
  StopSignalsHeld(const StopSignalsHeld&) = delete;
  StopSignalsHeld& operator=(const StopSignalsHeld&) = delete;

 private:
  sigset_t before_{};
  bool held_ = false;
};

/// The name of writeFileAtomically()'s `n`-th temporary file for the file named `name`.
inline std::string temporaryName(const std::string& name, unsigned n) {
  return "." + name + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(n);
}

}  // namespace file_io_detail

/// Checks that `path` can be read as an input file (see the file comment), without reading it:
/// for readers that open files themselves (assimp).
/// @throws Error(ErrorKind::Io, path, reason) as readTextFile() does.
inline void checkInputFile(const std::string& path) {
  std::uintmax_t size = 0;
  ::close(file_io_detail::openInput(path, size, Links::Follow));
}

/// Checks that `path` is a directory (links followed), as checkInputFile() checks a file.
/// @throws Error(ErrorKind::Io, path, reason) saying what is there instead: nothing, a file, a
///         FIFO, a device.
inline void checkInputDirectory(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int error = errno;
    throw Error(ErrorKind::Io, path, file_io_detail::reachError(path, error));
  }
  if (!S_ISDIR(st.st_mode)) {
    throw Error(ErrorKind::Io, path,
                "it is " + file_io_detail::kindOf(st.st_mode) + ", not a directory");
  }
}

/// The whole contents of the file at `path` (bytes as stored; no newline conversion).
/// @throws Error(ErrorKind::Io, path, reason) when the file does not exist (or a symbolic link
///         loops, or a component of the path is a file), is a directory or another non-regular
///         file, is larger than kMaxInputFileBytes, or cannot be read; with Links::NoFollow
///         also when it is a symbolic link.
inline std::string readTextFile(const std::string& path, Links links = Links::Follow) {
  std::uintmax_t size = 0;
  const int fd = file_io_detail::openInput(path, size, links);
  std::string contents;
  contents.reserve(static_cast<std::size_t>(size));
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw Error(ErrorKind::Io, path,
                  std::string("reading the file failed: ") + std::strerror(error));
    }
    if (n == 0) break;
    contents.append(buffer, static_cast<std::size_t>(n));
    if (contents.size() > kMaxInputFileBytes) {  // it grew while being read
      ::close(fd);
      throw Error(ErrorKind::Io, path,
                  "cannot read the file: it grew beyond the 64 MiB input files may have");
    }
  }
  ::close(fd);
  return contents;
}

/// The checks of checkOutputFile() that hold whether or not the file's directory exists yet: the
/// path names a file, and neither its name nor that of the temporary file writeFileAtomically()
/// puts beside it is longer than a file name may be (NAME_MAX), nor the path than a path may be
/// (PATH_MAX); so a long name is refused before the work, not when its temporary is created.
/// @throws Error(ErrorKind::Io, path, reason) naming what is wrong.
inline void checkOutputName(const std::string& path) {
  const std::filesystem::path target(path);
  if (path.empty() || target.filename().empty() || target.filename() == "." ||
      target.filename() == "..")
    throw Error(ErrorKind::Io, path, "cannot write the file: the path names no file");
  const std::string longest = file_io_detail::temporaryName(target.filename().string(),
                                                            std::numeric_limits<unsigned>::max());
  const std::size_t added = longest.size() - target.filename().string().size();
  if (longest.size() > NAME_MAX)
    throw Error(ErrorKind::Io, path,
                "cannot write the file: its name is too long (the name of its temporary file, " +
                    std::to_string(added) + " bytes longer, would exceed the " +
                    std::to_string(NAME_MAX) + " bytes a file name may have)");
  if (path.size() + added >= PATH_MAX)
    throw Error(ErrorKind::Io, path,
                "cannot write the file: the path is too long (the path of its temporary file, " +
                    std::to_string(added) + " bytes longer, would exceed the " +
                    std::to_string(PATH_MAX - 1) + " bytes a path may have)");
}

/// Checks that a file can be written at `path` by writeFileAtomically(): the path names a file
/// (not a directory), its directory exists and is writable, and an existing file there is a
/// regular file (a symbolic link to one counts as it; with Links::NoFollow any symbolic link
/// does, being what is replaced). Commands call it before solving.
/// @throws Error(ErrorKind::Io, path, reason) naming what is wrong.
inline void checkOutputFile(const std::string& path, Links links = Links::Follow) {
  namespace fs = std::filesystem;
  checkOutputName(path);
  const fs::path target(path);
  const fs::path directory = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  struct stat st {};
  if (::stat(directory.c_str(), &st) != 0) {
    const int error = errno;
    throw Error(ErrorKind::Io, path,
                "cannot write the file: directory '" + directory.string() + "': " +
                    (error == ENOENT ? std::string("does not exist")
                                     : file_io_detail::reachError(directory.string(), error)));
  }
  if (!S_ISDIR(st.st_mode))
    throw Error(ErrorKind::Io, path,
                "cannot write the file: '" + directory.string() + "' is a file, not a directory");
  if (::access(directory.c_str(), W_OK | X_OK) != 0)
    throw Error(ErrorKind::Io, path,
                "cannot write the file: directory '" + directory.string() + "' is not writable");
  if ((links == Links::Follow ? ::stat(path.c_str(), &st) : ::lstat(path.c_str(), &st)) == 0) {
    if (S_ISDIR(st.st_mode))
      throw Error(ErrorKind::Io, path, "cannot write the file: it is a directory");
    if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
      throw Error(ErrorKind::Io, path,
                  "cannot write the file: it is " + file_io_detail::kindOf(st.st_mode) +
                      ", which is never replaced (give the path of a regular file)");
  } else if (errno == ELOOP) {
    throw Error(ErrorKind::Io, path,
                "cannot write the file: " + file_io_detail::reachError(path, errno));
  }
}

/// Checks that `directory` is, or can be created as, a directory: no component is a file or a
/// special file and none is a symbolic link to nothing (which the writer could not create);
/// returns the deepest existing component.
/// @throws Error(ErrorKind::Io, directory, reason) naming what is wrong.
inline std::filesystem::path checkDirectoryPath(const std::string& directory) {
  namespace fs = std::filesystem;
  if (directory.empty()) throw Error(ErrorKind::Io, directory, "the directory path is empty");
  fs::path existing = fs::path(directory);
  struct stat st {};
  while (::stat(existing.c_str(), &st) != 0) {
    const int error = errno;
    if (error != ENOENT)
      throw Error(ErrorKind::Io, directory,
                  "cannot use the directory: " + file_io_detail::reachError(directory, error));
    std::error_code ec;
    if (fs::is_symlink(fs::symlink_status(existing, ec)))
      throw Error(ErrorKind::Io, directory,
                  "cannot use the directory: '" + existing.string() +
                      "' is a symbolic link to '" + fs::read_symlink(existing, ec).string() +
                      "', which does not exist");
    existing = existing.has_parent_path() && existing.parent_path() != existing
                   ? existing.parent_path()
                   : fs::path(".");
  }
  if (!S_ISDIR(st.st_mode))
    throw Error(
        ErrorKind::Io, directory,
        "cannot use the directory: '" + existing.string() + "' is " +
            file_io_detail::kindOf(st.st_mode) + ", not a directory");
  return existing;
}

/// Checks that `directory` is, or can be created as, a writable directory (every missing
/// component is created by the writer): checkDirectoryPath(), and a file can be created (and is
/// removed at once) in the deepest existing component. access() alone passed what only a write
/// finds: /proc/self/fd (mode dr-x------) grants root everything and takes no file, so the
/// cache said so after the build, with "No such file or directory".
/// @throws Error(ErrorKind::Io, directory, reason) naming what is wrong.
inline void checkOutputDirectory(const std::string& directory) {
  const std::filesystem::path existing = checkDirectoryPath(directory);
  if (::access(existing.c_str(), W_OK | X_OK) != 0)
    throw Error(ErrorKind::Io, directory,
                "cannot use the directory: '" + existing.string() + "' is not writable");
  std::string probe = (existing / ".rearrange-write-test-XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) {
    const int error = errno;
    // The folder exists: ENOENT says the file system takes no new file there.
    throw Error(ErrorKind::Io, directory,
                "cannot use the directory: no file can be created in '" + existing.string() +
                    "' (" + (error == ENOENT ? "its file system takes none: " : "") +
                    std::strerror(error) + ")");
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

/// Removes the temporary files that writeFileAtomically() left in `directory` because their
/// writer was killed before renaming them: every ".<name>.tmp-<pid>-<n>" older than `maxAge`
/// (a live writer holds its temporary file for the seconds it takes to write it). Best effort:
/// errors are ignored. Returns the number of files removed.
inline std::size_t removeStaleTemporaries(const std::string& directory,
                                          std::chrono::seconds maxAge = std::chrono::minutes(10)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::size_t removed = 0;
  const auto now = fs::file_time_type::clock::now();
  for (fs::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::size_t tag = name.rfind(".tmp-");
    if (name.empty() || name[0] != '.' || tag == std::string::npos ||
        name.find_first_not_of("0123456789-", tag + 5) != std::string::npos ||
        !it->is_regular_file(ec))
      continue;
    const auto written = fs::last_write_time(it->path(), ec);
    if (!ec && now - written > maxAge && fs::remove(it->path(), ec)) ++removed;
  }
  return removed;
}

namespace file_io_detail {

/// A file's new contents written, synced and closed in a temporary file beside it, not yet
/// renamed over it: the first half of an atomic write.
struct PreparedFile {
  std::string path;                ///< as the caller named it (messages)
  std::filesystem::path target;    ///< the file replaced (a link's target when followed)
  std::filesystem::path temporary;
};

/// Writes `contents` to a new temporary file beside `path`'s target (see writeFileAtomically()).
/// @throws Error(ErrorKind::Io, path, reason); nothing is left behind then.
inline PreparedFile prepareFile(const std::string& path, const std::string& contents,
                                Links links) {
  namespace fs = std::filesystem;
  checkOutputFile(path, links);
  std::error_code ec;
  PreparedFile prepared{path, fs::path(path), {}};
  fs::path& target = prepared.target;
  if (links == Links::Follow && fs::is_symlink(target, ec) && fs::exists(target, ec))
    target = fs::canonical(target, ec);
  const fs::path directory = target.parent_path().empty() ? fs::path(".") : target.parent_path();

  // The temporary name's number is random: a name known in advance could be taken by someone
  // else first. A name taken (by them, or left by a writer that was killed) is skipped, never
  // written through or removed.
  std::random_device random;
  constexpr int kNameAttempts = 100;
  fs::path& temporary = prepared.temporary;
  int fd = -1;
  for (int attempt = 0; fd < 0 && attempt < kNameAttempts; ++attempt) {
    temporary = directory / temporaryName(target.filename().string(), random());
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0)
    throw Error(ErrorKind::Io, path,
                "cannot create a temporary file in '" + directory.string() +
                    "': " + std::strerror(errno));
  const auto fail = [&](const std::string& what) {
    const std::string reason = what + ": " + std::strerror(errno);
    fs::remove(temporary, ec);
    throw Error(ErrorKind::Io, path, reason);
  };
  // The file replaced keeps its permissions: a file of mode 0600 became 0644 (the temporary's
  // 0666 less the umask), readable by every user.
  struct stat old {};
  if (::lstat(target.c_str(), &old) == 0 && S_ISREG(old.st_mode) &&
      ::fchmod(fd, old.st_mode & 07777) != 0) {
    ::close(fd);
    fail("setting the permissions of the temporary file failed");
  }
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      fail("writing the file failed");
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("syncing the file to disk failed");
  }
  if (::close(fd) != 0) fail("closing the file failed");
  return prepared;
}

/// Renames a prepared file over its target: the second half of an atomic write.
/// @throws Error(ErrorKind::Io, path, reason); the temporary file is removed then.
inline void commitFile(const PreparedFile& prepared) {
  std::error_code ec;
  const auto fail = [&](const std::string& what) {
    const std::string reason = what + ": " + std::strerror(errno);
    std::filesystem::remove(prepared.temporary, ec);
    throw Error(ErrorKind::Io, prepared.path, reason);
  };
  // A special file put at the target since the check is still not replaced.
  struct stat st {};
  if (::lstat(prepared.target.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) {
    errno = EEXIST;
    fail("it became " + kindOf(st.st_mode) + " while being written");
  }
  if (::rename(prepared.temporary.c_str(), prepared.target.c_str()) != 0)
    fail("renaming the temporary file failed");
}

}  // namespace file_io_detail

/// Replaces (or creates) the file at `path` with `contents`, atomically: the bytes are written to
/// a new temporary file beside it (".<name>.tmp-<pid>-<n>", n random), synced to disk, and
/// renamed to `path`; a symbolic link to a regular file is written through (the file it names is
/// replaced), with Links::NoFollow the link itself is replaced. A regular file replaced keeps its
/// permission bits (a new file gets 0666 less the umask). On failure the temporary file is
/// removed and `path` is left as it was.
/// @throws Error(ErrorKind::Io, path, reason) for the reasons of checkOutputFile() and when
///         writing fails (e.g. the disk is full).
inline void writeFileAtomically(const std::string& path, const std::string& contents,
                                Links links = Links::Follow) {
  // A stop (Ctrl-C, SIGTERM, a hang-up) that arrives while the temporary file is written waits
  // until it is renamed or removed, then ends the process as it would have: a signal at any
  // other moment left a partial ".<name>.tmp-<pid>-<n>" that nothing removes.
  const file_io_detail::StopSignalsHeld held;
  file_io_detail::commitFile(file_io_detail::prepareFile(path, contents, links));
}

/// Writes several files as one set, (path, contents) each as writeFileAtomically() writes it:
/// every file is written to its temporary first, and only once all are written are they renamed.
/// A failure while writing (a full disk) leaves every file as it was, so a folder of reports
/// never holds some of this set beside others of an earlier one.
/// @throws Error(ErrorKind::Io, path, reason) naming the file that failed.
inline void writeFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files,
                                 Links links = Links::Follow) {
  const file_io_detail::StopSignalsHeld held;
  std::vector<file_io_detail::PreparedFile> prepared;
  std::size_t committed = 0;
  try {
    for (const auto& [path, contents] : files)
      prepared.push_back(file_io_detail::prepareFile(path, contents, links));
    for (; committed < prepared.size(); ++committed) file_io_detail::commitFile(prepared[committed]);
  } catch (...) {
    std::error_code ec;
    for (std::size_t i = committed; i < prepared.size(); ++i)
      std::filesystem::remove(prepared[i].temporary, ec);
    throw;
  }
}

}  // namespace rearrange
