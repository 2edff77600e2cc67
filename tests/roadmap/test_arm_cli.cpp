// Tests of the `rearrange roadmap` and `rearrange scene` subcommands
// (apps/rearrange/cmd_roadmap.cpp, apps/rearrange/cmd_scene.cpp), run as processes on a small
// shelf.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "arm_test_scene.hpp"

namespace rearrange::roadmap {
namespace {

struct CliRun {
  int exitCode = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

CliRun run(const std::string& arguments, const testing::ArmTestDir& dir) {
  EXPECT_TRUE(std::filesystem::exists(REARRANGE_CLI))
      << "build the rearrange_cli target first: " << REARRANGE_CLI;
  const std::string errFile = dir.file("stderr.txt");
  const std::string command = std::string(REARRANGE_CLI) + " " + arguments + " 2>" + errFile;
  CliRun result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = readTextFile(errFile);
  return result;
}

/// The last line of `out`, parsed as JSON.
nlohmann::json lastLine(const std::string& out) {
  std::istringstream in(out);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return nlohmann::json::parse(last);
}

TEST(CmdRoadmap, SecondRunLoadsTheCachedRoadmap) {
  testing::ArmTestDir dir;
  const std::string scene = dir.scene("shelf", 0.1, 2);
  const std::string args =
      "roadmap " + scene + " --cache-dir " + dir.file("cache") + " --vertices 150 --seed 3";
  const CliRun first = run(args, dir);
  ASSERT_EQ(first.exitCode, 0) << first.err;
  EXPECT_NE(first.err.find("roadmap:"), std::string::npos) << "progress goes to stderr";
  const nlohmann::json a = lastLine(first.out);
  EXPECT_FALSE(a.at("from_cache").get<bool>());
  EXPECT_GT(a.at("vertices").get<int>(), 150);
  EXPECT_GT(a.at("edges").get<int>(), 150);
  EXPECT_GT(a.at("grasp_nodes").get<int>(), 0);
  EXPECT_GT(a.at("seconds").get<double>(), 0.0);

  const CliRun second = run(args, dir);
  ASSERT_EQ(second.exitCode, 0) << second.err;
  const nlohmann::json b = lastLine(second.out);
  EXPECT_TRUE(b.at("from_cache").get<bool>());
  for (const char* key : {"vertices", "edges", "grasp_nodes", "poses", "reachable_poses"})
    EXPECT_EQ(a.at(key), b.at(key)) << key;
  EXPECT_LT(b.at("seconds").get<double>(), a.at("seconds").get<double>());

  // Another seed is another environment.
  const CliRun reseeded = run(
      "roadmap " + scene + " --cache-dir " + dir.file("cache") + " --vertices 150 --seed 4", dir);
  ASSERT_EQ(reseeded.exitCode, 0) << reseeded.err;
  EXPECT_FALSE(lastLine(reseeded.out).at("from_cache").get<bool>());

  // A damaged cache file is reported on stderr and rebuilt.
  const std::string file = a.at("cache_file").get<std::string>();
  std::string bytes = readTextFile(file);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 1);
  writeFileAtomically(file, bytes);
  const CliRun third = run(args, dir);
  ASSERT_EQ(third.exitCode, 0) << third.err;
  EXPECT_NE(third.err.find("rejecting"), std::string::npos) << third.err;
  EXPECT_FALSE(lastLine(third.out).at("from_cache").get<bool>());
  EXPECT_EQ(lastLine(third.out).at("edges"), a.at("edges"));
}

TEST(CmdRoadmap, PrecomputedLabelsAreSavedAndLoaded) {
  testing::ArmTestDir dir;
  const std::string args = "roadmap " + dir.scene("shelf", 0.1, 2) + " --cache-dir " +
                           dir.file("cache") + " --vertices 100";
  const CliRun first = run(args + " --precompute-labels", dir);
  ASSERT_EQ(first.exitCode, 0) << first.err;
  const nlohmann::json a = lastLine(first.out);
  EXPECT_EQ(a.at("labels_precomputed"), a.at("edges"));
  const CliRun second = run(args, dir);
  ASSERT_EQ(second.exitCode, 0) << second.err;
  EXPECT_EQ(lastLine(second.out).at("labels_loaded"), a.at("edges"));
}

TEST(CmdScene, PrintsTheSceneAndThePoolReachability) {
  testing::ArmTestDir dir;
  const CliRun r = run("scene " + dir.scene("shelf", 0.1, 2), dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* text : {"shelf_base", "bin", "cylinder", "grasp 0: side"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
  const nlohmann::json j = lastLine(r.out);
  EXPECT_GT(j.at("poses").get<int>(), 0);
  EXPECT_GT(j.at("reachable").get<int>(), 0);
  EXPECT_LE(j.at("reachable").get<int>(), j.at("poses").get<int>());
  EXPECT_GE(j.at("grasps_per_pose").get<double>(), 1.0);
  EXPECT_GT(j.at("seconds").get<double>(), 0.0);
}

TEST(CmdRoadmap, BadFilesExitWithCode2) {
  testing::ArmTestDir dir;
  EXPECT_EQ(run("roadmap " + dir.file("missing.json"), dir).exitCode, 2);
  const std::string broken = dir.file("broken.json");
  writeFileAtomically(broken, "{\"name\": ");
  const CliRun r = run("roadmap " + broken + " --cache-dir " + dir.file("cache"), dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("broken.json"), std::string::npos) << r.err;
  EXPECT_EQ(run("scene " + broken, dir).exitCode, 2);
  EXPECT_EQ(run("roadmap " + dir.scene("shelf", 0.1, 2) + " --vertices 0", dir).exitCode, 2);
}

}  // namespace
}  // namespace rearrange::roadmap
