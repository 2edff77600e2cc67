// Single-segment searches against brute force over simple paths on random labeled graphs.

#include <gtest/gtest.h>

#include <cstdio>

#include "random_labeled_graph.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/mcr/path_search.hpp"

using namespace rearrange;
using rearrange::testing::compareCost;
using rearrange::testing::PathCost;
using rearrange::testing::TableLabelSource;

namespace {

constexpr int kPoses = 10;

struct RandomCase {
  roadmap::LabeledGraph graph{2};
  TableLabelSource source;
  mcr::PathQuery query;
  std::set<PoseId> hard, soft;
};

void makeCase(RandomCase& c, std::uint64_t seed) {
  Rng rng(seed);
  const int n = 6 + static_cast<int>(rng.index(4));
  rearrange::testing::randomRoadmap(c.graph, n, 0.45, rng);
  c.graph.finalize();
  for (EdgeId e = 0; e < static_cast<EdgeId>(c.graph.edgeCount()); ++e)
    rearrange::testing::randomLabels(c.source, e, c.query.mode, kPoses, 0.15, rng);
  c.query.start = 0;
  c.query.goal = n - 1;
  for (PoseId p = 0; p < kPoses; ++p) {
    const double u = rng.uniform01();
    if (u < 0.1) {
      c.query.hard.push_back(p);
      c.hard.insert(p);
    } else if (u < 0.8) {
      c.query.soft.push_back(p);
      c.soft.insert(p);
    }
  }
}

/// The path is a walk of the graph from start to goal, and its labels and length are right.
void expectConsistent(const RandomCase& c, const mcr::PathResult& r, bool withSoft) {
  ASSERT_EQ(r.vertices.front(), c.query.start);
  ASSERT_EQ(r.vertices.back(), c.query.goal);
  ASSERT_EQ(r.edges.size() + 1, r.vertices.size());
  std::set<PoseId> labels;
  double length = 0.0;
  for (std::size_t i = 0; i < r.edges.size(); ++i) {
    ASSERT_EQ(c.graph.findEdge(r.vertices[i], r.vertices[i + 1]), r.edges[i]);
    bool blocked = false;
    for (PoseId p : c.source.get(r.edges[i], c.query.mode, blocked)) {
      EXPECT_EQ(c.hard.count(p), 0u) << "the path touches hard pose " << p;
      if (c.soft.count(p)) labels.insert(p);
    }
    EXPECT_FALSE(blocked);
    length += c.graph.edgeCost(r.edges[i]);
  }
  EXPECT_NEAR(length, r.length, 1e-9);
  if (withSoft) {
    EXPECT_EQ(std::vector<PoseId>(labels.begin(), labels.end()), r.labels);
  }
}

}  // namespace

TEST(PathSearch, ExactAndGreedyAgainstBruteForce) {
  mcr::LayeredSearch search;  // one engine for every query: buffers are reused
  int cases = 0, reachable = 0, greedyOptimal = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    RandomCase c;
    makeCase(c, seed);
    const std::vector<PathCost> paths = rearrange::testing::simplePaths(
        c.graph, c.source, c.query.start, c.query.goal, c.query.mode, c.hard, c.soft);
    const mcr::PathResult exact =
        mcr::findPath(search, c.graph, c.source, c.query, mcr::Strategy::Exact);
    const mcr::PathResult greedy =
        mcr::findPath(search, c.graph, c.source, c.query, mcr::Strategy::Greedy);
    ++cases;
    ASSERT_EQ(exact.found, !paths.empty()) << "seed " << seed;
    ASSERT_EQ(greedy.found, !paths.empty()) << "seed " << seed;
    if (paths.empty()) continue;
    ++reachable;
    const PathCost best =
        *std::min_element(paths.begin(), paths.end(), [](const PathCost& a, const PathCost& b) {
          return compareCost(a.labels.size(), a.length, b.labels.size(), b.length) < 0;
        });
    EXPECT_EQ(compareCost(exact.labels.size(), exact.length, best.labels.size(), best.length), 0)
        << "seed " << seed << ": exact " << exact.labels.size() << "/" << exact.length
        << ", brute force " << best.labels.size() << "/" << best.length;
    EXPECT_GE(compareCost(greedy.labels.size(), greedy.length, exact.labels.size(), exact.length),
              0)
        << "seed " << seed;
    greedyOptimal +=
        compareCost(greedy.labels.size(), greedy.length, exact.labels.size(), exact.length) == 0;
    expectConsistent(c, exact, true);
    expectConsistent(c, greedy, true);
    EXPECT_EQ(exact.counters.queries, 1u);
    EXPECT_GT(exact.counters.nodesExpanded, 0u);
  }
  EXPECT_GT(reachable, cases / 2);
  std::printf("[ greedy MCR ] optimal on %d of %d random path queries (%.1f %%)\n", greedyOptimal,
              reachable, 100.0 * greedyOptimal / reachable);
}

