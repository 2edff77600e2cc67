// Hostile inputs that involve processes and output folders (docs/hostile-inputs.md): a CLI
// started and signalled by the test (interrupted runs, shards that must die with their bench and
// be stopped once), names of the parent process, C1 characters in result lines, links planted in
// an output folder, and checks that must come before the work.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "rearrange/core/file_io.hpp"
#include "support/cli_run.hpp"
#include "support/hostile_input.hpp"

namespace rearrange::testing {
namespace {

/// Starts the CLI with `argv` (stdout to `out` and stderr to `err`, /dev/null by default; stderr
/// the descriptor `errFd` instead when it is >= 0) in a process group of its own, as a shell
/// starts a job (its pid is the group's id), and returns its pid.
pid_t startCli(const std::vector<std::string>& argv, const std::string& out = "/dev/null",
               const std::string& err = "/dev/null", int errFd = -1) {
  std::vector<std::string> full = {REARRANGE_CLI};
  full.insert(full.end(), argv.begin(), argv.end());
  std::vector<char*> args;
  for (const std::string& a : full) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (errFd >= 0)
    posix_spawn_file_actions_adddup2(&actions, errFd, 2);
  else
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, args[0], &actions, &attributes, args.data(), environ), 0);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

/// Waits for `pid` to end: its exit code, or 128 + the signal that killed it.
int exitCodeOf(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Starts the CLI with `argv`, sends it `signal` after `seconds`, and returns its exit code.
int interruptedExitCode(const std::vector<std::string>& argv, double seconds, int signal) {
  const pid_t pid = startCli(argv);
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  ::kill(pid, signal);
  return exitCodeOf(pid);
}

TEST_F(HostileInput, ViewReadsItsInputWithinTheJsonBounds) {
  // Before: `view` told a problem from a scene with a parse of no depth bound, which built the
  // whole document (20 M nested arrays: over a gigabyte) before the bounded reader refused it.
  const int depth = 20'000'000;
  std::ofstream(dir_.file("deep.json")) << std::string(depth, '[') << std::string(depth, ']');
  const std::string deep = dir_.file("deep.json"), page = dir_.file("page.html");
  // `robot` told a scene from a planning file the same way (60 M `[`: 4.3 GB), with --check too.
  const std::vector<std::vector<std::string>> commands = {
      {"view", deep, "--out", page}, {"robot", deep}, {"robot", deep, "--check"}};
  for (const std::vector<std::string>& command : commands) {
    std::vector<char*> argv = {const_cast<char*>(REARRANGE_CLI)};
    for (const std::string& a : command) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      const rlimit memory = {rlim_t{1} << 30, rlim_t{1} << 30};  // 1 GiB
      ::setrlimit(RLIMIT_AS, &memory);
      ::execv(REARRANGE_CLI, argv.data());
      ::_exit(127);
    }
    EXPECT_EQ(exitCodeOf(pid), 2) << command[0] << ": not refused within 1 GiB";
  }
  EXPECT_FALSE(fs::exists(page));
}

TEST_F(HostileInput, EmittedProblemFilesAreCheckedBeforeTheWork) {
  // Before: the environment was built and run 0's problem written, then run 1's path, a
  // directory, was refused: a late failure, and half the problems written.
  fs::create_directories(dir_.file("problems/tabletop_k2_run1.json"));
  expectRefused({"an emitted problem file that is a directory",
                 bench({"--runs", "2", "--emit-problems", "{dir}/problems"}),
                 {"{dir}/problems/tabletop_k2_run1.json", "it is a directory"}});
}

TEST_F(HostileInput, ShardFoldersAreCheckedBeforeTheWork) {
  // Before: the environment was built, then each shard found that OUT/shards is a file.
  fs::create_directories(dir_.file("out"));
  std::ofstream(dir_.file("out/shards")) << "x";
  expectRefused({"a file where the shard folders go",
                 bench({"--jobs", "2"}),
                 {"{dir}/out/shards/0", "'{dir}/out/shards' is a file"}});
}

TEST_F(HostileInput, RoadmapRefusesACacheDirectoryItWouldNotUse) {
  // Before: the roadmap was built, a warning said it was not saved, and the command exited 0
  // naming a cache file it never wrote.
  fs::create_directories(dir_.file("shared"));
  fs::permissions(dir_.file("shared"), fs::perms::all);
  expectRefused({"roadmap into a cache directory others can write",
                 {"roadmap", kData + "/scenes/tabletop.json", "--vertices", "50", "--cache-dir",
                  "{dir}/shared"},
                 {"{dir}/shared: cannot use the cache directory", "others can write into it"}});
}

TEST_F(HostileInput, RoadmapRefusesACacheDirectoryBelowAFolderOthersCanWrite) {
  // Before: only the cache directory was checked, not the folders above it: in one others can
  // write into (not sticky, as /tmp is), they could put their own directory in its place.
  fs::create_directories(dir_.file("open/cache"));
  fs::permissions(dir_.file("open/cache"), fs::perms::owner_all);
  fs::permissions(dir_.file("open"), fs::perms::all);
  expectRefused({"roadmap into a cache directory below a folder others can write",
                 {"roadmap", kData + "/scenes/tabletop.json", "--vertices", "50", "--cache-dir",
                  "{dir}/open/cache"},
                 {"{dir}/open/cache: cannot use the cache directory",
                  "others can write into the folder '" +
                      fs::weakly_canonical(dir_.file("open")).string() +
                      "' above it, which is not sticky"}});
}

TEST_F(HostileInput, RoadmapFailsWhenItsCacheFileCannotBeWritten) {
  // Before: with a directory where the cache file goes, the roadmap was built, a warning said it
  // was not saved, and the command exited 0 naming the file.
  const std::vector<std::string> roadmap = {"roadmap", kData + "/scenes/tabletop.json",
                                            "--vertices", "50", "--cache-dir"};
  std::vector<std::string> first = roadmap;
  first.push_back(dir_.file("first"));
  const CliRun made = runCli(first);
  ASSERT_EQ(made.exitCode, 0) << made.err;
  const std::string name =
      fs::path(nlohmann::json::parse(made.out.substr(made.out.rfind('{'))).at("cache_file")
                   .get<std::string>())
          .filename()
          .string();
  fs::create_directories(dir_.file("second/" + name));
  std::vector<std::string> second = roadmap;
  second.push_back(dir_.file("second"));
  const CliRun r = runCli(second);
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, dir_.file("second/" + name) + ": the roadmap was built but could "
                                                            "not be saved there"))
      << r.err;
  EXPECT_EQ(r.out.find('{'), std::string::npos) << r.out;
}

