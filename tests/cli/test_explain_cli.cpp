// `rearrange explain` run as a process on the example problems (small roadmap, shared cache): the
// per-object moves and the constraint graph's cycles it reports follow from the problems' own
// geometry, whatever the roadmap.

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_run.hpp"

namespace rearrange::testing {
namespace {

const std::string kData = REARRANGE_DATA_DIR;

CliRun explain(const std::string& problem) {
  return runCli("explain " + kData + "/problems/" + problem + ".json --vertices 300 --cache-dir " +
                sharedCliCacheDir());
}

const nlohmann::json& objectNamed(const nlohmann::json& report, const std::string& name) {
  static const nlohmann::json none;
  for (const nlohmann::json& o : report.at("objects"))
    if (o.at("object") == name) return o;
  ADD_FAILURE() << "no object " << name << " in " << report.dump();
  return none;
}

bool touches(const nlohmann::json& object, const std::string& label) {
  const nlohmann::json& t = object.at("touches");
  return std::find(t.begin(), t.end(), label) != t.end();
}

TEST(ExplainCli, ASwapIsACycle) {
  // Each object's goal is the other's start: each move touches the other's start.
  const CliRun r = explain("shelf_nonmonotone_swap");
  ASSERT_EQ(r.exitCode, 1) << r.out << r.err;
  const nlohmann::json report = lastJsonLine(r.out);
  EXPECT_FALSE(report.at("acyclic").get<bool>());
  EXPECT_TRUE(touches(objectNamed(report, "back"), "front@start")) << report.dump();
  EXPECT_TRUE(touches(objectNamed(report, "front"), "back@start")) << report.dump();
  ASSERT_EQ(report.at("cycles").size(), 1u) << report.dump();
  nlohmann::json cycle = report.at("cycles")[0];
  std::sort(cycle.begin(), cycle.end());
  EXPECT_EQ(cycle, nlohmann::json({"back", "front"}));
}

TEST(ExplainCli, AGoalOnAnotherStartIsAnOrderingConstraint) {
  // c1's goal is c0's start, so c1's move touches c0 there; every object has a move.
  const CliRun r = explain("grid_tabletop_4");
  ASSERT_TRUE(r.exitCode == 0 || r.exitCode == 1) << r.out << r.err;
  const nlohmann::json report = lastJsonLine(r.out);
  EXPECT_EQ(report.at("acyclic").get<bool>(), r.exitCode == 0);
  ASSERT_EQ(report.at("objects").size(), 4u);
  for (const nlohmann::json& o : report.at("objects")) {
    EXPECT_TRUE(o.at("move_alone").get<bool>()) << o.dump();
    EXPECT_TRUE(o.at("mcr_found").get<bool>()) << o.dump();
  }
  EXPECT_TRUE(touches(objectNamed(report, "c1"), "c0@start")) << report.dump();
}

TEST(ExplainCli, AMissingProblemIsBadInput) {
  const CliRun r = runCli("explain " + kData + "/problems/no_such_problem.json");
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("no_such_problem.json"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace rearrange::testing