TEST(PathSearch, FeasibleIsShortestPathAvoidingHardPoses) {
  mcr::LayeredSearch search;
  for (std::uint64_t seed = 1000; seed < 1300; ++seed) {
    RandomCase c;
    makeCase(c, seed);
    const std::vector<PathCost> paths = rearrange::testing::simplePaths(
        c.graph, c.source, c.query.start, c.query.goal, c.query.mode, c.hard, {});
    const mcr::PathResult r =
        mcr::findPath(search, c.graph, c.source, c.query, mcr::Strategy::Feasible);
    ASSERT_EQ(r.found, !paths.empty()) << "seed " << seed;
    if (paths.empty()) continue;
    double shortest = paths.front().length;
    for (const PathCost& p : paths) shortest = std::min(shortest, p.length);
    EXPECT_NEAR(r.length, shortest, 1e-9) << "seed " << seed;
    EXPECT_TRUE(r.labels.empty());
    expectConsistent(c, r, false);
  }
}

TEST(PathSearch, BlockedEdgesAreNeverUsed) {
  // A square 0-1-3 / 0-2-3 with the short way blocked.
  roadmap::LabeledGraph graph(2);
  graph.addVertex(Eigen::Vector2d(0, 0));
  graph.addVertex(Eigen::Vector2d(1, 0.1));
  graph.addVertex(Eigen::Vector2d(1, -2));
  graph.addVertex(Eigen::Vector2d(2, 0));
  const EdgeId e01 = graph.addEdge(0, 1);
  graph.addEdge(1, 3);
  graph.addEdge(0, 2);
  graph.addEdge(2, 3);
  graph.finalize();
  TableLabelSource source;
  mcr::LayeredSearch search;
  mcr::PathQuery q;
  q.start = 0;
  q.goal = 3;
  EXPECT_EQ(mcr::findPath(search, graph, source, q, mcr::Strategy::Feasible).vertices,
            (std::vector<VertexId>{0, 1, 3}));
  source.block(e01, q.mode);
  EXPECT_EQ(mcr::findPath(search, graph, source, q, mcr::Strategy::Feasible).vertices,
            (std::vector<VertexId>{0, 2, 3}));
  // Blocking is per mode: a transfer mode still has the edge.
  q.mode = roadmap::LabelMode::transfer(0, 0);
  EXPECT_EQ(mcr::findPath(search, graph, source, q, mcr::Strategy::Feasible).vertices,
            (std::vector<VertexId>{0, 1, 3}));
}

