#pragma once
/// @file
/// Reading and writing whole text files. Output files are written atomically: the contents go to
/// a temporary file in the same directory, which is flushed to disk and then renamed over the
/// target, so a reader sees either the old file or the complete new one, never a half-written
/// one (DESIGN.md, "Bad input").

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "rearrange/core/error.hpp"

namespace rearrange {

/// The whole contents of the file at `path` (bytes as stored; no newline conversion).
/// @throws Error(ErrorKind::Io, path, reason) when the file does not exist, is a directory, or
///         cannot be read.
inline std::string readTextFile(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw Error(ErrorKind::Io, path, "cannot open the file: it does not exist");
  if (std::filesystem::is_directory(status))
    throw Error(ErrorKind::Io, path, "cannot read the file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(ErrorKind::Io, path, std::string("cannot open the file: ") + std::strerror(errno));
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) throw Error(ErrorKind::Io, path, "reading the file failed");
  return contents.str();
}

/// Replaces (or creates) the file at `path` with `contents`, atomically: the bytes are written to
/// a uniquely named temporary file beside it, synced to disk, and renamed to `path`. On failure
/// the temporary file is removed and `path` is left as it was.
/// @throws Error(ErrorKind::Io, path, reason) when the directory does not exist or is not
///         writable, or writing fails (e.g. the disk is full).
inline void writeFileAtomically(const std::string& path, const std::string& contents) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.filename().empty())
    throw Error(ErrorKind::Io, path, "cannot write the file: the path names no file");
  const fs::path directory = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(directory, ec))
    throw Error(ErrorKind::Io, path,
                "cannot write the file: directory '" + directory.string() + "' does not exist");
  if (fs::is_directory(target, ec))
    throw Error(ErrorKind::Io, path, "cannot write the file: it is a directory");

  static std::atomic<unsigned> counter{0};
  const fs::path temporary =
      directory / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                   std::to_string(counter.fetch_add(1)));
  const auto fail = [&](const std::string& what) {
    const std::string reason = what + ": " + std::strerror(errno);
    fs::remove(temporary, ec);
    throw Error(ErrorKind::Io, path, reason);
  };

  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail("cannot create a temporary file in '" + directory.string() + "'");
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
  if (::rename(temporary.c_str(), target.c_str()) != 0) fail("renaming the temporary file failed");
}

}  // namespace rearrange
