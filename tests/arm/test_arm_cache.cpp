// Tests of RoadmapCache (arm/roadmap_cache.hpp): a second build with the same key loads the
// same environment; corrupt, truncated, foreign and mismatched files are reported and rejected;
// labels are saved and loaded; the key follows the files and the options.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "rearrange/arm/arm_labels.hpp"
#include "rearrange/arm/arm_roadmap.hpp"
#include "rearrange/arm/roadmap_cache.hpp"
#include "rearrange/core/file_io.hpp"
#include "support/arm_test_scene.hpp"
#include "support/temp_dir.hpp"

namespace rearrange::arm {
namespace {

ArmRoadmapOptions smallOptions() {
  ArmRoadmapOptions o;
  o.vertices = 120;
  o.neighbors = 6;
  return o;
}

struct Env {
  testing::ArmTestDir dir;
  std::shared_ptr<const arm::ArmWorld> armWorld;
  std::unique_ptr<ArmRoadmap> built;

  Env() {
    armWorld = arm::ArmWorld::load(dir.scene("shelf-deep", 0.1, 2));
    built = buildArmRoadmap(*armWorld, smallOptions());
  }
  static Env& get() {
    static Env env;
    return env;
  }
};

/// A cache in a fresh directory of its own, with the log collected.
struct Cache {
  testing::ArmTestDir dir;
  std::vector<std::string> log;
  RoadmapCache cache;

