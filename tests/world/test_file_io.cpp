#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>

#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "support/error_of.hpp"
#include "support/temp_dir.hpp"

using namespace rearrange;
using rearrange::testing::TempDir;
using namespace std::string_literals;

namespace {

using rearrange::testing::kindOf;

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

TEST(WriteFileAtomically, AReplacedFileKeepsItsPermissions) {
  // Before: the file replaced got the temporary's mode (0666 less the umask): a private plan of
  // mode 0600 became readable by every user.
  TempDir dir;
  const std::string path = dir.file("private.json");
  std::ofstream(path) << "old";
  ASSERT_EQ(::chmod(path.c_str(), 0600), 0);
  writeFileAtomically(path, "new");
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(readTextFile(path), "new");
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  writeFileAtomically(path, "newer", Links::NoFollow);
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
}

TEST(WriteFileAtomically, TakenTemporaryNamesAreSkippedNeitherWrittenThroughNorRemoved) {
  // Before: a file at the next temporary name (".NAME.tmp-PID-N", N counted from 0, known in
  // advance) made the write fail with "File exists", and the failure removed that file.
  TempDir dir;
  const std::string path = dir.file("runs.json");
  std::ofstream(dir.file("victim")) << "precious";
  for (unsigned n = 0; n < 200; ++n) {
    const std::string name =
        "runs.json.tmp-" + std::to_string(::getpid()) + "-" + std::to_string(n);
    std::filesystem::create_symlink(dir.file("victim"), dir.file("." + name));
  }
  writeFileAtomically(path, "written");
  EXPECT_EQ(readTextFile(path), "written");
  EXPECT_EQ(readTextFile(dir.file("victim")), "precious");
  int links = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    links += std::filesystem::is_symlink(entry.symlink_status()) ? 1 : 0;
  EXPECT_EQ(links, 200) << "a planted name was removed";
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

namespace {

/// The reason of the Error `f` raises ("" and a failure if none).
std::string reasonOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io) << e.what();
    return e.reason();
  }
  ADD_FAILURE() << "no Error thrown";
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(ReadTextFile, RefusesAFifoWithoutWaitingForAWriter) {
  TempDir dir;
  const std::string fifo = dir.file("scene.json");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opened for reading, a FIFO without a writer would block forever.
  EXPECT_TRUE(contains(reasonOf([&] { readTextFile(fifo); }), "FIFO")) << fifo;
  EXPECT_TRUE(contains(reasonOf([&] { checkInputFile(fifo); }), "FIFO"));
}

TEST(ReadTextFile, RefusesDevicesAndFilesAboveTheSizeBound) {
  EXPECT_TRUE(contains(reasonOf([] { readTextFile("/dev/zero"); }), "character device"));
  TempDir dir;
  const std::string big = dir.file("big.json");
  std::ofstream(big).close();
  std::filesystem::resize_file(big, kMaxInputFileBytes + 1);  // sparse: no disk used
  EXPECT_TRUE(contains(reasonOf([&] { readTextFile(big); }), "64 MiB"));
  std::filesystem::resize_file(big, 10);
  EXPECT_EQ(readTextFile(big).size(), 10u);
}

TEST(ReadTextFile, NamesSymlinkLoopsAndParentsThatAreFiles) {
  TempDir dir;
  std::filesystem::create_symlink(dir.file("b"), dir.file("a"));
  std::filesystem::create_symlink(dir.file("a"), dir.file("b"));
  EXPECT_TRUE(contains(reasonOf([&] { readTextFile(dir.file("a")); }), "loop"));
  const std::string file = dir.write("plain.json", "{}");
  const std::string reason = reasonOf([&] { readTextFile(file + "/scene.json"); });
  EXPECT_TRUE(contains(reason, "'" + file + "' is a file, not a directory")) << reason;
}

TEST(WriteFileAtomically, NeverReplacesADeviceOrAFifo) {
  // Before: the rename replaced /dev/null (as root) or any FIFO with a regular file.
  EXPECT_TRUE(contains(reasonOf([] { checkOutputFile("/dev/null"); }), "character device"));
  TempDir dir;
  const std::string fifo = dir.file("plan.json");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_TRUE(contains(reasonOf([&] { writeFileAtomically(fifo, "x"); }), "FIFO"));
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    files += !entry.path().empty();
  EXPECT_EQ(files, 1) << "a temporary file was left";
}

TEST(WriteFileAtomically, WritesThroughASymlinkToARegularFile) {
  TempDir dir;
  const std::string real = dir.write("real.json", "old");
  std::filesystem::create_symlink(real, dir.file("link.json"));
  writeFileAtomically(dir.file("link.json"), "new");
  EXPECT_TRUE(std::filesystem::is_symlink(dir.file("link.json")));
  EXPECT_EQ(readTextFile(real), "new");
}

TEST(WriteFileAtomically, WithNoFollowALinkIsNeitherReadNorWrittenThrough) {
  // Before: a link in the cache was read (then rejected as "not a cache file") and written
  // through, replacing the file it named.
  TempDir dir;
  const std::string victim = dir.write("victim", "precious");
  for (const std::string& target : {victim, dir.file("missing"), std::string("/dev/null")}) {
    const std::string link = dir.file("cache.labels");
    std::filesystem::remove(link);
    std::filesystem::create_symlink(target, link);
    EXPECT_TRUE(contains(reasonOf([&] { readTextFile(link, Links::NoFollow); }), "symbolic link"))
        << target;
    writeFileAtomically(link, "labels", Links::NoFollow);
    EXPECT_FALSE(std::filesystem::is_symlink(link)) << target;
    EXPECT_EQ(readTextFile(link, Links::NoFollow), "labels");
  }
  EXPECT_EQ(readTextFile(victim), "precious");
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing")));
}

TEST(WriteFileAtomically, ALinkToNothingIsReplacedAndItsTargetNeverMade) {
  // The rule for a dangling link as an output (--out): the file takes the link's place; the
  // path the link names is not created, so a link cannot steer output to a new path.
  TempDir dir;
  const std::string link = dir.file("plan.json");
  std::filesystem::create_symlink(dir.file("elsewhere/new.json"), link);
  std::filesystem::create_directories(dir.file("elsewhere"));
  writeFileAtomically(link, "plan");
  EXPECT_FALSE(std::filesystem::is_symlink(link));
  EXPECT_EQ(readTextFile(link), "plan");
  EXPECT_FALSE(std::filesystem::exists(dir.file("elsewhere/new.json")));
}

TEST(CheckOutput, NamesWhatIsWrongBeforeAnythingIsWritten) {
  TempDir dir;
  const std::string file = dir.write("file", "x");
  EXPECT_TRUE(contains(reasonOf([&] { checkOutputFile(file + "/plan.json"); }), "is a file"));
  EXPECT_TRUE(
      contains(reasonOf([&] { checkOutputFile(dir.file("none/plan.json")); }), "does not exist"));
  EXPECT_TRUE(contains(reasonOf([&] { checkOutputFile(dir.path().string()); }), "directory"));
  EXPECT_TRUE(contains(reasonOf([&] { checkOutputDirectory(file + "/out/deeper"); }),
                       "'" + file + "' is a file, not a directory"));
  EXPECT_TRUE(contains(reasonOf([&] { checkOutputDirectory(file); }), "not a directory"));
  checkOutputDirectory(dir.file("new/deeper"));  // creatable
  checkOutputFile(dir.file("plan.json"));
  if (::geteuid() != 0) {  // root writes anywhere
    std::filesystem::create_directory(dir.file("locked"));
    std::filesystem::permissions(dir.file("locked"), std::filesystem::perms::owner_read |
                                                         std::filesystem::perms::owner_exec);
    EXPECT_TRUE(
        contains(reasonOf([&] { checkOutputFile(dir.file("locked/plan.json")); }), "not writable"));
    EXPECT_TRUE(
        contains(reasonOf([&] { checkOutputDirectory(dir.file("locked/out")); }), "not writable"));
    std::filesystem::permissions(dir.file("locked"), std::filesystem::perms::owner_all);
  }
}

TEST(RemoveStaleTemporaries, RemovesOnlyOldTemporaryFiles) {
  TempDir dir;
  const std::string old = dir.write(".x.roadmap.tmp-999999-0", "partial");
  const std::string fresh = dir.write(".x.roadmap.tmp-999998-1", "partial");
  const std::string other = dir.write("x.roadmap", "kept");
  const auto hourAgo = std::filesystem::file_time_type::clock::now() - std::chrono::hours(1);
  std::filesystem::last_write_time(old, hourAgo);
  std::filesystem::last_write_time(other, hourAgo);
  EXPECT_EQ(removeStaleTemporaries(dir.path().string()), 1u);
  EXPECT_FALSE(std::filesystem::exists(old));
  EXPECT_TRUE(std::filesystem::exists(fresh));
  EXPECT_TRUE(std::filesystem::exists(other));
}

TEST(WriteFileAtomically, AStopSignalDuringTheWriteLeavesNoTemporary) {
  // Before: SIGTERM while `export` or `view` wrote left a partial ".<name>.tmp-<pid>-<n>" beside
  // the output, which nothing removes. The writer holds the stop signals until it has renamed
  // (or removed) its temporary file; the process then ends as the signal says.
  TempDir dir;
  const std::string path = dir.file("out.json");
  const std::string contents(4 << 20, 'x');
  writeFileAtomically(path, contents);  // there even if no child gets as far as a rename
  for (const int delayMicroseconds : {2000, 5000, 11000, 23000}) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (;;) writeFileAtomically(path, contents);
    }
    ::usleep(delayMicroseconds);
    ::kill(child, SIGTERM);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
      EXPECT_EQ(entry.path().filename(), "out.json") << "left behind after " << delayMicroseconds
                                                     << " us";
  }
  EXPECT_EQ(readTextFile(path).size(), contents.size());
}

TEST(WriteFilesAtomically, AFailureLeavesEveryFileOfTheSetAsItWas) {
  // Before: a bench's reports were written one by one, and a full disk at runs.json left the new
  // runs.csv beside the earlier bench's runs.json and summary.md.
  TempDir dir;
  writeFilesAtomically({{dir.file("a.csv"), "old a"}, {dir.file("b.json"), "old b"}});
  ASSERT_EQ(::mkfifo(dir.file("c.md").c_str(), 0600), 0);  // the third cannot be written
  EXPECT_THROW(writeFilesAtomically({{dir.file("a.csv"), "new a"},
                                     {dir.file("b.json"), "new b"},
                                     {dir.file("c.md"), "new c"}}),
               Error);
  EXPECT_EQ(readTextFile(dir.file("a.csv")), "old a");
  EXPECT_EQ(readTextFile(dir.file("b.json")), "old b");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    ++files;
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  }
  EXPECT_EQ(files, 3);
  writeFilesAtomically({{dir.file("a.csv"), "new a"}, {dir.file("b.json"), "new b"}});
  EXPECT_EQ(readTextFile(dir.file("a.csv")), "new a");
  EXPECT_EQ(readTextFile(dir.file("b.json")), "new b");
}
