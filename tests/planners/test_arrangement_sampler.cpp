#include <gtest/gtest.h>

#include <map>

#include "rearrange/planners/arrangement_sampler.hpp"
#include "support/fake_scenes.hpp"

using namespace rearrange;
using namespace rearrange::testing;

namespace {

// Six poses of type 0 on a line, 0 and 1 overlapping, and two poses of type 1.
FakeScene twoTypes() {
  FakeScene s;
  for (int i = 0; i < 6; ++i) s.space.addPose(i, 0.0, 0);
  s.space.addPose(0.0, 5.0, 1);
  s.space.addPose(1.0, 5.0, 1);
  s.space.setOverlap(0, 1);
  s.instance.objectTypes = {0, 0, 1};
  s.instance.start = Arrangement({0, 2, 6});
  s.instance.goal = Arrangement({3, 4, 7});
  return s;
}

}  // namespace

TEST(ValidArrangement, ChecksTypesRangeAndOverlap) {
  FakeScene s = twoTypes();
  const auto& types = s.instance.objectTypes;
  EXPECT_TRUE(validArrangement(s.space, types, Arrangement({0, 2, 6})));
  EXPECT_FALSE(validArrangement(s.space, types, Arrangement({0, 1, 6})));   // overlap
  EXPECT_FALSE(validArrangement(s.space, types, Arrangement({2, 2, 6})));   // same pose
  EXPECT_FALSE(validArrangement(s.space, types, Arrangement({0, 2, 3})));   // wrong type
  EXPECT_FALSE(validArrangement(s.space, types, Arrangement({0, 2, 99})));  // out of range
  EXPECT_FALSE(validArrangement(s.space, types, Arrangement({0, 2})));      // wrong size
}

TEST(ArrangementSampler, SamplesAreValidAndCoverThePool) {
  FakeScene s = twoTypes();
  const ArrangementSampler sampler(s.space, s.instance);
  Rng rng(3);
  std::map<PoseId, int> seen;
  for (int i = 0; i < 2000; ++i) {
    const auto a = sampler.sample(rng);
    ASSERT_TRUE(a.has_value());
    ASSERT_TRUE(validArrangement(s.space, s.instance.objectTypes, *a));
    for (PoseId p : a->poses()) ++seen[p];
  }
  EXPECT_EQ(seen.size(), 8u);
}

TEST(ArrangementSampler, FullBiasDrawsOnlyStartAndGoalPoses) {
  FakeScene s = twoTypes();
  ArrangementSamplerOptions o;
  o.endpointBias = 1.0;
  const ArrangementSampler sampler(s.space, s.instance, o);
  Rng rng(4);
  for (int i = 0; i < 200; ++i) {
    const auto a = sampler.sample(rng);
    ASSERT_TRUE(a.has_value());
    for (ObjectId obj = 0; obj < 3; ++obj) {
      const PoseId p = (*a)[obj];
      bool endpoint = false;
      for (ObjectId peer = 0; peer < 3; ++peer)
        endpoint |= p == s.instance.start[peer] || p == s.instance.goal[peer];
      EXPECT_TRUE(endpoint);
    }
  }
}

TEST(ArrangementSampler, SameSeedSameSamples) {
  FakeScene s = twoTypes();
  const ArrangementSampler sampler(s.space, s.instance);
  Rng a(11), b(11);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(sampler.sample(a), sampler.sample(b));
}

TEST(ArrangementSampler, GivesUpWhenNothingFits) {
  FakeScene s = twoTypes();
  s.instance.objectTypes = {1, 1, 1};  // three objects, two poses of type 1
  s.instance.start = Arrangement({6, 7, 6});
  s.instance.goal = Arrangement({7, 6, 7});
  const ArrangementSampler sampler(s.space, s.instance);
  Rng rng(1);
  EXPECT_FALSE(sampler.sample(rng).has_value());
}

TEST(ArrangementSampler, RejectsBadOptions) {
  FakeScene s = twoTypes();
  ArrangementSamplerOptions o;
  o.endpointBias = 1.5;
  EXPECT_THROW(ArrangementSampler(s.space, s.instance, o), Error);
  o.endpointBias = 0.1;
  o.restarts = 0;
  EXPECT_THROW(ArrangementSampler(s.space, s.instance, o), Error);
}
