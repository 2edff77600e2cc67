// Processes sharing one roadmap cache directory: two `rearrange roadmap` runs started at once on
// an empty cache both succeed without reading the other's file half-written, the directory holds
// no temporary file afterwards, and a third run loads the cache.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/arm_test_scene.hpp"
#include "support/cli_run.hpp"

namespace rearrange::testing {
namespace {

namespace fs = std::filesystem;

TEST(RoadmapCacheRace, TwoProcessesBuildingOneCacheAtOnceBothSucceed) {
  ArmTestDir dir;
  const std::string cache = dir.file("cache");
  const std::string args =
      "roadmap " + dir.scene("shelf-deep", 0.1, 2) + " --vertices 200 --cache-dir " + cache;
  CliProcess first(args), second(args);
  const CliRun a = first.wait(), b = second.wait();
  for (const CliRun* r : {&a, &b}) {
    ASSERT_EQ(r->exitCode, 0) << r->err;
    // A reader that met a partial file would reject it (checksum) and rebuild.
    EXPECT_EQ(r->err.find("rejecting"), std::string::npos) << r->err;
    EXPECT_FALSE(lastJsonLine(r->out).empty()) << r->out;
  }
  const std::string file = lastJsonLine(a.out).at("cache_file");
  EXPECT_EQ(file, lastJsonLine(b.out).at("cache_file").get<std::string>());
  for (const auto& entry : fs::directory_iterator(cache))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos)
        << "left behind: " << entry.path();

  const CliRun third = runCli(args);
  ASSERT_EQ(third.exitCode, 0) << third.err;
  const nlohmann::json loaded = lastJsonLine(third.out);
  EXPECT_TRUE(loaded.at("from_cache").get<bool>()) << third.err;
  EXPECT_EQ(loaded.at("edges"), lastJsonLine(a.out).at("edges"));
}

}  // namespace
}  // namespace rearrange::testing
