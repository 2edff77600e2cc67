#include <gtest/gtest.h>

#include "rearrange/core/rng.hpp"
#include "rearrange/planners/arrangement_distance.hpp"
#include "rearrange/planners/nearest_neighbors.hpp"
#include "support/fake_scenes.hpp"

using namespace rearrange;
using namespace rearrange::testing;

namespace {

FakeScene grid() {
  FakeScene s;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) s.space.addPose(x, y);
  return s;
}

}  // namespace

TEST(ArrangementDistance, SumsPoseDistances) {
  FakeScene s = grid();
  // Pose 0 is (0,0), 3 is (3,0), 4 is (0,1), 5 is (1,1).
  EXPECT_DOUBLE_EQ(arrangementDistance(s.space, Arrangement({0, 4}), Arrangement({3, 5})), 4.0);
  EXPECT_DOUBLE_EQ(arrangementDistance(s.space, Arrangement({0, 4}), Arrangement({0, 4})), 0.0);
  EXPECT_THROW(arrangementDistance(s.space, Arrangement({0}), Arrangement({0, 4})), Error);
}

TEST(NearestNeighbors, MatchesBruteForceAndBreaksTiesByInsertion) {
  FakeScene s = grid();
  const auto dist = [&](const Arrangement& a, const Arrangement& b) {
    return arrangementDistance(s.space, a, b);
  };
  NearestNeighbors nn(dist);
  Rng rng(9);
  std::vector<Arrangement> stored;
  for (std::size_t i = 0; i < 60; ++i) {
    Arrangement a({static_cast<PoseId>(rng.index(16)), static_cast<PoseId>(rng.index(16))});
    nn.add(100 + i, a);
    stored.push_back(a);
  }
  for (int q = 0; q < 30; ++q) {
    const Arrangement query(
        {static_cast<PoseId>(rng.index(16)), static_cast<PoseId>(rng.index(16))});
    std::size_t best = 0;
    for (std::size_t i = 1; i < stored.size(); ++i)
      if (dist(query, stored[i]) < dist(query, stored[best])) best = i;
    EXPECT_EQ(nn.nearest(query), 100 + best);
    const auto k = nn.nearestK(query, 5);
    ASSERT_EQ(k.size(), 5u);
    EXPECT_EQ(k.front(), 100 + best);
    for (std::size_t i = 1; i < k.size(); ++i)
      EXPECT_LE(dist(query, stored[k[i - 1] - 100]), dist(query, stored[k[i] - 100]));
  }
  EXPECT_EQ(nn.nearestK(stored[0], 1000).size(), 60u);
}

TEST(NearestNeighbors, EqualDistancesGoToTheFirstAdded) {
  FakeScene s = grid();
  NearestNeighbors nn([&](const Arrangement& a, const Arrangement& b) {
    return arrangementDistance(s.space, a, b);
  });
  nn.add(7, Arrangement({0}));
  nn.add(3, Arrangement({2}));
  EXPECT_EQ(nn.nearest(Arrangement({1})), 7u);  // pose 1 is halfway
  EXPECT_EQ(nn.nearestK(Arrangement({1}), 2), std::vector<std::size_t>({7, 3}));
}

TEST(NearestNeighbors, EmptyThrows) {
  NearestNeighbors nn([](const Arrangement&, const Arrangement&) { return 0.0; });
  EXPECT_THROW(nn.nearest(Arrangement({0})), Error);
  EXPECT_TRUE(nn.nearestK(Arrangement({0}), 3).empty());
}