TEST_F(HostileInput, AParentPidThatIsNotTheParentIsRefusedAndSaysSo) {
  // Before: REARRANGE_PARENT_PID (the tie of a shard to its bench) naming another process than
  // the parent killed any command at once and silently (SIGKILL).
  ::setenv("REARRANGE_PARENT_PID", "1", 1);
  expectRefused({"a parent pid that is not the parent's",
                 {"version"},
                 {"REARRANGE_PARENT_PID=1", "not this one's parent", "unset it"}});
  // Before: a value that is no number was told it "names a process".
  for (const char* value : {"abc", "0x10", "-1", "012"}) {
    ::setenv("REARRANGE_PARENT_PID", value, 1);
    expectRefused(
        {"a parent pid that is no process id",
         {"version"},
         {"REARRANGE_PARENT_PID=" + std::string(value), "is not a process id", "unset it"}});
  }
  ::unsetenv("REARRANGE_PARENT_PID");
}

/// `validate` of the shipped plan copied to `plan`, a name holding the bytes `raw`: the result
/// line holds `escaped` where the name has them, never `raw`, and still reads as the name.
void expectNameEscapedInTheJsonLine(const std::string& plan, const std::string& raw,
                                    const std::string& escaped) {
  fs::copy_file(kPlan, plan);
  const CliRun r = runCli({"validate", kProblem, plan});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(contains(r.out, raw)) << r.out;
  const std::string line = r.out.substr(r.out.rfind('{'));
  EXPECT_TRUE(contains(line, escaped)) << line;
  EXPECT_EQ(nlohmann::json::parse(line).at("plan"), plan) << line;
}

TEST_F(HostileInput, AC1ControlCharacterIsEscapedInTheJsonLine) {
  // Before: U+009B (the 8-bit CSI, bytes C2 9B) in a file name reached the terminal raw in the
  // JSON line, which escaped only C0 controls.
  expectNameEscapedInTheJsonLine(dir_.file("plan-\xc2\x9b" "31mRED.json"), "\xc2\x9b",
                                 "plan-\\u009b31mRED.json");
}