TEST(PathSearch, TradesLengthForFewerLabelsAndExactBeatsGreedy) {
  // Two ways from 0 to 4. Greedy keeps at vertex 3 the shorter arrival (via 1, labels {a}) over
  // the longer one (via 2, labels {b}); the last edge is labelled {b}, so greedy ends with {a, b}
  // while exact keeps both arrivals and finds {b}. (The goal has a second edge, to 5, so no
  // path is known to take the last edge: see ForcedEdgesRaiseTheCountBound.)
  roadmap::LabeledGraph graph(2);
  graph.addVertex(Eigen::Vector2d(0, 0));  // 0
  graph.addVertex(Eigen::Vector2d(1, 0));  // 1
  graph.addVertex(Eigen::Vector2d(1, 1));  // 2
  graph.addVertex(Eigen::Vector2d(2, 0));  // 3
  graph.addVertex(Eigen::Vector2d(3, 0));  // 4
  graph.addVertex(Eigen::Vector2d(4, 0));  // 5
  const EdgeId a = graph.addEdge(0, 1);
  graph.addEdge(1, 3);
  const EdgeId b = graph.addEdge(0, 2);
  graph.addEdge(2, 3);
  const EdgeId last = graph.addEdge(3, 4);
  graph.addEdge(4, 5);
  graph.finalize();
  TableLabelSource source;
  const roadmap::LabelMode transit;
  source.set(a, transit, {7});
  source.set(b, transit, {8});
  source.set(last, transit, {8});
  mcr::LayeredSearch search;
  mcr::PathQuery q;
  q.start = 0;
  q.goal = 4;
  q.soft = {7, 8};
  const mcr::PathResult greedy = mcr::findPath(search, graph, source, q, mcr::Strategy::Greedy);
  const mcr::PathResult exact = mcr::findPath(search, graph, source, q, mcr::Strategy::Exact);
  EXPECT_EQ(greedy.labels, (std::vector<PoseId>{7, 8}));
  EXPECT_EQ(exact.labels, (std::vector<PoseId>{8}));
  EXPECT_EQ(exact.vertices, (std::vector<VertexId>{0, 2, 3, 4}));
  EXPECT_GT(exact.length, greedy.length);
  // A hard pose the soft-optimal path needs forces the other way.
  q.hard = {8};
  q.soft = {7};
  const mcr::PathResult hard = mcr::findPath(search, graph, source, q, mcr::Strategy::Exact);
  EXPECT_FALSE(hard.found);  // the last edge carries 8
}

TEST(PathSearch, ForcedEdgesRaiseTheCountBound) {
  // A 10 x 10 grid with no labels, and the goal hanging off the start's corner by its one edge,
  // labelled {7}. Every way to the goal takes that edge, so every state's count bound is 1:
  // the search goes to the goal by distance instead of expanding the whole grid at count 0
  // first. And greedy, which without the bound would prefer the shorter way at vertex 3 in the
  // two-way graph, sees the goal edge's label ahead.
  roadmap::LabeledGraph graph(2);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) graph.addVertex(Eigen::Vector2d(x, y));
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) {
      if (x + 1 < 10) graph.addEdge(10 * y + x, 10 * y + x + 1);
      if (y + 1 < 10) graph.addEdge(10 * y + x, 10 * (y + 1) + x);
    }
  const VertexId goal = graph.addVertex(Eigen::Vector2d(-1, 0));
  const EdgeId last = graph.addEdge(0, goal);
  graph.finalize();
  TableLabelSource source;
  source.set(last, roadmap::LabelMode::transit(), {7});
  mcr::LayeredSearch search;
  mcr::PathQuery q;
  q.start = 11;
  q.goal = goal;
  q.soft = {7};
  for (mcr::Strategy strategy : {mcr::Strategy::Greedy, mcr::Strategy::Exact}) {
    const mcr::PathResult r = mcr::findPath(search, graph, source, q, strategy);
    ASSERT_TRUE(r.found);
    EXPECT_EQ(r.labels, (std::vector<PoseId>{7}));
    EXPECT_LT(r.counters.nodesExpanded, 10u) << "the grid was flooded at count 0";
  }
  // A hard pose on the forced edge: no way at all, found without a search.
  q.hard = {7};
  q.soft = {};
  const mcr::PathResult none = mcr::findPath(search, graph, source, q, mcr::Strategy::Greedy);
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.counters.nodesExpanded, 0u);

  // The two-way graph of TradesLengthForFewerLabels with the goal's only edge labelled {8}.
  roadmap::LabeledGraph twoWays(2);
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(2, 0),
        Eigen::Vector2d(3, 0)})
    twoWays.addVertex(p);
  const EdgeId a = twoWays.addEdge(0, 1);
  twoWays.addEdge(1, 3);
  const EdgeId b = twoWays.addEdge(0, 2);
  twoWays.addEdge(2, 3);
  const EdgeId toGoal = twoWays.addEdge(3, 4);
  twoWays.finalize();
  TableLabelSource labels;
  labels.set(a, roadmap::LabelMode::transit(), {7});
  labels.set(b, roadmap::LabelMode::transit(), {8});
  labels.set(toGoal, roadmap::LabelMode::transit(), {8});
  mcr::PathQuery two;
  two.start = 0;
  two.goal = 4;
  two.soft = {7, 8};
  const mcr::PathResult greedy = mcr::findPath(search, twoWays, labels, two, mcr::Strategy::Greedy);
  EXPECT_EQ(greedy.labels, (std::vector<PoseId>{8}));
  EXPECT_EQ(greedy.vertices, (std::vector<VertexId>{0, 2, 3, 4}));
}

