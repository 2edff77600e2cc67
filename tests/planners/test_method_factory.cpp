// The method factory (planners/method_factory.hpp): every method is built by name, the MCR strategy
// reaches exactly the methods that make MCR queries (usesMcr), and bad names are refused.

#include <gtest/gtest.h>

#include "rearrange/core/error.hpp"
#include "rearrange/planners/method_factory.hpp"
#include "support/fake_scenes.hpp"

namespace rearrange {
namespace {

using testing::FakeScene;

TEST(MethodFactory, TheMcrStrategyReachesEveryMethodThatMakesMcrQueries) {
  for (mcr::Strategy mode : {mcr::Strategy::Greedy, mcr::Strategy::Exact}) {
    for (const std::string& method : methodNames()) {
      FakeScene s = testing::fig2();
      MethodOptions options;
      options.mcr = mode;
      const auto planner = makeMethod(method, s.space, 1, options);
      EXPECT_EQ(planner->name(), method);
      planner->solve(s.instance, Termination::afterWork(200));
      if (usesMcr(method)) {
        EXPECT_GT(s.space.mcrCalls(), 0u) << method;
        EXPECT_EQ(s.space.lastMcrStrategy(), mode) << method;
      } else {
        EXPECT_EQ(s.space.mcrCalls(), 0u) << method;
      }
    }
  }
}

TEST(MethodFactory, McrStrategiesByName) {
  EXPECT_TRUE(usesMcr("fmrs"));
  EXPECT_TRUE(usesMcr("prm-fmrs"));
  EXPECT_TRUE(usesMcr("birrt-fmrs"));
  EXPECT_FALSE(usesMcr("birrt-mrs"));
  EXPECT_FALSE(usesMcr("birrt-pp"));
  for (mcr::Strategy mode : {mcr::Strategy::Greedy, mcr::Strategy::Exact})
    EXPECT_EQ(parseMcrStrategy(mcr::strategyName(mode)), mode);
  EXPECT_STREQ(mcr::strategyName(mcr::Strategy::Greedy), "greedy");
  EXPECT_STREQ(mcr::strategyName(mcr::Strategy::Exact), "exact");
  for (const char* name : {"Exact", "feasible"}) {
    try {
      parseMcrStrategy(name);
      ADD_FAILURE() << "a wrong MCR strategy was accepted: " << name;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find("--mcr"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("greedy or exact"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(usesMcr("astar"), Error);
}

TEST(MethodFactory, KnowsItsMethodsByName) {
  for (const std::string& method : methodNames()) EXPECT_TRUE(isMethod(method)) << method;
  EXPECT_EQ(methodNames().size(), 9u);
  EXPECT_TRUE(usesMcr("buffer-alloc"));
  EXPECT_TRUE(usesMcr("birrt-buffer-alloc"));
  EXPECT_FALSE(usesMcr("birrt-pp"));
  EXPECT_FALSE(isMethod("astar"));
  EXPECT_FALSE(isMethod("birrt"));
  EXPECT_FALSE(isMethod(""));
  FakeScene s = testing::fig2();
  EXPECT_THROW(makeMethod("astar", s.space, 1), Error);
}

}  // namespace
}  // namespace rearrange