  explicit Cache(const Env& env)
      : cache(dir.file("cache"), RoadmapCache::environmentKey(*env.armWorld, smallOptions()),
              [this](const std::string& line) { log.push_back(line); }) {}
  bool reported(const std::string& what) const {
    for (const std::string& line : log)
      if (line.find(what) != std::string::npos) return true;
    return false;
  }
};

void expectEqual(const ArmRoadmap& a, const ArmRoadmap& b) {
  ASSERT_EQ(a.pool.size(), b.pool.size());
  for (PoseId p = 0; p < static_cast<PoseId>(a.pool.size()); ++p) {
    EXPECT_EQ(a.pool.type(p), b.pool.type(p));
    EXPECT_TRUE(a.pool.X_WO(p).isApprox(b.pool.X_WO(p), 1e-12)) << p;
    EXPECT_EQ(a.pool.region(p), b.pool.region(p));
    ASSERT_EQ(a.grasps[p].size(), b.grasps[p].size());
    for (std::size_t g = 0; g < a.grasps[p].size(); ++g) {
      EXPECT_EQ(a.grasps[p][g].grasp, b.grasps[p][g].grasp);
      EXPECT_EQ(a.grasps[p][g].q, b.grasps[p][g].q);
      EXPECT_EQ(a.grasps[p][g].preGrasp, b.grasps[p][g].preGrasp);
    }
  }
  const roadmap::LabeledGraph& x = a.graph;
  const roadmap::LabeledGraph& y = b.graph;
  ASSERT_EQ(x.vertexCount(), y.vertexCount());
  ASSERT_EQ(x.edgeCount(), y.edgeCount());
  EXPECT_EQ(x.home(), y.home());
  EXPECT_TRUE(y.finalized());
  for (VertexId v = 0; v < static_cast<VertexId>(x.vertexCount()); ++v) {
    EXPECT_EQ(x.kind(v), y.kind(v));
    EXPECT_EQ(x.vertexPose(v), y.vertexPose(v));
    EXPECT_EQ(x.vertexGrasp(v), y.vertexGrasp(v));
    EXPECT_EQ(x.configuration(v), y.configuration(v));
    ASSERT_EQ(x.neighbors(v).size(), y.neighbors(v).size());
  }
  for (EdgeId e = 0; e < static_cast<EdgeId>(x.edgeCount()); ++e) {
    EXPECT_EQ(x.edgeSource(e), y.edgeSource(e));
    EXPECT_EQ(x.edgeTarget(e), y.edgeTarget(e));
  }
  for (PoseId p = 0; p < static_cast<PoseId>(a.pool.size()); ++p) {
    ASSERT_EQ(x.graspsAt(p).size(), y.graspsAt(p).size());
    for (std::size_t i = 0; i < x.graspsAt(p).size(); ++i)
      EXPECT_EQ(x.graspsAt(p)[i].approach, y.graspsAt(p)[i].approach);
  }
}

void corrupt(const std::string& path, std::size_t offset) {
  std::string bytes = readTextFile(path);
  ASSERT_LT(offset, bytes.size());
  bytes[offset] = static_cast<char>(bytes[offset] ^ 0x5A);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

TEST(RoadmapCache, SecondBuildWithTheSameKeyLoadsAnEqualEnvironment) {
  const Env& env = Env::get();
  Cache c(env);
  EXPECT_EQ(c.cache.loadRoadmap(*env.armWorld), nullptr) << "nothing cached yet";
  EXPECT_TRUE(c.log.empty()) << "a missing file is not an error";
  c.cache.saveRoadmap(*env.built);
  EXPECT_TRUE(std::filesystem::exists(c.cache.roadmapPath()));
  const std::unique_ptr<ArmRoadmap> loaded = c.cache.loadRoadmap(*env.armWorld);
  ASSERT_NE(loaded, nullptr);
  EXPECT_TRUE(c.log.empty());
  expectEqual(*env.built, *loaded);
  // No temporary file is left beside it.
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(c.cache.directory()))
    files += entry.is_regular_file();
  EXPECT_EQ(files, 1u);
}

TEST(RoadmapCache, AnUnwritableDirectoryIsWarnedOnceAndSkipped) {
  // Before: the save threw, and the run lost the environment it had built.
  const Env& env = Env::get();
  testing::ArmTestDir dir;
  std::ofstream(dir.file("file")) << "x";
  std::vector<std::string> log;
  const RoadmapCache cache(dir.file("file") + "/cache",
                           RoadmapCache::environmentKey(*env.armWorld, smallOptions()),
                           [&](const std::string& line) { log.push_back(line); });
  EXPECT_FALSE(cache.saveRoadmap(*env.built));
  EXPECT_FALSE(cache.saveRoadmap(*env.built));
  ASSERT_EQ(log.size(), 1u) << "one warning per process";
  EXPECT_NE(log[0].find("warning: cache: not using"), std::string::npos) << log[0];
  EXPECT_NE(log[0].find("is a file, not a directory"), std::string::npos) << log[0];
}

TEST(RoadmapCache, ADirectoryItCannotWriteIsWarnedAboutBeforeTheBuild) {
  // Before: a directory it can read but not write (/proc/self, even for root) was found when the
  // environment built was saved, seconds to minutes later.
  const Env& env = Env::get();
  std::vector<std::string> log;
  const RoadmapCache cache("/proc/self",
                           RoadmapCache::environmentKey(*env.armWorld, smallOptions()),
                           [&](const std::string& line) { log.push_back(line); });
  EXPECT_EQ(cache.loadRoadmap(*env.armWorld), nullptr);
  ASSERT_EQ(log.size(), 1u) << "warned at the load, before any build";
  EXPECT_NE(log[0].find("warning: cache: cannot write " + cache.roadmapPath()), std::string::npos)
      << log[0];
  EXPECT_NE(log[0].find("'/proc/self' is not writable"), std::string::npos) << log[0];
  EXPECT_FALSE(cache.saveRoadmap(*env.built));
  EXPECT_EQ(log.size(), 1u) << "one warning";
}

TEST(RoadmapCache, ADirectoryThatTakesNoFileIsWarnedAboutBeforeTheBuild) {
  // Before: a link to /proc/self/fd (mode dr-x------, which access() grants root) was found when
  // the environment built was saved, with "cannot create a temporary file ... No such file or
  // directory".
  const Env& env = Env::get();
  const testing::TempDir dir;
  const std::string procfd = dir.file("procfd");
  std::filesystem::create_directory_symlink("/proc/self/fd", procfd);
  std::vector<std::string> log;
  const RoadmapCache cache(procfd, RoadmapCache::environmentKey(*env.armWorld, smallOptions()),
                           [&](const std::string& line) { log.push_back(line); });
  EXPECT_EQ(cache.loadRoadmap(*env.armWorld), nullptr);
  ASSERT_EQ(log.size(), 1u) << "warned at the load, before any build";
  EXPECT_NE(log[0].find("warning: cache: cannot write " + cache.roadmapPath() +
                        " (cannot use the directory: no file can be created in '" + procfd +
                        "' (its file system takes none: No such file or directory))"),
            std::string::npos)
      << log[0];
}

TEST(RoadmapCache, ASaveReclaimsTemporaryFilesOfKilledWriters) {
  const Env& env = Env::get();
  Cache c(env);
  std::filesystem::create_directories(c.cache.directory());
  const std::string left = c.cache.directory() + "/." +
                           std::filesystem::path(c.cache.roadmapPath()).filename().string() +
                           ".tmp-4242-0";
  std::ofstream(left) << "half a roadmap";
  std::filesystem::last_write_time(
      left, std::filesystem::file_time_type::clock::now() - std::chrono::hours(2));
  EXPECT_TRUE(c.cache.saveRoadmap(*env.built));
  EXPECT_FALSE(std::filesystem::exists(left));
  EXPECT_TRUE(std::filesystem::exists(c.cache.roadmapPath()));
}

TEST(RoadmapCache, CorruptTruncatedAndForeignFilesAreReportedAndRejected) {
  const Env& env = Env::get();
  Cache c(env);
  c.cache.saveRoadmap(*env.built);
  const std::string path = c.cache.roadmapPath();
  const std::string good = readTextFile(path);

  corrupt(path, good.size() / 2);  // payload byte
  EXPECT_EQ(c.cache.loadRoadmap(*env.armWorld), nullptr);
  EXPECT_TRUE(c.reported("payload checksum"));

  writeFileAtomically(path, good);
  corrupt(path, 20);  // a key byte: the header checksum catches it
  EXPECT_EQ(c.cache.loadRoadmap(*env.armWorld), nullptr);
  EXPECT_TRUE(c.reported("header checksum"));

  writeFileAtomically(path, good.substr(0, good.size() - 100));
  EXPECT_EQ(c.cache.loadRoadmap(*env.armWorld), nullptr);
  EXPECT_TRUE(c.reported("truncated"));

  writeFileAtomically(path, good.substr(0, 20));
  EXPECT_EQ(c.cache.loadRoadmap(*env.armWorld), nullptr);
  EXPECT_TRUE(c.reported("shorter than its header"));

  // The magic's last byte changed: another format of this kind, as RRARMADD is to the .added
  // files' RRARMAD2.
  std::string otherFormat = good;
  otherFormat[7] = '1';
  writeFileAtomically(path, otherFormat);
  EXPECT_EQ(c.cache.loadRoadmap(*env.armWorld), nullptr);
  EXPECT_TRUE(c.reported("another format of this kind"));

  writeFileAtomically(path, "not a cache file at all, but long enough to hold a header......");
  EXPECT_EQ(c.cache.loadRoadmap(*env.armWorld), nullptr);
  EXPECT_TRUE(c.reported("not a cache file"));

  // A valid file of another environment renamed into place: its key does not match.
  RoadmapCache other(c.dir.file("cache"), c.cache.key() + 1);
  other.saveRoadmap(*env.built);
  std::filesystem::rename(other.roadmapPath(), path);
  EXPECT_EQ(c.cache.loadRoadmap(*env.armWorld), nullptr);
  EXPECT_TRUE(c.reported("another environment key"));

  // Rebuilt and saved again, it loads.
  c.cache.saveRoadmap(*env.built);
  const std::unique_ptr<ArmRoadmap> loaded = c.cache.loadRoadmap(*env.armWorld);
  ASSERT_NE(loaded, nullptr);
  expectEqual(*env.built, *loaded);
}

TEST(RoadmapCache, AGraspIdOutOfItsTypesSetIsRejectedAndRebuilt) {
  // Before: a file whose checksums matched loaded with grasp id 1000000, and the command failed
  // later with "grasp id 1000000 is out of range", naming neither the cache nor the problem.
  const Env& env = Env::get();
  Cache c(env);
  c.cache.saveRoadmap(*env.built);
  std::unique_ptr<ArmRoadmap> forged = c.cache.loadRoadmap(*env.armWorld);
  ASSERT_NE(forged, nullptr);
  const auto withGrasps = std::find_if(forged->grasps.begin(), forged->grasps.end(),
                                       [](const auto& configs) { return !configs.empty(); });
  ASSERT_NE(withGrasps, forged->grasps.end());
  withGrasps->front().grasp = 1000000;
  c.cache.saveRoadmap(*forged);
  EXPECT_EQ(c.cache.loadRoadmap(*env.armWorld), nullptr);
  EXPECT_TRUE(c.reported("has grasp id 1000000, out of its type's grasp set")) << c.log.back();
  EXPECT_TRUE(c.reported("rebuilding"));
}

TEST(RoadmapCache, LabelsAreSavedAndLoaded) {
  const Env& env = Env::get();
  Cache c(env);
  const roadmap::LabeledGraph& graph = env.built->graph;
  const auto poses = static_cast<PoseId>(env.built->pool.size());
  ArmLabels labels(env.armWorld, graph, env.built->pool);
  EXPECT_EQ(c.cache.loadLabels(labels, graph.edgeCount(), poses), 0u);
  for (EdgeId e = 0; e < static_cast<EdgeId>(graph.edgeCount()); e += 3)
    labels.labels(e, roadmap::LabelMode::transit(), Termination::never());
  labels.labels(0, roadmap::LabelMode::transfer(0, 10), Termination::never());
  const std::size_t saved = c.cache.saveLabels(labels, graph.edgeCount(), poses);
  // Each labelled edge in every used mode (one pass labels them all), plus the top-grasp class
  // (0, 10) if unused.
  const std::vector<roadmap::LabelMode>& used = labels.usedModes();
  const bool modeUsed =
      std::find(used.begin(), used.end(), roadmap::LabelMode::transfer(0, 10)) != used.end();
  EXPECT_EQ(saved, (graph.edgeCount() + 2) / 3 * used.size() + (modeUsed ? 0 : 1));

  ArmLabels fresh(env.armWorld, graph, env.built->pool);
  EXPECT_EQ(c.cache.loadLabels(fresh, graph.edgeCount(), poses), saved);
  for (EdgeId e = 0; e < static_cast<EdgeId>(graph.edgeCount()); e += 3) {
    const roadmap::EdgeLabels a =
        labels.labels(e, roadmap::LabelMode::transit(), Termination::never());
    const roadmap::EdgeLabels b =
        fresh.labels(e, roadmap::LabelMode::transit(), Termination::never());
    EXPECT_EQ(std::vector<PoseId>(a.poses.begin(), a.poses.end()),
              std::vector<PoseId>(b.poses.begin(), b.poses.end()));
  }
  EXPECT_EQ(fresh.labelsComputed(), 0u);

  // Labels of a roadmap of another size, or a damaged file, are not loaded.
  ArmLabels again(env.armWorld, graph, env.built->pool);
  EXPECT_EQ(c.cache.loadLabels(again, graph.edgeCount() - 1, poses), 0u);
  EXPECT_TRUE(c.reported("another size"));
  corrupt(c.cache.labelsPath(), readTextFile(c.cache.labelsPath()).size() - 3);
  EXPECT_EQ(c.cache.loadLabels(again, graph.edgeCount(), poses), 0u);
  EXPECT_TRUE(c.reported("payload checksum"));
  // Read again in the same process (a solve loads the labels twice), it is reported once: it was
  // reported at each load.
  EXPECT_EQ(c.cache.loadLabels(again, graph.edgeCount(), poses), 0u);
  EXPECT_EQ(std::count_if(c.log.begin(), c.log.end(),
                          [](const std::string& line) {
                            return line.find("payload checksum") != std::string::npos;
                          }),
            1);
}

TEST(RoadmapCache, ALinkInPlaceOfACacheFileIsReportedAndReplacedNotWrittenThrough) {
  // Before: a .labels link to another file was reported as "not a cache file", then written
  // through: the file it named was replaced by binary labels.
  const Env& env = Env::get();
  Cache c(env);
  const roadmap::LabeledGraph& graph = env.built->graph;
  const auto poses = static_cast<PoseId>(env.built->pool.size());
  ArmLabels labels(env.armWorld, graph, env.built->pool);
  labels.labels(0, roadmap::LabelMode::transit(), Termination::never());
  std::filesystem::create_directories(c.cache.directory());
  const std::string victim = c.dir.file("victim");
  std::ofstream(victim) << "precious";
  std::filesystem::create_symlink(victim, c.cache.labelsPath());
  EXPECT_EQ(c.cache.loadLabels(labels, graph.edgeCount(), poses), 0u);
  EXPECT_TRUE(c.reported("symbolic link"));
  EXPECT_GT(c.cache.saveLabels(labels, graph.edgeCount(), poses), 0u);
  EXPECT_FALSE(std::filesystem::is_symlink(c.cache.labelsPath()));
  EXPECT_EQ(readTextFile(victim), "precious");
  ArmLabels fresh(env.armWorld, graph, env.built->pool);
  EXPECT_GT(c.cache.loadLabels(fresh, graph.edgeCount(), poses), 0u);
}

TEST(RoadmapCache, AFolderAboveTheDirectoryThatOthersCanWriteMakesItUntrusted) {
  // Before: only the cache directory itself was checked; in a folder others can write into and
  // that is not sticky, they could rename it away and put their own in its place (ssh checks
  // every folder above ~/.ssh the same way).
  namespace fs = std::filesystem;
  const testing::TempDir dir;
  for (const char* folder : {"open", "sticky"}) {
    fs::create_directories(dir.file(std::string(folder) + "/cache"));
    fs::permissions(dir.file(std::string(folder) + "/cache"), fs::perms::owner_all);
  }
  fs::permissions(dir.file("open"), fs::perms::all);
  fs::permissions(dir.file("sticky"), fs::perms::all | fs::perms::sticky_bit);
  for (const char* below : {"open/cache", "open/cache/missing", "open/missing"}) {
    const std::string why = RoadmapCache::distrust(dir.file(below));
    EXPECT_NE(why.find("others can write into the folder '" +
                       fs::weakly_canonical(dir.file("open")).string() +
                       "' above it, which is not sticky (mode 0777"),
              std::string::npos)
        << below << ": " << why;
  }
  // A link to the directory is judged where it leads.
  fs::create_directory_symlink(dir.file("open/cache"), dir.file("link"));
  EXPECT_NE(RoadmapCache::distrust(dir.file("link")).find("above it"), std::string::npos);
  EXPECT_EQ(RoadmapCache::distrust(dir.file("sticky/cache")), "") << "a sticky folder, as /tmp";
}

TEST(RoadmapCache, ADirectoryOthersCanWriteOrOwnIsWarnedAboutAndNotUsed) {
  // Before: any directory was used, and a file planted in it that passed the checksums trusted.
  namespace fs = std::filesystem;
  const Env& env = Env::get();
  Cache c(env);
  ASSERT_TRUE(c.cache.saveRoadmap(*env.built));
  EXPECT_EQ(fs::status(c.cache.directory()).permissions() &
                (fs::perms::group_all | fs::perms::others_all),
            fs::perms::none)
      << "made for its user alone";
  const std::string saved = readTextFile(c.cache.roadmapPath());
  fs::permissions(c.cache.directory(), fs::perms::group_write, fs::perm_options::add);
  EXPECT_EQ(c.cache.loadRoadmap(*env.armWorld), nullptr);
  EXPECT_FALSE(c.cache.saveRoadmap(*env.built));
  EXPECT_EQ(std::count_if(c.log.begin(), c.log.end(),
                          [](const std::string& line) {
                            return line.find("warning: cache: not using") != std::string::npos &&
                                   line.find("others can write into it (mode 0720") !=
                                       std::string::npos;
                          }),
            1)
      << "one warning";
  fs::permissions(c.cache.directory(), fs::perms::group_write, fs::perm_options::remove);
  EXPECT_NE(c.cache.loadRoadmap(*env.armWorld), nullptr);

  // Owned by another user: as root, a directory given away; else one root owns.
  std::string foreign = "/";
  if (::geteuid() == 0) {
    foreign = c.dir.file("foreign");
    fs::create_directories(foreign);
    ASSERT_EQ(::chown(foreign.c_str(), 65534, 65534), 0);
  }
  std::vector<std::string> log;
  const RoadmapCache other(foreign, c.cache.key(),
                           [&](const std::string& line) { log.push_back(line); });
  EXPECT_FALSE(other.saveRoadmap(*env.built));
  EXPECT_EQ(other.loadRoadmap(*env.armWorld), nullptr);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_NE(log[0].find("owned by another user"), std::string::npos) << log[0];
  EXPECT_FALSE(fs::exists(other.roadmapPath()));
}

// A cache directory that is a link to nothing can never be made: the first load says so
// (before the build it would precede), and nothing is written through the link.
TEST(RoadmapCache, ADanglingLinkAsTheDirectoryIsWarnedAboutBeforeTheBuild) {
  namespace fs = std::filesystem;
  const Env& env = Env::get();
  testing::ArmTestDir dir;
  fs::create_symlink(dir.file("nowhere"), dir.file("dangling"));
  std::vector<std::string> log;
  const RoadmapCache cache(dir.file("dangling"),
                           RoadmapCache::environmentKey(*env.armWorld, smallOptions()),
                           [&](const std::string& line) { log.push_back(line); });
  EXPECT_EQ(cache.loadRoadmap(*env.armWorld), nullptr);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_NE(log[0].find("warning: cache: not using " + dir.file("dangling")), std::string::npos)
      << log[0];
  EXPECT_NE(log[0].find("is a symbolic link to '" + dir.file("nowhere") + "', which does not exist"),
            std::string::npos)
      << log[0];
  EXPECT_FALSE(cache.saveRoadmap(*env.built));
  EXPECT_EQ(log.size(), 1u) << "one warning";
  EXPECT_FALSE(fs::exists(dir.file("nowhere")));
}

TEST(RoadmapCache, KeyFollowsTheFilesAndEveryOptionButThreads) {
  const Env& env = Env::get();
  const std::uint64_t key = RoadmapCache::environmentKey(*env.armWorld, smallOptions());
  EXPECT_EQ(RoadmapCache::environmentKey(*env.armWorld, smallOptions()), key);
  ArmRoadmapOptions o = smallOptions();
  o.threads = 1;
  EXPECT_EQ(RoadmapCache::environmentKey(*env.armWorld, o), key);
  o.vertices += 1;
  EXPECT_NE(RoadmapCache::environmentKey(*env.armWorld, o), key);
  o = smallOptions();
  o.seed = 9;
  EXPECT_NE(RoadmapCache::environmentKey(*env.armWorld, o), key);
  o = smallOptions();
  o.approachLift = 0.02;
  EXPECT_NE(RoadmapCache::environmentKey(*env.armWorld, o), key);
  arm::ArmWorldOptions margins;
  margins.margin = 0.005;
  EXPECT_NE(RoadmapCache::environmentKey(
                *arm::ArmWorld::load(env.dir.file("shelf-deep.json"), margins), smallOptions()),
            key);
  // The scene file's contents (here: one more random pose) change the key.
  testing::ArmTestDir other;
  EXPECT_NE(RoadmapCache::environmentKey(*arm::ArmWorld::load(other.scene("shelf-deep", 0.1, 3)),
                                         smallOptions()),
            key);
  EXPECT_EQ(RoadmapCache::environmentKey(*arm::ArmWorld::load(other.scene("shelf-deep", 0.1, 2)),
                                         smallOptions()),
            key);
}

TEST(RoadmapCache, DefaultDirectoryFollowsXdgCacheHome) {
  const char* saved = std::getenv("XDG_CACHE_HOME");
  const std::string before = saved ? saved : "";
  ::setenv("XDG_CACHE_HOME", "/tmp/xdg-test", 1);
  EXPECT_EQ(RoadmapCache::defaultDirectory(), "/tmp/xdg-test/rearrange");
  const char* savedHome = std::getenv("HOME");
  const std::string home = savedHome ? savedHome : "";
  ::setenv("HOME", "/tmp/home-test", 1);
  // A relative XDG_CACHE_HOME is ignored, as the XDG specification says (it named a folder of
  // the working directory); so is a relative HOME.
  ::setenv("XDG_CACHE_HOME", "relative", 1);
  EXPECT_EQ(RoadmapCache::defaultDirectory(), "/tmp/home-test/.cache/rearrange");
  ::unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(RoadmapCache::defaultDirectory(), "/tmp/home-test/.cache/rearrange");
  ::setenv("HOME", "relative", 1);
  EXPECT_EQ(RoadmapCache::defaultDirectory(), ".rearrange-cache");
  if (savedHome)
    ::setenv("HOME", home.c_str(), 1);
  else
    ::unsetenv("HOME");
  if (saved) ::setenv("XDG_CACHE_HOME", before.c_str(), 1);
}

}  // namespace
}  // namespace rearrange::arm