TEST(PathSearch, StopsWhenTerminationSaysSo) {
  // A 40 x 40 grid with random labels: far more than kTerminationInterval expansions.
  roadmap::LabeledGraph graph(2);
  const int n = 40;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) graph.addVertex(Eigen::Vector2d(i, j));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i + 1 < n) graph.addEdge(i * n + j, (i + 1) * n + j);
      if (j + 1 < n) graph.addEdge(i * n + j, i * n + j + 1);
    }
  graph.finalize();
  TableLabelSource source;
  Rng rng(3);
  for (EdgeId e = 0; e < static_cast<EdgeId>(graph.edgeCount()); ++e)
    rearrange::testing::randomLabels(source, e, roadmap::LabelMode::transit(), 30, 0.05, rng);
  mcr::PathQuery q;
  q.start = 0;
  q.goal = n * n - 1;
  for (PoseId p = 0; p < 30; ++p) q.soft.push_back(p);
  mcr::LayeredSearch search;
  const mcr::PathResult stopped =
      mcr::findPath(search, graph, source, q, mcr::Strategy::Greedy, Termination::afterWork(0));
  EXPECT_TRUE(stopped.stopped);
  EXPECT_FALSE(stopped.found);
  EXPECT_EQ(stopped.counters.nodesExpanded, mcr::LayeredSearch::kTerminationInterval);
  const mcr::PathResult full = mcr::findPath(search, graph, source, q, mcr::Strategy::Greedy);
  EXPECT_TRUE(full.found);
  EXPECT_FALSE(full.stopped);
  EXPECT_GT(full.counters.nodesExpanded, mcr::LayeredSearch::kTerminationInterval);
}

/// A table that counts each edge's first request as a label computation, as a caching source
/// does (where that first request is the costly part of a search).
class FirstUseCountingSource : public TableLabelSource {
 public:
  roadmap::EdgeLabels labels(EdgeId edge, const roadmap::LabelMode& mode,
                             const Termination& termination) override {
    computed_ += seen_.insert(edge).second ? 1 : 0;
    return TableLabelSource::labels(edge, mode, termination);
  }
  std::uint64_t labelsComputed() const override { return computed_; }

 private:
  std::set<EdgeId> seen_;
  std::uint64_t computed_ = 0;
};

TEST(PathSearch, ChecksTerminationAfterEveryLabelComputed) {
  // A path of 600 vertices: each expansion computes one edge's labels. (The goal has a spur, so
  // its edge is not forced: forced edges are labelled before the search starts.)
  roadmap::LabeledGraph graph(2);
  const int n = 600;
  for (int i = 0; i <= n; ++i) graph.addVertex(Eigen::Vector2d(i, 0));
  for (int i = 0; i < n; ++i) graph.addEdge(i, i + 1);
  graph.finalize();
  FirstUseCountingSource source;
  mcr::PathQuery q;
  q.start = 0;
  q.goal = n - 1;
  mcr::LayeredSearch search;
  const mcr::PathResult stopped =
      mcr::findPath(search, graph, source, q, mcr::Strategy::Greedy, Termination::afterWork(0));
  EXPECT_TRUE(stopped.stopped);
  EXPECT_EQ(stopped.counters.labelsComputed, 1u);
  EXPECT_EQ(stopped.counters.nodesExpanded, 1u);
  EXPECT_TRUE(mcr::findPath(search, graph, source, q, mcr::Strategy::Greedy).found);
  // Labels served from the cache leave the check to every kTerminationInterval expansions.
  const mcr::PathResult cached =
      mcr::findPath(search, graph, source, q, mcr::Strategy::Greedy, Termination::afterWork(0));
  EXPECT_TRUE(cached.stopped);
  EXPECT_EQ(cached.counters.nodesExpanded, mcr::LayeredSearch::kTerminationInterval);
}