TEST_F(HostileInput, ABidirectionalControlIsEscapedInTheJsonLine) {
  // Before: U+202E (the right-to-left override, bytes E2 80 AE) in a file name reached the
  // terminal raw, and showed the rest of the line reversed.
  expectNameEscapedInTheJsonLine(dir_.file("plan-\xe2\x80\xae" "nosj.json"), "\xe2\x80\xae",
                                 "plan-\\u202enosj.json");
}

TEST_F(HostileInput, ADelCharacterIsEscapedInTheJsonLine) {
  // Before: DEL (0x7f) in a file name became "\x7f" on the way to the terminal, an escape JSON
  // does not have, so the result line no longer parsed.
  expectNameEscapedInTheJsonLine(dir_.file("plan-\x7f.json"), "\x7f", "plan-\\u007f.json");
}

TEST_F(HostileInput, ALinkInAnOutputFolderIsReplacedNotWrittenThrough) {
  // Before: a report (summary.md of `bench merge`, runs.csv of `bench`, a view gathered from a
  // shard, an emitted problem) was renamed over the target of a link put in the folder bench
  // fills, and the shards wrote into the folder a link at OUT/shards/0 named.
  std::ofstream(dir_.file("victim.txt")) << "precious";
  fs::create_directories(dir_.file("elsewhere"));
  const auto plant = [&](const std::string& link, const std::string& target) {
    fs::create_directories(fs::path(dir_.file(link)).parent_path());
    fs::create_symlink(dir_.file(target), dir_.file(link));
  };
  plant("merged/summary.md", "victim.txt");
  plant("out/runs.csv", "victim.txt");
  plant("views/views/tabletop_k2.plan.json", "victim.txt");
  plant("views/shards/0", "elsewhere");
  plant("emit/tabletop_k2_run0.json", "victim.txt");
  const CliRun merge = runCli({"bench", "merge", runsFolder("a", {planarRun()}, someProtocol()),
                               "--out", dir_.file("merged")});
  EXPECT_EQ(merge.exitCode, 0) << merge.err;
  const CliRun planar =
      runCli({"bench", "--env", "planar", "--objects", "2", "--runs", "1", "--methods", "fmrs",
              "--work-limit", "1000", "--no-plots", "--out", dir_.file("out")});
  EXPECT_EQ(planar.exitCode, 0) << planar.err;
  const CliRun views =
      runCli({"bench", "--env", "tabletop", "--objects", "2", "--runs", "1", "--methods", "fmrs",
              "--vertices", "300", "--jobs", "2", "--view", "--no-plots", "--cache-dir",
              sharedCliCacheDir(), "--out", dir_.file("views"), "--emit-problems",
              dir_.file("emit")});
  EXPECT_EQ(views.exitCode, 0) << views.err;
  EXPECT_EQ(readTextFile(dir_.file("victim.txt")), "precious");
  EXPECT_TRUE(fs::is_empty(dir_.file("elsewhere")));
  for (const char* written :
       {"merged/summary.md", "out/runs.csv", "views/views/tabletop_k2.plan.json",
        "views/shards/0/runs.json", "emit/tabletop_k2_run0.json"})
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir_.file(written)))) << written;
}

TEST_F(HostileInput, AnEmptyDataDirectoryIsUnsetNotTheWorkingDirectory) {
  // Before: REARRANGE_DATA_DIR= made the plot script scripts/plot_bench.py, relative: bench ran
  // the one in the working directory.
  const std::string cwd = dir_.file("cwd");
  fs::create_directories(cwd + "/scripts");
  std::ofstream(cwd + "/scripts/plot_bench.py") << "open('PWNED', 'w').write('ran')\n";
  const fs::path before = fs::current_path();
  fs::current_path(cwd);
  ::setenv("REARRANGE_DATA_DIR", "", 1);
  const CliRun r = runCli({"bench", "--env", "planar", "--objects", "2", "--runs", "1", "--methods",
                           "fmrs", "--work-limit", "1000", "--out", dir_.file("b")});
  ::unsetenv("REARRANGE_DATA_DIR");
  fs::current_path(before);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(fs::exists(cwd + "/PWNED")) << "a script of the working directory ran";
  EXPECT_TRUE(fs::exists(dir_.file("b") + "/runs.json"));
}

