// `rearrange view` run as a process on bad input, and on the modes that need no browser: every
// refusal exits 2, names the file or option, and writes nothing.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli_run.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/viz/viewer_page.hpp"

namespace rearrange::testing {
namespace {

namespace fs = std::filesystem;
const std::string kData = REARRANGE_DATA_DIR;
const std::string kProblem = kData + "/problems/shelf_nonmonotone_swap.json";

class ViewCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rearrange_view_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(ViewCli, AProblemPageShowsTheObjectsAtTheirStartsAndGoals) {
  const CliRun r = runCli("view " + kProblem + " --out " + file("p.html"));
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_EQ(lastJsonLine(r.out).at("mode"), "problem");
  const nlohmann::json data = viz::pageData(readTextFile(file("p.html")));
  ASSERT_EQ(data.at("objects").size(), 2u);
  EXPECT_EQ(data.at("frames").at("count"), 1);
  EXPECT_NE(data.at("objects")[0].at("colour"), data.at("objects")[1].at("colour"));
}

TEST_F(ViewCli, AnInvalidPlanIsDrawnAndItsPageNamesTheViolation) {
  const CliRun solve = runCli("solve " + kProblem + " --method birrt-fmrs --seed 1 --time-limit 60" +
                              " --vertices 300 --cache-dir " + sharedCliCacheDir() + " --out " +
                              file("swap.plan.json"));
  ASSERT_EQ(solve.exitCode, 0) << solve.out << solve.err;
  const CliRun good = runCli("view " + kProblem + " " + file("swap.plan.json") + " --out " + file("good.html"));
  ASSERT_EQ(good.exitCode, 0) << good.out << good.err;
  EXPECT_TRUE(lastJsonLine(good.out).at("valid").get<bool>());
  EXPECT_FALSE(viz::pageData(readTextFile(file("good.html"))).contains("violation"));

  nlohmann::json plan = nlohmann::json::parse(readTextFile(file("swap.plan.json")));
  auto& transfer = plan["moves"][0]["transfer"];
  for (auto& q : transfer[transfer.size() / 2]) q = q.get<double>() + 3.0;  // out of the limits
  std::ofstream(file("bad.plan.json")) << plan.dump();
  const CliRun bad = runCli("view " + kProblem + " " + file("bad.plan.json") + " --out " + file("bad.html"));
  ASSERT_EQ(bad.exitCode, 0) << bad.out << bad.err;
  EXPECT_FALSE(lastJsonLine(bad.out).at("valid").get<bool>());
  EXPECT_NE(bad.err.find("not valid"), std::string::npos) << bad.err;
  const nlohmann::json data = viz::pageData(readTextFile(file("bad.html")));
  EXPECT_NE(data.at("violation").get<std::string>().find("move 0 transfer"), std::string::npos)
      << data.at("violation");
  EXPECT_EQ(data.at("mode"), "plan");
}

TEST_F(ViewCli, AMissingFileIsBadInputAndNothingIsWritten) {
  const CliRun r = runCli("view " + kData + "/problems/no_such_problem.json --out " + file("x.html"));
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("no_such_problem.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("x.html")));
}

TEST_F(ViewCli, APlanNeedsAProblemNotAScene) {
  const CliRun r = runCli("view " + kData + "/scenes/shelf.json " + kProblem + " --out " + file("x.html"));
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("a plan needs a problem file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("x.html")));
}

TEST_F(ViewCli, AMalformedPlanIsBadInput) {
  std::ofstream(file("bad.plan.json")) << "{\"format\": \"rearrange-plan\"";
  const CliRun r = runCli("view " + kProblem + " " + file("bad.plan.json") + " --out " + file("x.html"));
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("bad.plan.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("x.html")));
}

TEST_F(ViewCli, AnOutputThatIsADirectoryIsRefusedBeforeAnythingIsBuilt) {
  const CliRun r = runCli("view " + kProblem + " --out " + dir_.string());
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(dir_.string()), std::string::npos) << r.err;
}

}  // namespace
}  // namespace rearrange::testing
