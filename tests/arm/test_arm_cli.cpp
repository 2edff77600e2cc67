// Tests of the `rearrange roadmap` and `rearrange scene` subcommands
// (apps/rearrange/cmd_roadmap.cpp, apps/rearrange/cmd_scene.cpp), run as processes on a small
// shelf.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/arm_test_scene.hpp"
#include "support/cli_run.hpp"

namespace rearrange::arm {
namespace {

using testing::CliRun;
using testing::lastJsonLine;
using testing::runCli;

TEST(CmdRoadmap, SecondRunLoadsTheCachedRoadmap) {
  testing::ArmTestDir dir;
  const std::string scene = dir.scene("shelf-deep", 0.1, 2);
  const std::string args =
      "roadmap " + scene + " --cache-dir " + dir.file("cache") + " --vertices 150 --seed 3";
  const CliRun first = runCli(args);
  ASSERT_EQ(first.exitCode, 0) << first.err;
  EXPECT_NE(first.err.find("roadmap:"), std::string::npos) << "progress goes to stderr";
  const nlohmann::json a = lastJsonLine(first.out);
  EXPECT_FALSE(a.at("from_cache").get<bool>());
  EXPECT_GT(a.at("vertices").get<int>(), 150);
  EXPECT_GT(a.at("edges").get<int>(), 150);
  EXPECT_GT(a.at("grasp_nodes").get<int>(), 0);
  EXPECT_GT(a.at("seconds").get<double>(), 0.0);

  const CliRun second = runCli(args);
  ASSERT_EQ(second.exitCode, 0) << second.err;
  const nlohmann::json b = lastJsonLine(second.out);
  EXPECT_TRUE(b.at("from_cache").get<bool>());
  for (const char* key : {"vertices", "edges", "grasp_nodes", "poses", "reachable_poses"})
    EXPECT_EQ(a.at(key), b.at(key)) << key;
  EXPECT_LT(b.at("seconds").get<double>(), a.at("seconds").get<double>());

  // Another seed is another environment.
  const CliRun reseeded =
      runCli("roadmap " + scene + " --cache-dir " + dir.file("cache") + " --vertices 150 --seed 4");
  ASSERT_EQ(reseeded.exitCode, 0) << reseeded.err;
  EXPECT_FALSE(lastJsonLine(reseeded.out).at("from_cache").get<bool>());

  // A damaged cache file is reported on stderr and rebuilt.
  const std::string file = a.at("cache_file").get<std::string>();
  std::string bytes = readTextFile(file);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 1);
  writeFileAtomically(file, bytes);
  const CliRun third = runCli(args);
  ASSERT_EQ(third.exitCode, 0) << third.err;
  EXPECT_NE(third.err.find("rejecting"), std::string::npos) << third.err;
  EXPECT_FALSE(lastJsonLine(third.out).at("from_cache").get<bool>());
  EXPECT_EQ(lastJsonLine(third.out).at("edges"), a.at("edges"));
}

TEST(CmdRoadmap, PrecomputedLabelsAreSavedAndLoaded) {
  testing::ArmTestDir dir;
  const std::string args = "roadmap " + dir.scene("shelf-deep", 0.1, 2) + " --cache-dir " +
                           dir.file("cache") + " --vertices 100";
  const CliRun first = runCli(args + " --precompute-labels");
  ASSERT_EQ(first.exitCode, 0) << first.err;
  const nlohmann::json a = lastJsonLine(first.out);
  // Every edge in the transit mode and in each transfer mode.
  EXPECT_GT(a.at("labels_precomputed").get<std::size_t>(), a.at("edges").get<std::size_t>());
  EXPECT_EQ(a.at("labels_precomputed").get<std::size_t>() % a.at("edges").get<std::size_t>(), 0u);
  const CliRun second = runCli(args);
  ASSERT_EQ(second.exitCode, 0) << second.err;
  EXPECT_EQ(lastJsonLine(second.out).at("labels_loaded"), a.at("labels_precomputed"));
  EXPECT_EQ(lastJsonLine(second.out).at("labels_precomputed"), 0u);
}

TEST(CmdScene, PrintsTheSceneAndThePoolReachability) {
  testing::ArmTestDir dir;
  const CliRun r = runCli("scene " + dir.scene("shelf-deep", 0.1, 2));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* text : {"shelf_base", "bin", "cylinder", "grasp 0: side"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
  const nlohmann::json j = lastJsonLine(r.out);
  EXPECT_GT(j.at("poses").get<int>(), 0);
  EXPECT_GT(j.at("reachable").get<int>(), 0);
  EXPECT_LE(j.at("reachable").get<int>(), j.at("poses").get<int>());
  EXPECT_GE(j.at("grasps_per_pose").get<double>(), 1.0);
  EXPECT_GT(j.at("seconds").get<double>(), 0.0);
}

TEST(CmdRoadmap, BadFilesExitWithCode2) {
  testing::ArmTestDir dir;
  EXPECT_EQ(runCli("roadmap " + dir.file("missing.json")).exitCode, 2);
  const std::string broken = dir.file("broken.json");
  writeFileAtomically(broken, "{\"name\": ");
  const CliRun r = runCli("roadmap " + broken + " --cache-dir " + dir.file("cache"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("broken.json"), std::string::npos) << r.err;
  EXPECT_EQ(runCli("scene " + broken).exitCode, 2);
  EXPECT_EQ(runCli("roadmap " + dir.scene("shelf-deep", 0.1, 2) + " --vertices 0").exitCode, 2);
}

}  // namespace
}  // namespace rearrange::arm