TEST_F(HostileInput, AnOutputFolderIsWrittenByOneBenchAtATime) {
  // Before: two benches (or a bench and a merge) with one --out interleaved their reports.
  const std::string busy = dir_.file("busy");
  fs::create_directory(busy);
  const int held = ::open(busy.c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);
  const std::string runs = runsFolder("runs", {planarRun()}, someProtocol());
  const std::string why = "another rearrange bench is writing into this folder";
  expectRefused({"a bench into a folder another bench holds",
                 {"bench", "--env", "planar", "--objects", "2", "--runs", "1", "--methods", "fmrs",
                  "--work-limit", "1000", "--out", "{dir}/busy"},
                 {"{dir}/busy", why}});
  expectRefused({"a merge into a folder another bench holds",
                 {"bench", "merge", runs, "--out", "{dir}/busy"},
                 {"{dir}/busy", why}});
  ::close(held);
  const CliRun r = runCli({"bench", "merge", runs, "--out", busy});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(busy + "/runs.json"));
}

TEST_F(HostileInput, AnOutputFolderThroughALinkIsTheOneTheKernelWrites) {
  // Before: `L/../o` was locked and made as its lexical form, `./o` beside L, while the kernel
  // wrote the reports into o beside L's target: a bench holding that folder did not stop a
  // second one, and a folder nobody named was made (and left by a killed bench).
  fs::create_directories(dir_.file("deep/a/b"));
  fs::create_directory(dir_.file("deep/a/busy"));
  fs::create_directory_symlink(dir_.file("deep/a/b"), dir_.file("L"));
  const std::string busy = dir_.file("deep/a/busy");
  const int held = ::open(busy.c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);
  const std::string runs = runsFolder("runs", {planarRun()}, someProtocol());
  expectRefused({"a merge through a link into a folder another bench holds",
                 {"bench", "merge", runs, "--out", "{dir}/L/../busy"},
                 {"{dir}/L/../busy", "another rearrange bench is writing into this folder"}});
  ::close(held);
  const CliRun r = runCli({"bench", "merge", runs, "--out", dir_.file("L/../m")});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_.file("deep/a/m/runs.json")));
  for (const char* unnamed : {"busy", "m", ".busy.lock", ".m.lock"})
    EXPECT_FALSE(fs::exists(fs::symlink_status(dir_.file(unnamed)))) << unnamed;
}

TEST_F(HostileInput, ALockFileThatIsALinkIsSaidToBeOne) {
  // Before: "cannot open its lock file ...: Too many levels of symbolic links" (O_NOFOLLOW's
  // ELOOP) of a link to a regular file.
  std::ofstream(dir_.file("target")) << "x";
  fs::create_symlink(dir_.file("target"), dir_.file(".o.lock"));
  expectRefused(
      {"a lock file that is a link",
       {"bench", "merge", runsFolder("runs", {planarRun()}, someProtocol()), "--out", "{dir}/o"},
       {"its lock file '{dir}/.o.lock' is a symbolic link"}});
  EXPECT_EQ(readTextFile(dir_.file("target")), "x");
}

TEST_F(HostileInput, AnOutputFolderIsHeldByItsNameNotItsInode) {
  // Before: the lock was the folder's inode. With a bench writing into OUT, OUT renamed away and
  // made again was a free folder to a second bench or merge, which wrote its reports into the
  // folder the first bench was writing into too.
  const std::string out = dir_.file("out");
  const pid_t first =
      startCli({"bench", "--env", "planar", "--objects", "2", "--runs", "1000000", "--methods",
                "fmrs", "--work-limit", "1000", "--no-plots", "--out", out});
  for (int i = 0; i < 200 && !fs::exists(out); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // it locks as it makes it
  fs::rename(out, dir_.file("old"));
  fs::create_directory(out);
  fs::create_directory_symlink(dir_.path(), dir_.file("link"));
  const std::string runs = runsFolder("runs", {planarRun()}, someProtocol());
  // The same name, by other spellings too: through a linked parent, with "." and a final "/".
  for (const std::string& spelling : {out, dir_.file("link/out"), dir_.file("./out/")}) {
    const CliRun r = runCli({"bench", "merge", runs, "--out", spelling});
    EXPECT_EQ(r.exitCode, 2) << spelling << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "another rearrange bench is writing into this folder")) << r.err;
    EXPECT_FALSE(fs::exists(out + "/runs.json")) << spelling;
  }
  ::kill(first, SIGTERM);
  EXPECT_EQ(exitCodeOf(first), 128 + SIGTERM);
  EXPECT_TRUE(fs::exists(out + "/runs.json"));  // the first bench's, written by name
  // Once it has ended, the folder is free and no lock file is left beside it.
  const CliRun r = runCli({"bench", "merge", runs, "--out", out});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  for (const auto& entry : fs::directory_iterator(dir_.path()))
    EXPECT_NE(entry.path().extension(), ".lock") << entry.path();
}

