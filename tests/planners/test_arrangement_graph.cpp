#include <gtest/gtest.h>

#include "rearrange/planners/arrangement_graph.hpp"

using namespace rearrange;

namespace {

Move move(ObjectId o, PoseId from, PoseId to) {
  Move m;
  m.object = o;
  m.from = from;
  m.to = to;
  m.transitIn = {Eigen::Vector2d(0, 0), Eigen::Vector2d(from, 0)};
  m.transfer = {Eigen::Vector2d(from, 0), Eigen::Vector2d(to, 0)};
  m.transitOut = {Eigen::Vector2d(to, 0), Eigen::Vector2d(0, 0)};
  return m;
}

}  // namespace

TEST(ArrangementGraph, EqualArrangementsAreOneNode) {
  ArrangementGraph g;
  const auto [a, addedA] = g.insert(Arrangement({1, 2}));
  const auto [b, addedB] = g.insert(Arrangement({1, 2}));
  EXPECT_TRUE(addedA);
  EXPECT_FALSE(addedB);
  EXPECT_EQ(a, b);
  EXPECT_EQ(g.size(), 1u);
  EXPECT_EQ(g.find(Arrangement({1, 2})), a);
  EXPECT_FALSE(g.find(Arrangement({2, 1})).has_value());
}

TEST(ArrangementGraph, ShortestMovesReversesBackwardEdgesAndPrefersFewerMoves) {
  ArrangementGraph g;
  const auto s = g.insert(Arrangement({0, 1})).first;
  const auto m = g.insert(Arrangement({5, 1})).first;
  const auto t = g.insert(Arrangement({5, 6})).first;
  g.addEdge(s, m, {move(0, 0, 5)});
  g.addEdge(t, m, {move(1, 6, 1)});  // a goal-tree edge: t -> m
  // A longer detour s -> t directly with three moves.
  g.addEdge(s, t, {move(0, 0, 3), move(1, 1, 6), move(0, 3, 5)});
  EXPECT_FALSE(g.connected(s, g.insert(Arrangement({9, 9})).first));
  ASSERT_TRUE(g.connected(s, t));
  const std::vector<Move> path = g.shortestMoves(s, t);
  ASSERT_EQ(path.size(), 2u);
  EXPECT_EQ(path[0].to, 5);
  EXPECT_EQ(path[1].object, 1);
  EXPECT_EQ(path[1].from, 1);
  EXPECT_EQ(path[1].to, 6);
  EXPECT_EQ(path[1].transitIn.front(), Eigen::VectorXd(Eigen::Vector2d(0, 0)));
  EXPECT_EQ(path[1].transfer.front(), Eigen::VectorXd(Eigen::Vector2d(1, 0)));
  EXPECT_EQ(path[1].transfer.back(), Eigen::VectorXd(Eigen::Vector2d(6, 0)));
}

TEST(ArrangementGraph, DisconnectedNodesThrow) {
  ArrangementGraph g;
  const auto a = g.insert(Arrangement({0})).first;
  const auto b = g.insert(Arrangement({1})).first;
  EXPECT_THROW(g.shortestMoves(a, b), std::logic_error);
  EXPECT_TRUE(g.shortestMoves(a, a).empty());
}
