// `rearrange bench --view` run as a process (shelf, k = 2, one run, small roadmap, shared cache):
// the solved cell keeps its problem, its plan, which `rearrange validate` accepts, and its page.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "support/cli_run.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/viz/viewer_page.hpp"

namespace rearrange::testing {
namespace {

namespace fs = std::filesystem;

TEST(BenchViewCli, TheFirstSolvedRunOfACellKeepsItsPlanAndPage) {
  const fs::path out =
      fs::temp_directory_path() / ("rearrange_bench_view_" + std::to_string(::getpid()));
  const CliRun r = runCli("bench --env shelf --objects 2 --methods birrt-fmrs --runs 2 --time-limit 20"
                          " --vertices 300 --no-plots --view --cache-dir " + sharedCliCacheDir() +
                          " --out " + out.string());
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const fs::path stem = out / "views" / "shelf_k2";
  for (const char* suffix : {".problem.json", ".plan.json", ".html"})
    EXPECT_TRUE(fs::exists(stem.string() + suffix)) << stem.string() + suffix;
  const CliRun valid = runCli("validate " + stem.string() + ".problem.json " + stem.string() + ".plan.json");
  EXPECT_EQ(valid.exitCode, 0) << valid.out << valid.err;
  const nlohmann::json data = viz::pageData(readTextFile(stem.string() + ".html"));
  EXPECT_EQ(data.at("mode"), "plan");
  EXPECT_EQ(data.at("objects").size(), 2u);
  EXPECT_GT(data.at("frames").at("count").get<int>(), 10);
  // One page per cell, not per run.
  std::size_t pages = 0;
  for (const auto& entry : fs::directory_iterator(out / "views")) pages += entry.path().extension() == ".html";
  EXPECT_EQ(pages, 1u);
  std::error_code ec;
  fs::remove_all(out, ec);
}

TEST(BenchViewCli, ViewNeedsAnOutputFolder) {
  const CliRun r = runCli("bench --env planar --objects 2 --methods fmrs --runs 1 --view --emit-problems " +
                          (fs::temp_directory_path() / ("rearrange_bench_view_p" + std::to_string(::getpid()))).string());
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--view"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace rearrange::testing