TEST_F(HostileInput, AViewOfAnEarlierBenchIsNeverKept) {
  // Before: a cell whose page an earlier bench into the same --out had left kept that page, so
  // the views showed another seed's instance than the report.
  std::string problems[2];
  for (const int seed : {1, 2}) {
    const CliRun r = runCli({"bench", "--env", "tabletop", "--objects", "2", "--runs", "1",
                             "--methods", "birrt-fmrs", "--vertices", "300", "--seed",
                             std::to_string(seed), "--view", "--no-plots", "--cache-dir",
                             sharedCliCacheDir(), "--out", dir_.file("out")});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    problems[seed - 1] = readTextFile(dir_.file("out/views/tabletop_k2.problem.json"));
  }
  EXPECT_NE(problems[0], problems[1]) << "the view of seed 1 was kept for seed 2";
}

TEST_F(HostileInput, AnInterruptedBenchWritesTheRunsItFinished) {
  // Before: SIGINT or SIGTERM ended bench at once, and every run it had finished was lost.
  for (const auto& [jobs, signal] : {std::pair{"1", SIGINT}, std::pair{"2", SIGTERM}}) {
    const std::string out = dir_.file(std::string("out") + jobs);
    const int code = interruptedExitCode(
        {"bench", "--env", "planar", "--objects", "2", "--runs", "1000000", "--methods", "fmrs",
         "--work-limit", "1000", "--jobs", jobs, "--no-plots", "--out", out},
        1.5, signal);
    EXPECT_EQ(code, 128 + signal) << "--jobs " << jobs;
    ASSERT_TRUE(fs::exists(out + "/runs.json")) << "--jobs " << jobs;
    const nlohmann::json runs = nlohmann::json::parse(readTextFile(out + "/runs.json")).at("runs");
    std::set<int> shards;
    for (const nlohmann::json& run : runs) shards.insert(run.at("run").get<int>() % 2);
    EXPECT_FALSE(runs.empty()) << "--jobs " << jobs;
    // With two shards, each shard's runs (even and odd run indices) are in the report.
    if (std::string(jobs) == "2") {
      EXPECT_EQ(shards.size(), 2u);
    }
    EXPECT_TRUE(fs::exists(out + "/summary.md")) << "--jobs " << jobs;
  }
}

/// The children of process `pid` (Linux: /proc/<pid>/task/<pid>/children).
std::vector<pid_t> childrenOf(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::vector<pid_t> out;
  for (pid_t child; in >> child;) out.push_back(child);
  return out;
}

/// True while `pid` runs (a zombie, ended but not yet reaped, does not).
bool running(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z';
}

/// The two shards of `bench`, once both have started (fewer if they did not within 10 s).
std::vector<pid_t> shardsOf(pid_t bench) {
  std::vector<pid_t> shards;
  for (int i = 0; i < 200 && shards.size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    shards = childrenOf(bench);
  }
  return shards;
}