TEST(PathSearch, ReusedBuffersGiveTheSameAnswers) {
  RandomCase a, b;
  makeCase(a, 11);
  makeCase(b, 12);
  mcr::LayeredSearch shared, fresh;
  const mcr::PathResult a1 =
      mcr::findPath(shared, a.graph, a.source, a.query, mcr::Strategy::Exact);
  mcr::findPath(shared, b.graph, b.source, b.query, mcr::Strategy::Greedy);
  const mcr::PathResult a2 =
      mcr::findPath(shared, a.graph, a.source, a.query, mcr::Strategy::Exact);
  const mcr::PathResult a3 = mcr::findPath(fresh, a.graph, a.source, a.query, mcr::Strategy::Exact);
  EXPECT_EQ(a1.vertices, a2.vertices);
  EXPECT_EQ(a1.vertices, a3.vertices);
  EXPECT_EQ(a1.labels, a3.labels);
}

TEST(PathSearch, RejectsBadQueries) {
  roadmap::LabeledGraph graph(2);
  graph.addVertex(Eigen::Vector2d(0, 0));
  graph.addVertex(Eigen::Vector2d(1, 0));
  graph.addEdge(0, 1);
  TableLabelSource source;
  mcr::LayeredSearch search;
  mcr::PathQuery q;
  q.start = 0;
  q.goal = 1;
  try {
    mcr::findPath(search, graph, source, q, mcr::Strategy::Greedy);
    FAIL() << "an unfinalized graph was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
  }
  graph.finalize();
  q.goal = 2;
  try {
    mcr::findPath(search, graph, source, q, mcr::Strategy::Greedy);
    FAIL() << "a goal out of range was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
  }
}

TEST(PathSearch, AQueryThatThrowsLeavesNoStateBehind) {
  // A label source that fails on one edge; the hard and soft poses of the failed query must not
  // leak into the next one.
  class Failing : public TableLabelSource {
   public:
    roadmap::EdgeLabels labels(EdgeId edge, const roadmap::LabelMode& mode,
                               const Termination& termination) override {
      if (edge == failOn) throw Error(ErrorKind::InvalidArgument, "test", "unknown edge");
      return TableLabelSource::labels(edge, mode, termination);
    }
    const roadmap::AdjacentLabels* adjacentLabels(const roadmap::LabeledGraph&,
                                                  const roadmap::LabelMode&) override {
      if (failViews) throw Error(ErrorKind::InvalidArgument, "test", "unknown mode");
      return nullptr;
    }
    EdgeId failOn = kInvalidId;
    bool failViews = false;
  };
  roadmap::LabeledGraph graph(2);
  graph.addVertex(Eigen::Vector2d(0, 0));
  graph.addVertex(Eigen::Vector2d(1, 0));
  graph.addVertex(Eigen::Vector2d(2, 0));
  const EdgeId first = graph.addEdge(0, 1);
  const EdgeId second = graph.addEdge(1, 2);
  graph.finalize();
  Failing source;
  source.set(first, roadmap::LabelMode::transit(), {3});
  source.set(second, roadmap::LabelMode::transit(), {4});
  mcr::LayeredSearch search;
  mcr::PathQuery q;
  q.start = 0;
  q.goal = 2;
  q.hard = {4};
  q.soft = {3};
  source.failOn = second;
  EXPECT_THROW(mcr::findPath(search, graph, source, q, mcr::Strategy::Greedy), Error);
  source.failOn = kInvalidId;
  // The source failing as the search asks for its layers' views (before the pose maps are set).
  source.failViews = true;
  EXPECT_THROW(mcr::findPath(search, graph, source, q, mcr::Strategy::Greedy), Error);
  source.failViews = false;
  q.hard.clear();
  q.soft.clear();
  const mcr::PathResult r = mcr::findPath(search, graph, source, q, mcr::Strategy::Greedy);
  EXPECT_TRUE(r.found);           // 4 is no longer hard
  EXPECT_TRUE(r.labels.empty());  // 3 is no longer soft
}
