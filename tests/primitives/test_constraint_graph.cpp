#include <gtest/gtest.h>

#include <algorithm>

#include "rearrange/core/rng.hpp"
#include "rearrange/primitives/constraint_graph.hpp"

using namespace rearrange;

namespace {

// Position of `o` in `order`.
std::size_t at(const std::vector<ObjectId>& order, ObjectId o) {
  return std::find(order.begin(), order.end(), o) - order.begin();
}

}  // namespace

TEST(ConstraintGraph, EdgeDirectionFollowsDefinitionOne) {
  // Object 0 goes 10 -> 20, object 1 goes 11 -> 21, object 2 goes 12 -> 22.
  const Arrangement start({10, 11, 12}), goal({20, 21, 22});
  // Π[0] crosses the start of 1: 1 must move first, edge 0 -> 1.
  // Π[2] crosses the goal of 0: 2 must move before 0 arrives, edge 0 -> 2.
  const ConstraintGraph g = ConstraintGraph::fromLabels({0, 1, 2}, {{11}, {}, {20}}, start, goal);
  EXPECT_TRUE(g.hasEdge(0, 1));
  EXPECT_TRUE(g.hasEdge(0, 2));
  EXPECT_FALSE(g.hasEdge(1, 0));
  EXPECT_FALSE(g.hasEdge(2, 0));
  EXPECT_EQ(g.edges().size(), 2u);
  const auto order = g.executionOrder();
  ASSERT_TRUE(order.has_value());
  EXPECT_LT(at(*order, 1), at(*order, 0));
  EXPECT_LT(at(*order, 2), at(*order, 0));
}

TEST(ConstraintGraph, KnownCycleIsOneComponent) {
  ConstraintGraph g({0, 1, 2, 3, 4});
  g.addEdge(0, 1);
  g.addEdge(1, 2);
  g.addEdge(2, 0);  // cycle 0, 1, 2
  g.addEdge(3, 0);  // 3 waits for the cycle
  g.addEdge(2, 4);  // the cycle waits for 4
  EXPECT_FALSE(g.isAcyclic());
  EXPECT_FALSE(g.executionOrder().has_value());
  const auto comps = g.components();
  ASSERT_EQ(comps.size(), 3u);
  // Execution order: 4, then the cycle, then 3.
  EXPECT_EQ(comps[0], std::vector<ObjectId>({4}));
  std::vector<ObjectId> cycle = comps[1];
  std::sort(cycle.begin(), cycle.end());
  EXPECT_EQ(cycle, std::vector<ObjectId>({0, 1, 2}));
  EXPECT_EQ(comps[2], std::vector<ObjectId>({3}));
}

TEST(ConstraintGraph, OrderRespectsEveryEdgeOfRandomDags) {
  // Edges only from higher to lower ids of a shuffled labelling form a DAG.
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<ObjectId> ids{7, 3, 9, 0, 5, 2, 8, 1};
    rng.shuffle(ids);
    ConstraintGraph g(ids);
    for (std::size_t i = 0; i < ids.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (rng.bernoulli(0.4)) g.addEdge(ids[i], ids[j]);
    const auto order = g.executionOrder();
    ASSERT_TRUE(order.has_value());
    ASSERT_EQ(order->size(), ids.size());
    for (const auto& [u, v] : g.edges()) EXPECT_LT(at(*order, v), at(*order, u));
  }
}

TEST(ConstraintGraph, ComponentsOrderRespectsEdgesBetweenComponents) {
  ConstraintGraph g({0, 1, 2, 3, 4, 5});
  g.addEdge(0, 1);
  g.addEdge(1, 0);  // {0, 1}
  g.addEdge(2, 3);
  g.addEdge(3, 2);  // {2, 3}
  g.addEdge(1, 2);  // {0,1} waits for {2,3}
  g.addEdge(4, 0);
  g.addEdge(3, 5);
  const auto comps = g.components();
  std::vector<std::size_t> rank(6);
  for (std::size_t c = 0; c < comps.size(); ++c)
    for (ObjectId o : comps[c]) rank[o] = c;
  for (const auto& [u, v] : g.edges())
    if (rank[u] != rank[v]) {
      EXPECT_LT(rank[v], rank[u]);
    }
  EXPECT_EQ(comps.size(), 4u);
}

TEST(ConstraintGraph, RejectsBadInput) {
  EXPECT_THROW(ConstraintGraph({0, 0}), Error);
  EXPECT_THROW(ConstraintGraph({-1}), Error);
  ConstraintGraph g({0, 2});
  EXPECT_THROW(g.addEdge(0, 1), Error);
  EXPECT_THROW(g.addEdge(2, 2), Error);
  EXPECT_THROW(
      ConstraintGraph::fromLabels({0, 2}, {{}}, Arrangement({1, 2, 3}), Arrangement({4, 5, 6})),
      Error);
  try {
    g.addEdge(0, 5);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
  }
}