/// Expects every one of `shards` to end within 5 s (their bench has ended); kills any left.
void expectNoneOutlivesItsBench(const std::vector<pid_t>& shards) {
  for (pid_t shard : shards) {
    for (int i = 0; i < 100 && running(shard); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_FALSE(running(shard)) << "shard " << shard << " outlived its parent";
    if (running(shard)) ::kill(shard, SIGKILL);
  }
}

/// `bench --jobs 2` of runs that never end on their own, into `out`.
std::vector<std::string> endlessBench(const std::string& out) {
  return {"bench", "--env",        "planar", "--objects", "2", "--runs",     "1000000", "--methods",
          "fmrs",  "--work-limit", "1000",   "--jobs",    "2", "--no-plots", "--out",   out};
}

TEST_F(HostileInput, BenchShardsDieWithTheirParent) {
  // Before: `bench --jobs 2` killed (here by SIGKILL, which it cannot handle) left its shard
  // processes running to the end of their runs.
  const pid_t parent =
      startCli({"bench", "--env", "planar", "--objects", "16", "--runs", "100000", "--methods",
                "birrt-fmrs", "--jobs", "2", "--no-plots", "--out", dir_.file("out")});
  const std::vector<pid_t> shards = shardsOf(parent);
  ::kill(parent, SIGKILL);
  exitCodeOf(parent);
  ASSERT_EQ(shards.size(), 2u) << "the shards did not start";
  expectNoneOutlivesItsBench(shards);
}

TEST_F(HostileInput, AStopSignalToTheWholeProcessGroupStopsEachShardOnce) {
  // Before: the shards were in the bench's process group, so SIGTERM to the group (a service
  // manager's stop) reached each twice, from the sender and passed on by the bench; the second
  // ended a shard before it wrote its runs, which the report then lacked.
  for (const int signal : {SIGTERM, SIGINT}) {
    const std::string out = dir_.file("out" + std::to_string(signal));
    const pid_t bench = startCli(endlessBench(out));
    const std::vector<pid_t> shards = shardsOf(bench);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    ASSERT_EQ(shards.size(), 2u) << "the shards did not start";
    for (pid_t shard : shards) EXPECT_NE(::getpgid(shard), bench) << "in the bench's group";
    ::kill(-bench, signal);
    EXPECT_EQ(exitCodeOf(bench), 128 + signal);
    expectNoneOutlivesItsBench(shards);
    ASSERT_TRUE(fs::exists(out + "/runs.json")) << signal;
    const nlohmann::json runs = nlohmann::json::parse(readTextFile(out + "/runs.json")).at("runs");
    std::set<int> fromShard;
    for (const nlohmann::json& run : runs) fromShard.insert(run.at("run").get<int>() % 2);
    EXPECT_EQ(fromShard.size(), 2u) << "signal " << signal << ": a shard's runs are missing";
  }
}

TEST_F(HostileInput, ASecondSigtermStillWritesTheReport) {
  // Before: the handler reset itself, so the copy `timeout` sends to the process group moments
  // after the one to the process ended bench before it wrote anything (with and without shards).
  for (const bool shards : {false, true}) {
    std::vector<std::string> argv = endlessBench(dir_.file(shards ? "sharded" : "single"));
    if (!shards) argv.erase(std::find(argv.begin(), argv.end(), "--jobs"), argv.end() - 3);
    const pid_t bench = startCli(argv);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    ::kill(bench, SIGTERM);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ::kill(bench, SIGTERM);
    EXPECT_EQ(exitCodeOf(bench), 128 + SIGTERM) << (shards ? "--jobs 2" : "one process");
    EXPECT_TRUE(fs::exists(dir_.file(shards ? "sharded/runs.json" : "single/runs.json")))
        << (shards ? "--jobs 2" : "one process") << ": the report is lost";
  }
}

TEST_F(HostileInput, AShardReportOfAnEarlierBenchIsNeverMerged) {
  // Before: a shard that ended without writing its runs left in its folder the runs.json of an
  // earlier bench into the same --out, and that was merged as if this bench had made it.
  bench::RunRecord stale = planarRun();
  stale.run = 999999;
  for (const char* shard : {"0", "1"})
    runsFolder(std::string("out/shards/") + shard, {stale}, someProtocol());
  const pid_t bench = startCli(endlessBench(dir_.file("out")));
  const std::vector<pid_t> shards = shardsOf(bench);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(shards.size(), 2u) << "the shards did not start";
  ::kill(shards[0], SIGKILL);  // it ends without its report
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::kill(bench, SIGTERM);
  EXPECT_EQ(exitCodeOf(bench), 128 + SIGTERM);
  const nlohmann::json runs =
      nlohmann::json::parse(readTextFile(dir_.file("out/runs.json"))).at("runs");
  EXPECT_FALSE(runs.empty());
  for (const nlohmann::json& run : runs)
    EXPECT_NE(run.at("run").get<int>(), stale.run) << "an earlier bench's run was merged";
}

TEST_F(HostileInput, AClosedPipeNeverEndsABenchBeforeItsReport) {
  // Before: with stderr a pipe whose reader had gone (`bench ... 2>&1 | head`), the next progress
  // line ended bench by SIGPIPE (exit 141), and every finished run was lost.
  int pipe[2];
  ASSERT_EQ(::pipe(pipe), 0);
  ::close(pipe[0]);
  const std::string out = dir_.file("out");
  const pid_t bench =
      startCli({"bench", "--env", "planar", "--objects", "2", "--runs", "20", "--methods", "fmrs",
                "--work-limit", "1000", "--no-plots", "--out", out},
               "/dev/null", "", pipe[1]);
  ::close(pipe[1]);
  EXPECT_EQ(exitCodeOf(bench), 0);
  ASSERT_TRUE(fs::exists(out + "/runs.json"));
  EXPECT_EQ(nlohmann::json::parse(readTextFile(out + "/runs.json")).at("runs").size(), 20u);
}

TEST_F(HostileInput, AResultThatCannotBeWrittenIsAFailure) {
  // Before: with stdout on a full disk (/dev/full), the result line was lost and the command
  // exited 0.
  const std::string err = dir_.file("err.txt");
  EXPECT_EQ(exitCodeOf(startCli(validate({}), "/dev/full", err)), 2);
  EXPECT_TRUE(contains(readTextFile(err), "error: writing the standard output failed"))
      << readTextFile(err);
}

TEST_F(HostileInput, AHangupStopsABenchAsATermDoes) {
  // Before: SIGHUP (the terminal closed) ended bench at once, with and without shards, and
  // every finished run was lost.
  for (const bool shards : {false, true}) {
    std::vector<std::string> argv = endlessBench(dir_.file(shards ? "sharded" : "single"));
    if (!shards) argv.erase(std::find(argv.begin(), argv.end(), "--jobs"), argv.end() - 3);
    EXPECT_EQ(interruptedExitCode(argv, 1.5, SIGHUP), 128 + SIGHUP);
    EXPECT_TRUE(fs::exists(dir_.file(shards ? "sharded/runs.json" : "single/runs.json")))
        << (shards ? "--jobs 2" : "one process") << ": the report is lost";
  }
}

TEST_F(HostileInput, AStopWhileTheEnvironmentIsPreparedEndsAtOnce) {
  // Before: the stop was looked at between runs only, so SIGTERM during the environment's
  // build (here 20 s and more) was acted on when the build ended, minutes later by default.
  // Then the stop ended it at once but left the empty --out folder and its lock file, as did
  // SIGUSR2 (no handler: its default action), and SIGTERM to the group of a --jobs bench.
  const std::string err = dir_.file("err.txt");
  for (const auto& [signal, jobs] : {std::pair{SIGTERM, "1"}, {SIGUSR2, "1"}, {SIGTERM, "2"}}) {
    SCOPED_TRACE("signal " + std::to_string(signal) + ", --jobs " + jobs);
    std::vector<std::string> argv;
    for (const std::string& a :
         bench({"--methods", "fmrs", "--cache-dir", "{dir}/fresh_cache", "--jobs", jobs}))
      argv.push_back(expand(a, dir_.path().string()));
    const pid_t process = startCli(argv, "/dev/null", err);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    const auto stopped = std::chrono::steady_clock::now();
    ::kill(std::string(jobs) == "2" ? -process : process, signal);
    EXPECT_EQ(exitCodeOf(process), 128 + signal);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - stopped).count(),
              5.0);
    EXPECT_TRUE(contains(readTextFile(err), "interrupted (signal " + std::to_string(signal) +
                                                ") while preparing the environments: no run "
                                                "was made"))
        << readTextFile(err);
    EXPECT_FALSE(fs::exists(dir_.file("out"))) << "the empty folder the bench made is left";
    EXPECT_FALSE(fs::exists(dir_.file(".out.lock"))) << "its lock file is left";
  }
}

