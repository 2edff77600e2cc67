#pragma once
// Small arm environments for the roadmap tests: a data scene copied into a scratch directory with
// its file references made absolute and a sparser pose pool, so that building one takes seconds.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "rearrange/core/file_io.hpp"

namespace rearrange::testing {

/// A scratch directory for one test, removed when the test ends.
class ArmTestDir {
 public:
  ArmTestDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name =
        info ? std::string(info->test_suite_name()) + "_" + info->name() : "suite";
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("rearrange_arm_" + name + "_" + std::to_string(::getpid()) + "_" +
             std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ArmTestDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ArmTestDir(const ArmTestDir&) = delete;
  ArmTestDir& operator=(const ArmTestDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

  /// Copies data/scenes/<name>.json here with its robot and mesh paths absolute and, if
  /// gridSpacing > 0, its pose pool replaced by a grid of that spacing plus `randomSamples`
  /// random poses. Returns the copy's path.
  std::string scene(const std::string& name, double gridSpacing = 0.0,
                    int randomSamples = 0) const {
    const std::string data = REARRANGE_DATA_DIR;
    std::string text = readTextFile(data + "/scenes/" + name + ".json");
    text = std::regex_replace(text, std::regex("\"\\.\\./"), "\"" + data + "/");
    if (gridSpacing > 0.0)
      text = std::regex_replace(text, std::regex("\"pose_pool\": \\{[^}]*\\}"),
                                "\"pose_pool\": {\"grid_spacing\": " + std::to_string(gridSpacing) +
                                    ", \"random_samples\": " + std::to_string(randomSamples) +
                                    ", \"seed\": 1}");
    const std::string path = file(name + ".json");
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace rearrange::testing