TEST(ConstraintGraph, EmptyGraphHasEmptyOrder) {
  const ConstraintGraph g({});
  ASSERT_TRUE(g.executionOrder().has_value());
  EXPECT_TRUE(g.executionOrder()->empty());
}

namespace {

// `g` without the objects of `removed`.
ConstraintGraph without(const ConstraintGraph& g, const std::vector<ObjectId>& removed) {
  std::vector<ObjectId> kept;
  for (ObjectId o : g.objects())
    if (std::find(removed.begin(), removed.end(), o) == removed.end()) kept.push_back(o);
  ConstraintGraph rest(kept);
  for (const auto& [u, v] : g.edges())
    if (std::find(kept.begin(), kept.end(), u) != kept.end() &&
        std::find(kept.begin(), kept.end(), v) != kept.end())
      rest.addEdge(u, v);
  return rest;
}

// The smallest feedback vertex set size by trying every subset of the objects.
std::size_t bruteForceFeedbackSize(const ConstraintGraph& g) {
  const std::vector<ObjectId>& objects = g.objects();
  std::size_t best = objects.size();
  for (std::uint32_t mask = 0; mask < (1u << objects.size()); ++mask) {
    std::vector<ObjectId> removed;
    for (std::size_t i = 0; i < objects.size(); ++i)
      if (mask >> i & 1) removed.push_back(objects[i]);
    if (removed.size() < best && without(g, removed).isAcyclic()) best = removed.size();
  }
  return best;
}

}  // namespace

TEST(ConstraintGraph, FeedbackVertexSetOfKnownGraphs) {
  ConstraintGraph acyclic({0, 1, 2});
  acyclic.addEdge(0, 1);
  acyclic.addEdge(1, 2);
  EXPECT_TRUE(acyclic.minimumFeedbackVertexSet().objects.empty());

  // Two disjoint 2-cycles and a 3-cycle sharing object 4 with one of them: {1 or 0} and {4}.
  ConstraintGraph g({0, 1, 2, 3, 4, 5, 6});
  g.addEdge(0, 1);
  g.addEdge(1, 0);
  g.addEdge(2, 4);
  g.addEdge(4, 2);
  g.addEdge(4, 5);
  g.addEdge(5, 6);
  g.addEdge(6, 4);
  const FeedbackVertexSet fvs = g.minimumFeedbackVertexSet();
  EXPECT_TRUE(fvs.exact);
  ASSERT_EQ(fvs.objects.size(), 2u);
  EXPECT_EQ(fvs.lowerBound, 2u);
  EXPECT_EQ(fvs.objects.back(), 4);
  EXPECT_TRUE(without(g, fvs.objects).isAcyclic());

  // Every pair of 5 objects constrained both ways: all but one must go.
  ConstraintGraph complete({0, 1, 2, 3, 4});
  for (ObjectId u = 0; u < 5; ++u)
    for (ObjectId v = 0; v < 5; ++v)
      if (u != v) complete.addEdge(u, v);
  EXPECT_EQ(complete.minimumFeedbackVertexSet().objects.size(), 4u);
}

TEST(ConstraintGraph, FeedbackVertexSetIsMinimumOnRandomGraphs) {
  Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = static_cast<int>(rng.integer(2, 10));
    std::vector<ObjectId> objects;
    for (ObjectId o = 0; o < n; ++o) objects.push_back(o);
    ConstraintGraph g(objects);
    const double density = rng.uniform(0.1, 0.6);
    for (ObjectId u = 0; u < n; ++u)
      for (ObjectId v = 0; v < n; ++v)
        if (u != v && rng.uniform01() < density) g.addEdge(u, v);
    const FeedbackVertexSet fvs = g.minimumFeedbackVertexSet();
    ASSERT_TRUE(fvs.exact);
    EXPECT_EQ(fvs.objects.size(), bruteForceFeedbackSize(g)) << "trial " << trial;
    EXPECT_TRUE(without(g, fvs.objects).isAcyclic()) << "trial " << trial;
  }
}

TEST(ConstraintGraph, FeedbackVertexSetPastItsBudgetIsAFeedbackSetWithALowerBound) {
  // A 12-object complete digraph needs 11; with 100 checks only sizes 1 and 2 are tried.
  std::vector<ObjectId> objects;
  for (ObjectId o = 0; o < 12; ++o) objects.push_back(o);
  ConstraintGraph g(objects);
  for (ObjectId u = 0; u < 12; ++u)
    for (ObjectId v = 0; v < 12; ++v)
      if (u != v) g.addEdge(u, v);
  const FeedbackVertexSet fvs = g.minimumFeedbackVertexSet(100);
  EXPECT_FALSE(fvs.exact);
  EXPECT_GE(fvs.lowerBound, 2u);
  EXPECT_LE(fvs.lowerBound, 11u);
  EXPECT_TRUE(without(g, fvs.objects).isAcyclic());
}