TEST_F(HostileInput, AStoppedMergeLeavesNoFolderOrLockFile) {
  // Before: `bench merge` had no stop handler, and SIGTERM left its --out folder and lock file.
  // Runs enough that reading them takes a while (tens of megabytes).
  bench::BenchmarkProtocol protocol = someProtocol();
  protocol.runsPerCell = 60000;
  std::vector<bench::RunRecord> runs;
  for (int i = 0; i < protocol.runsPerCell; ++i) {
    bench::RunRecord run = planarRun();
    run.run = i;
    runs.push_back(seeded(run));
  }
  const std::string folder = runsFolder("many", runs, protocol);
  const std::string err = dir_.file("err.txt");
  const pid_t merge =
      startCli({"bench", "merge", folder, "--no-plots", "--out", dir_.file("m")}, "/dev/null", err);
  // The lock file is made once the handler is in place, before the runs are read.
  while (!fs::exists(dir_.file(".m.lock")) && ::waitpid(merge, nullptr, WNOHANG) == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(merge, SIGTERM);
  EXPECT_EQ(exitCodeOf(merge), 128 + SIGTERM) << readTextFile(err);
  EXPECT_TRUE(contains(readTextFile(err), "interrupted (signal 15) before the merge ended"))
      << readTextFile(err);
  EXPECT_FALSE(fs::exists(dir_.file("m")));
  EXPECT_FALSE(fs::exists(dir_.file(".m.lock")));
}

/// True when the process `pid` catches `signal` (its SigCgt mask in /proc); false once it is gone.
bool catches(pid_t pid, int signal) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("SigCgt:", 0) == 0)
      return (std::stoull(line.substr(7), nullptr, 16) >> (signal - 1)) & 1u;
  return false;
}

