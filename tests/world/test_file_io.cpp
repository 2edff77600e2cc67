#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "temp_dir.hpp"

using namespace rearrange;
using rearrange::testing::TempDir;
using namespace std::string_literals;

namespace {

ErrorKind kindOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no Error thrown";
  return ErrorKind::InvalidArgument;
}

}  // namespace

TEST(ReadTextFile, ReadsBytesExactly) {
  TempDir dir;
  const std::string text = "line 1\r\nline 2\n\0binary"s;
  const std::string path = dir.write("a.txt", text);
  EXPECT_EQ(readTextFile(path), text);
}

TEST(ReadTextFile, MissingFileIsIoNamingTheFile) {
  TempDir dir;
  const std::string path = dir.file("nope.json");
  try {
    readTextFile(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_EQ(e.source(), path);
    EXPECT_NE(std::string(e.what()).find("nope.json"), std::string::npos);
  }
}

TEST(ReadTextFile, DirectoryIsIo) {
  TempDir dir;
  EXPECT_EQ(kindOf([&] { readTextFile(dir.path().string()); }), ErrorKind::Io);
}

TEST(WriteFileAtomically, CreatesAndReplacesLeavingNoTemporary) {
  TempDir dir;
  const std::string path = dir.file("out.json");
  writeFileAtomically(path, "first");
  EXPECT_EQ(readTextFile(path), "first");
  writeFileAtomically(path, "second, longer than the first");
  EXPECT_EQ(readTextFile(path), "second, longer than the first");
  writeFileAtomically(path, "");
  EXPECT_EQ(readTextFile(path), "");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "out.json");
  }
  EXPECT_EQ(files, 1);
}

TEST(WriteFileAtomically, MissingDirectoryIsIoAndWritesNothing) {
  TempDir dir;
  const std::string path = dir.file("missing/out.json");
  try {
    writeFileAtomically(path, "x");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_EQ(e.source(), path);
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing")));
}

TEST(WriteFileAtomically, DirectoryTargetIsIoAndKeepsIt) {
  TempDir dir;
  std::filesystem::create_directory(dir.file("sub"));
  EXPECT_EQ(kindOf([&] { writeFileAtomically(dir.file("sub"), "x"); }), ErrorKind::Io);
  EXPECT_TRUE(std::filesystem::is_directory(dir.file("sub")));
}