TEST_F(HostileInput, AStopBeforeTheCommandsWorkEndsItSayingSo) {
  // Before: bench and bench merge set their handler only after reading their arguments, and a
  // stop in their first tens of milliseconds ended them by the default action, without a word
  // (here the arguments are refused: the handler was never set). It is set as main() starts.
  bool interrupted = false;
  for (int attempt = 0; attempt < 20 && !interrupted; ++attempt) {
    const std::string err = dir_.file("err.txt");
    const pid_t bench =
        startCli({"bench", "--objects", "0", "--out", dir_.file("o")}, "/dev/null", err);
    bool caught = false;
    while (!(caught = catches(bench, SIGTERM)) && ::waitpid(bench, nullptr, WNOHANG) == 0) {
    }
    if (!caught) continue;  // it ended (and was reaped) between two looks at its handlers
    ::kill(bench, SIGTERM);
    const int code = exitCodeOf(bench);
    if (code == 2) continue;  // it ended on its own first
    EXPECT_EQ(code, 128 + SIGTERM) << readTextFile(err);
    EXPECT_TRUE(
        contains(readTextFile(err),
                 "interrupted (signal 15) before the command's work began: nothing was done"))
        << readTextFile(err);
    interrupted = true;
  }
  EXPECT_TRUE(interrupted) << "each attempt ended before the signal came";
  EXPECT_FALSE(fs::exists(dir_.file("o")));
}

TEST_F(HostileInput, AShardThatDiesLosesOnlyItsOwnRunsAndIsNamed) {
  // Before: one shard killed (the OOM killer's SIGKILL) made bench wait for the others, then
  // throw every run away: "a shard process failed (exit 4)", no report.
  const std::string out = dir_.file("out"), err = dir_.file("err.txt");
  const pid_t bench =
      startCli({"bench", "--env", "planar", "--objects", "2", "--runs", "4000", "--methods", "fmrs",
                "--work-limit", "1000", "--jobs", "2", "--no-plots", "--out", out},
               "/dev/null", err);
  const std::vector<pid_t> shards = shardsOf(bench);
  ASSERT_EQ(shards.size(), 2u) << "the shards did not start";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // Shard 0: the one whose command line names OUT/shards/0.
  const auto first = std::find_if(shards.begin(), shards.end(), [&](pid_t shard) {
    std::ifstream in("/proc/" + std::to_string(shard) + "/cmdline");
    const std::string line((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return line.find(out + "/shards/0") != std::string::npos;
  });
  ASSERT_NE(first, shards.end());
  ::kill(*first, SIGKILL);
  EXPECT_EQ(exitCodeOf(bench), 2);
  const std::string message = readTextFile(err);
  EXPECT_TRUE(contains(message, "a shard process failed: shard 0 (" + out +
                                    "/shards/0) was killed by signal 9"))
      << message;
  EXPECT_TRUE(contains(message, "its runs are not in the report")) << message;
  ASSERT_TRUE(fs::exists(out + "/runs.json"));
  const nlohmann::json runs = nlohmann::json::parse(readTextFile(out + "/runs.json")).at("runs");
  EXPECT_EQ(runs.size(), 2000u) << "shard 1's runs";
  for (const nlohmann::json& run : runs) EXPECT_EQ(run.at("run").get<int>() % 2, 1);
}

}  // namespace
}  // namespace rearrange::testing
