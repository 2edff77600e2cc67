// LabeledGraph (CSR adjacency, special vertices, grasp lookup) and CachedLabelSource (lazy,
// cached, incremental labels, and their adjacency-ordered view).

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <set>
#include <vector>

#include "rearrange/core/error.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/roadmap/label_source.hpp"
#include "rearrange/roadmap/labeled_graph.hpp"

using namespace rearrange;
using namespace rearrange::roadmap;

namespace {

Eigen::Vector3d point(double x, double y, double z) { return Eigen::Vector3d(x, y, z); }

template <typename F>
void expectError(ErrorKind kind, F&& f) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
  }
}

}  // namespace

TEST(LabeledGraph, AdjacencyListsBothDirectionsOfEveryEdgeWithOneId) {
  Rng rng(5);
  LabeledGraph graph(3);
  const int n = 30;
  for (int i = 0; i < n; ++i)
    graph.addVertex(point(rng.uniform01(), rng.uniform01(), rng.uniform01()));
  std::set<std::pair<VertexId, VertexId>> pairs;
  for (int k = 0; k < 120; ++k) {
    const auto a = static_cast<VertexId>(rng.index(n)), b = static_cast<VertexId>(rng.index(n));
    if (a == b) continue;
    const EdgeId e = graph.addEdge(a, b);
    EXPECT_EQ(graph.addEdge(b, a), e);  // one id per pair
    pairs.insert({std::min(a, b), std::max(a, b)});
  }
  EXPECT_EQ(graph.edgeCount(), pairs.size());
  EXPECT_FALSE(graph.finalized());
  graph.finalize();
  ASSERT_TRUE(graph.finalized());
  std::size_t entries = 0;
  for (VertexId v = 0; v < n; ++v) {
    EdgeId previous = kInvalidId;
    for (const Neighbor& nb : graph.neighbors(v)) {
      ++entries;
      EXPECT_GT(nb.edge, previous);  // increasing edge ids
      previous = nb.edge;
      const VertexId s = graph.edgeSource(nb.edge), t = graph.edgeTarget(nb.edge);
      EXPECT_TRUE((s == v && t == nb.vertex) || (t == v && s == nb.vertex));
      EXPECT_EQ(graph.findEdge(v, nb.vertex), nb.edge);
      EXPECT_NEAR(graph.edgeCost(nb.edge),
                  (graph.configuration(v) - graph.configuration(nb.vertex)).norm(), 1e-12);
      // The reverse entry exists with the same edge id.
      bool reverse = false;
      for (const Neighbor& back : graph.neighbors(nb.vertex))
        reverse |= back.vertex == v && back.edge == nb.edge;
      EXPECT_TRUE(reverse);
    }
  }
  EXPECT_EQ(entries, 2 * pairs.size());
  EXPECT_EQ(graph.findEdge(0, 0), kInvalidId);
}

TEST(LabeledGraph, ConfigurationsAreStoredContiguously) {
  LabeledGraph graph(3);
  graph.addVertex(point(1, 2, 3));
  graph.addVertex(point(4, 5, 6));
  EXPECT_EQ(graph.configurationData(1), graph.configurationData(0) + 3);
  EXPECT_EQ(graph.configuration(1), point(4, 5, 6));
  EXPECT_DOUBLE_EQ(graph.distance(0, 1), std::sqrt(27.0));
}

TEST(LabeledGraph, HomeAndGraspVertices) {
  LabeledGraph graph(2);
  const VertexId a = graph.addVertex(Eigen::Vector2d(0, 0));
  const VertexId home = graph.setHome(Eigen::Vector2d(-1, 0));
  graph.addEdge(home, a);
  EXPECT_EQ(graph.home(), home);
  EXPECT_EQ(graph.kind(home), VertexKind::Home);
  // Grasps added out of order are listed in grasp order.
  const GraspVertices g2 = graph.addGrasp(7, 2, Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 0.5));
  const GraspVertices g0 = graph.addGrasp(7, 0, Eigen::Vector2d(2, 1), Eigen::Vector2d(2, 0.5));
  graph.addEdge(g2.preGrasp, a);
  graph.addEdge(g0.preGrasp, a);
  graph.finalize();
  const Span<GraspVertices> grasps = graph.graspsAt(7);
  ASSERT_EQ(grasps.size(), 2u);
  EXPECT_EQ(grasps[0].grasp, 0);
  EXPECT_EQ(grasps[1].grasp, 2);
  EXPECT_EQ(graph.graspVertex(7, 2), g2.vertex);
  EXPECT_EQ(graph.graspVertex(7, 1), kInvalidId);
  EXPECT_EQ(graph.graspVertex(3, 0), kInvalidId);
  EXPECT_TRUE(graph.graspsAt(3).empty());
  EXPECT_TRUE(graph.graspsAt(-1).empty());
  EXPECT_EQ(graph.kind(g2.vertex), VertexKind::Grasp);
  EXPECT_EQ(graph.kind(g2.preGrasp), VertexKind::PreGrasp);
  EXPECT_EQ(graph.vertexPose(g2.vertex), 7);
  EXPECT_EQ(graph.vertexGrasp(g2.preGrasp), 2);
  EXPECT_EQ(graph.vertexPose(a), kInvalidId);
  // The approach edge is the grasp vertex's only edge.
  ASSERT_EQ(graph.neighbors(g2.vertex).size(), 1u);
  EXPECT_EQ(graph.neighbors(g2.vertex)[0].edge, g2.approach);
  EXPECT_EQ(graph.neighbors(g2.vertex)[0].vertex, g2.preGrasp);
  EXPECT_DOUBLE_EQ(graph.edgeCost(g2.approach), 0.5);
}

TEST(LabeledGraph, PosesAddedAfterConstructionJoinOnRefinalize) {
  LabeledGraph graph(2);
  const VertexId a = graph.addVertex(Eigen::Vector2d(0, 0));
  const VertexId b = graph.addVertex(Eigen::Vector2d(1, 0));
  const EdgeId ab = graph.addEdge(a, b);
  graph.finalize();
  const GraspVertices g = graph.addGrasp(0, 0, Eigen::Vector2d(1, 2), Eigen::Vector2d(1, 1));
  graph.addEdge(g.preGrasp, b);
  EXPECT_FALSE(graph.finalized());
  graph.finalize();
  EXPECT_EQ(graph.neighbors(b).size(), 2u);
  EXPECT_EQ(graph.findEdge(a, b), ab);  // old ids are kept
  EXPECT_EQ(graph.graspVertex(0, 0), g.vertex);
}

namespace {

/// Shortest-path lengths from `source` by Bellman-Ford over the edge list (independent of the
/// graph's own Dijkstra).
std::vector<double> bellmanFord(const LabeledGraph& graph, VertexId source) {
  std::vector<double> d(graph.vertexCount(), std::numeric_limits<double>::infinity());
  d[static_cast<std::size_t>(source)] = 0.0;
  for (std::size_t round = 0; round < graph.vertexCount(); ++round)
    for (EdgeId e = 0; e < static_cast<EdgeId>(graph.edgeCount()); ++e) {
      const auto a = static_cast<std::size_t>(graph.edgeSource(e));
      const auto b = static_cast<std::size_t>(graph.edgeTarget(e));
      d[b] = std::min(d[b], d[a] + graph.edgeCost(e));
      d[a] = std::min(d[a], d[b] + graph.edgeCost(e));
    }
  return d;
}

/// Home at the centre of the unit cube (vertex 0), n vertices at random points of it, and
/// `pairs` random pairs of those n + 1 joined (a pair of one vertex skipped); not finalized.
LabeledGraph randomGraph(Rng& rng, int n, int pairs) {
  LabeledGraph graph(3);
  graph.setHome(point(0.5, 0.5, 0.5));
  for (int i = 0; i < n; ++i)
    graph.addVertex(point(rng.uniform01(), rng.uniform01(), rng.uniform01()));
  for (int k = 0; k < pairs; ++k) {
    const auto a = static_cast<VertexId>(rng.index(n + 1)), b = static_cast<VertexId>(rng.index(n + 1));
    if (a != b) graph.addEdge(a, b);
  }
  return graph;
}

}  // namespace

TEST(LabeledGraph, DistanceLowerBoundIsBetweenEuclideanAndShortestPath) {
  Rng rng(9);
  const int n = 60;
  LabeledGraph graph = randomGraph(rng, n, 150);
  const VertexId home = graph.home();
  const VertexId island = graph.addVertex(point(2.0, 2.0, 2.0));
  const VertexId islandMate = graph.addVertex(point(2.0, 2.5, 2.0));
  graph.addEdge(island, islandMate);
  graph.finalize();

  const std::vector<double> fromHome = bellmanFord(graph, home);
  bool tighter = false;  // the landmarks beat the Euclidean bound somewhere
  for (VertexId a = 0; a < static_cast<VertexId>(graph.vertexCount()); ++a) {
    const std::vector<double> d = bellmanFord(graph, a);
    for (VertexId b = 0; b < static_cast<VertexId>(graph.vertexCount()); ++b) {
      const double bound = graph.distanceLowerBound(a, b);
      if (d[static_cast<std::size_t>(b)] == std::numeric_limits<double>::infinity()) {
        EXPECT_EQ(bound, std::numeric_limits<double>::infinity()) << a << " " << b;
        continue;
      }
      EXPECT_LE(bound, d[static_cast<std::size_t>(b)] + 1e-9) << a << " " << b;
      EXPECT_GE(bound, graph.distance(a, b) - 1e-12) << a << " " << b;
      tighter |= bound > graph.distance(a, b) + 1e-9;
    }
  }
  EXPECT_TRUE(tighter);
  // Home is a landmark: from it the bound is the shortest-path length itself.
  for (VertexId b = 0; b < static_cast<VertexId>(n + 1); ++b) {
    if (fromHome[static_cast<std::size_t>(b)] < std::numeric_limits<double>::infinity()) {
      EXPECT_NEAR(graph.distanceLowerBound(home, b), fromHome[static_cast<std::size_t>(b)], 1e-9);
    }
  }
  EXPECT_NEAR(graph.distanceLowerBound(island, islandMate), 0.5, 1e-12);

  // A new edge after refinalizing is a shortcut the bound must respect.
  const VertexId far = static_cast<VertexId>(
      std::max_element(fromHome.begin(), fromHome.begin() + n + 1) - fromHome.begin());
  graph.addEdge(home, far);
  graph.finalize();
  EXPECT_LE(graph.distanceLowerBound(home, far), graph.distance(home, far) + 1e-12);
}

TEST(LabeledGraph, DistancesToAPoseAreTheShortestPathsToItsNearestGraspVertex) {
  Rng rng(11);
  const int n = 50;
  LabeledGraph graph = randomGraph(rng, n, 120);
  // Pose 0 with three grasps, pose 2 with one; pose 1 has none.
  auto joinedGrasp = [&](PoseId pose, GraspId grasp) {
    const Eigen::Vector3d at = point(rng.uniform01(), rng.uniform01(), rng.uniform01());
    const GraspVertices g = graph.addGrasp(pose, grasp, at, at + point(0, 0, 0.05));
    graph.addEdge(g.preGrasp, static_cast<VertexId>(rng.index(n + 1)));
    return g.vertex;
  };
  const std::vector<VertexId> pose0 = {joinedGrasp(0, 0), joinedGrasp(0, 1), joinedGrasp(0, 2)};
  joinedGrasp(2, 0);
  graph.finalize();

  auto expectShortest = [&] {
    std::vector<double> nearest(graph.vertexCount(), std::numeric_limits<double>::infinity());
    for (VertexId g : pose0) {
      const std::vector<double> d = bellmanFord(graph, g);
      for (std::size_t v = 0; v < d.size(); ++v) nearest[v] = std::min(nearest[v], d[v]);
    }
    const std::vector<double>* field = graph.distancesToPose(0);
    ASSERT_NE(field, nullptr);
    ASSERT_EQ(field->size(), graph.vertexCount());
    for (std::size_t v = 0; v < nearest.size(); ++v) EXPECT_NEAR((*field)[v], nearest[v], 1e-12) << v;
  };
  expectShortest();
  EXPECT_EQ(graph.distancesToPose(0), graph.distancesToPose(0));  // computed once
  EXPECT_EQ(graph.distancesToPose(1), nullptr);
  EXPECT_EQ(graph.distancesToPose(7), nullptr);
  ASSERT_NE(graph.distancesToPose(2), nullptr);
  EXPECT_EQ((*graph.distancesToPose(2))[static_cast<std::size_t>(graph.graspVertex(2, 0))], 0.0);

  // A shortcut added and refinalized: the distances are those of the new graph.
  graph.addEdge(graph.home(), graph.graspsAt(0)[1].preGrasp);
  graph.finalize();
  expectShortest();
  graph.addVertex(point(0, 0, 0));
  expectError(ErrorKind::InvalidArgument, [&] { graph.distancesToPose(0); });
}

TEST(LabeledGraph, RejectsBadInput) {
  expectError(ErrorKind::InvalidArgument, [] { LabeledGraph(0); });
  LabeledGraph graph(2);
  const VertexId a = graph.addVertex(Eigen::Vector2d(0, 0));
  expectError(ErrorKind::InvalidArgument, [&] { graph.addVertex(point(0, 0, 0)); });
  expectError(ErrorKind::NonFinite, [&] { graph.addVertex(Eigen::Vector2d(std::nan(""), 0)); });
  expectError(ErrorKind::InvalidArgument, [&] { graph.addEdge(a, a); });
  expectError(ErrorKind::InvalidArgument, [&] { graph.addEdge(a, 5); });
  graph.setHome(Eigen::Vector2d(1, 1));
  expectError(ErrorKind::InvalidArgument, [&] { graph.setHome(Eigen::Vector2d(2, 2)); });
  graph.addGrasp(0, 0, Eigen::Vector2d(1, 2), Eigen::Vector2d(1, 1));
  expectError(ErrorKind::InvalidArgument,
              [&] { graph.addGrasp(0, 0, Eigen::Vector2d(1, 2), Eigen::Vector2d(1, 1)); });
  expectError(ErrorKind::InvalidArgument,
              [&] { graph.addGrasp(-1, 0, Eigen::Vector2d(1, 2), Eigen::Vector2d(1, 1)); });
}

namespace {

/// Labels of a 1-D "world": edge e of a graph on the line is labelled by the poses whose point
/// lies within the edge's span (transit), widened by `held` on both sides in transfer mode, and
/// blocked in transfer with grasp 1.
class IntervalLabels : public CachedLabelSource {
 public:
  IntervalLabels(const LabeledGraph& graph, std::vector<double> poses)
      : CachedLabelSource(1, 2), graph_(graph), poses_(std::move(poses)) {}
  void addPose(double x) { poses_.push_back(x); }
  int computeCalls = 0;

 protected:
  std::size_t labeledEdgeCount() const override { return graph_.edgeCount(); }
  std::size_t labeledPoseCount() const override { return poses_.size(); }
  bool motionBlocked(EdgeId, const LabelMode& mode) override {
    return mode.kind == MotionKind::Transfer && mode.grasp == 1;
  }
  void computeLabels(EdgeId edge, const LabelMode& mode, PoseId first, PoseId end,
                     std::vector<PoseId>& labels) override {
    ++computeCalls;
    const double a = graph_.configuration(graph_.edgeSource(edge))[0];
    const double b = graph_.configuration(graph_.edgeTarget(edge))[0];
    const double widen = mode.kind == MotionKind::Transfer ? 0.5 : 0.0;
    for (PoseId p = first; p < end; ++p)
      if (poses_[p] >= std::min(a, b) - widen && poses_[p] <= std::max(a, b) + widen)
        labels.push_back(p);
  }

 private:
  const LabeledGraph& graph_;
  std::vector<double> poses_;
};

std::vector<PoseId> toVector(Span<PoseId> s) { return std::vector<PoseId>(s.begin(), s.end()); }

/// Three vertices at x = 0, 1, 2 on a line, joined by the edges e01 and e12; finalized.
struct LineOfThree {
  LabeledGraph graph{1};
  EdgeId e01 = kInvalidId, e12 = kInvalidId;
  LineOfThree() {
    for (double x : {0.0, 1.0, 2.0}) graph.addVertex(Eigen::VectorXd::Constant(1, x));
    e01 = graph.addEdge(0, 1);
    e12 = graph.addEdge(1, 2);
    graph.finalize();
  }
};

/// IntervalLabels whose hook, when told to, stores every edge's transit labels in bulk.
class BulkLabels : public IntervalLabels {
 public:
  using IntervalLabels::IntervalLabels;
  int hookCalls = 0;
  bool bulkNext = false;

 protected:
  void beforeComputing(const Termination&) override {
    ++hookCalls;
    if (!bulkNext) return;
    bulkNext = false;
    const auto poses = static_cast<PoseId>(labeledPoseCount());
    for (EdgeId e = 0; e < static_cast<EdgeId>(labeledEdgeCount()); ++e) {
      std::vector<PoseId> labels;
      computeLabels(e, LabelMode::transit(), 0, poses, labels);
      preload(e, LabelMode::transit(), false, labels, poses);
    }
  }
};

}  // namespace

TEST(CachedLabelSource, AskedBeforeComputingOnlyAndWhatTheHookStoresIsNotComputedAgain) {
  const LineOfThree line;
  BulkLabels source(line.graph, {0.5, 1.7, 1.2, -0.3});
  const LabelMode transit = LabelMode::transit();

  EXPECT_EQ(toVector(source.labels(line.e01, transit, Termination::never()).poses),
            (std::vector<PoseId>{0}));
  EXPECT_EQ(source.hookCalls, 1);
  source.labels(line.e01, transit, Termination::never());
  EXPECT_EQ(source.hookCalls, 1) << "nothing to compute, no call";

  // The hook labels every edge; the request it came before is then served from the cache.
  source.bulkNext = true;
  EXPECT_EQ(toVector(source.labels(line.e12, transit, Termination::never()).poses),
            (std::vector<PoseId>{1, 2}));
  EXPECT_EQ(source.hookCalls, 2);
  EXPECT_EQ(source.labelsComputed(), 1u);

  // Another mode is still computed on request.
  EXPECT_EQ(
      toVector(source.labels(line.e12, LabelMode::transfer(0, 0), Termination::never()).poses),
      (std::vector<PoseId>{0, 1, 2}));
  EXPECT_EQ(source.hookCalls, 3);
  EXPECT_EQ(source.labelsComputed(), 2u);
}

TEST(CachedLabelSource, ComputesOnceCachesAndExtendsToNewPoses) {
  LineOfThree line;
  LabeledGraph& graph = line.graph;
  const EdgeId e01 = line.e01, e12 = line.e12;
  IntervalLabels source(graph, {0.5, 1.7, 1.2, -0.3});
  const LabelMode transit = LabelMode::transit();
  const LabelMode transfer = LabelMode::transfer(0, 0);

  EXPECT_EQ(toVector(source.labels(e01, transit, Termination::never()).poses),
            (std::vector<PoseId>{0}));
  EXPECT_EQ(toVector(source.labels(e12, transit, Termination::never()).poses),
            (std::vector<PoseId>{1, 2}));
  EXPECT_EQ(toVector(source.labels(e01, transfer, Termination::never()).poses),
            (std::vector<PoseId>{0, 2, 3}));
  EXPECT_EQ(source.labelsComputed(), 3u);
  const Span<PoseId> first = source.labels(e12, transit, Termination::never()).poses;
  EXPECT_EQ(source.labelsComputed(), 3u);  // served from the cache
  EXPECT_EQ(source.computeCalls, 3);

  const EdgeLabels blocked = source.labels(e01, LabelMode::transfer(0, 1), Termination::never());
  EXPECT_TRUE(blocked.blocked);
  EXPECT_TRUE(blocked.poses.empty());
  EXPECT_EQ(source.computeCalls, 3);  // a blocked motion needs no labels
  EXPECT_EQ(source.labelsComputed(), 4u);

  // A pose appended later is labelled on next use, and only it is computed.
  source.addPose(0.8);
  EXPECT_EQ(toVector(source.labels(e01, transit, Termination::never()).poses),
            (std::vector<PoseId>{0, 4}));
  EXPECT_EQ(toVector(source.labels(e12, transit, Termination::never()).poses),
            (std::vector<PoseId>{1, 2}));
  EXPECT_EQ(source.labelsComputed(), 6u);
  // Spans handed out earlier stay valid.
  EXPECT_EQ(toVector(first), (std::vector<PoseId>{1, 2}));

  // Edges added later are labelled too.
  graph.addVertex(Eigen::VectorXd::Constant(1, 3.0));
  const EdgeId e23 = graph.addEdge(2, 3);
  graph.finalize();
  EXPECT_TRUE(source.labels(e23, transit, Termination::never()).poses.empty());

  source.clearCache();
  EXPECT_EQ(toVector(source.labels(e01, transit, Termination::never()).poses),
            (std::vector<PoseId>{0, 4}));
  EXPECT_EQ(source.labelsComputed(), 8u);
}

/// Every slot of `view` holds what the cache holds for its edge in `mode` (read without
/// computing, which would drop the view).
void expectViewMatches(const LabeledGraph& graph, const IntervalLabels& source,
                       const AdjacentLabels& view, const LabelMode& mode) {
  ASSERT_EQ(view.slotCount(), 2 * graph.edgeCount());
  for (VertexId v = 0; v < static_cast<VertexId>(graph.vertexCount()); ++v) {
    const Span<Neighbor> neighbors = graph.neighbors(v);
    for (std::size_t i = 0; i < neighbors.size(); ++i) {
      const EdgeLabels viewed = view.at(graph.adjacencyBegin(v) + i);
      PoseId covered = -1;
      const EdgeLabels direct = source.cached(neighbors[i].edge, mode, covered);
      EXPECT_GE(covered, 0) << "vertex " << v << " slot " << i;
      EXPECT_EQ(viewed.blocked, direct.blocked) << "vertex " << v << " slot " << i;
      EXPECT_EQ(toVector(viewed.poses), toVector(direct.poses)) << "vertex " << v << " slot " << i;
    }
  }
}

TEST(CachedLabelSource, AdjacentLabelsOnceEveryEdgeOfTheModeIsLabelled) {
  LabeledGraph graph(1);
  for (double x : {0.0, 1.0, 2.0, 3.0}) graph.addVertex(Eigen::VectorXd::Constant(1, x));
  graph.addEdge(0, 1);
  graph.addEdge(1, 2);
  graph.addEdge(2, 3);
  graph.addEdge(0, 2);
  graph.finalize();
  IntervalLabels source(graph, {0.5, 1.7, 1.2, -0.3});
  const LabelMode transit = LabelMode::transit();
  const LabelMode blockedMode = LabelMode::transfer(0, 1);

  // Nothing labelled yet: no view, and asking computes nothing.
  EXPECT_EQ(source.adjacentLabels(graph, transit), nullptr);
  EXPECT_EQ(source.labelsComputed(), 0u);
  for (EdgeId e = 0; e < 3; ++e) source.labels(e, transit, Termination::never());
  EXPECT_EQ(source.adjacentLabels(graph, transit), nullptr);  // edge 3 is not labelled
  source.labels(3, transit, Termination::never());
  const AdjacentLabels* view = source.adjacentLabels(graph, transit);
  ASSERT_NE(view, nullptr);
  EXPECT_EQ(source.adjacentLabels(graph, transit), view);  // kept while nothing changes
  expectViewMatches(graph, source, *view, transit);
  EXPECT_EQ(source.adjacentLabels(graph, LabelMode::transfer(0, 0)), nullptr);  // another mode

  // Blocked edges count as labelled.
  for (EdgeId e = 0; e < 4; ++e) source.labels(e, blockedMode, Termination::never());
  const AdjacentLabels* blocked = source.adjacentLabels(graph, blockedMode);
  ASSERT_NE(blocked, nullptr);
  expectViewMatches(graph, source, *blocked, blockedMode);

  // A pose added to the pool: no view until every edge covers it, then one with its labels. A
  // blocked mode needs no labels for it.
  source.addPose(0.8);
  EXPECT_EQ(source.adjacentLabels(graph, transit), nullptr);
  const std::uint64_t computed = source.labelsComputed();
  ASSERT_NE(source.adjacentLabels(graph, blockedMode), nullptr);
  EXPECT_EQ(source.labelsComputed(), computed);
  for (EdgeId e = 0; e < 4; ++e) source.labels(e, transit, Termination::never());
  view = source.adjacentLabels(graph, transit);
  ASSERT_NE(view, nullptr);
  expectViewMatches(graph, source, *view, transit);

  // Labels stored from elsewhere replace what the view shows.
  source.preload(1, transit, false, {0, 3}, 5);
  view = source.adjacentLabels(graph, transit);
  ASSERT_NE(view, nullptr);
  expectViewMatches(graph, source, *view, transit);
  EXPECT_EQ(toVector(source.labels(1, transit, Termination::never()).poses),
            (std::vector<PoseId>{0, 3}));

  // Labels of poses added later, extended from elsewhere: no view until every edge has them.
  source.addPose(2.5);
  EXPECT_EQ(source.adjacentLabels(graph, transit), nullptr);
  for (EdgeId e = 0; e < 4; ++e)
    ASSERT_TRUE(source.extend(e, transit, 5,
                              e == 2 ? std::vector<PoseId>{5} : std::vector<PoseId>{}, 6));
  view = source.adjacentLabels(graph, transit);
  ASSERT_NE(view, nullptr);
  expectViewMatches(graph, source, *view, transit);
  // Vertex 2's edges are 1, 2 and 3 in that order; edge 2 (2 -- 3) has the added pose.
  EXPECT_EQ(toVector(view->at(graph.adjacencyBegin(2) + 1).poses), (std::vector<PoseId>{5}));

  // An edge added to the graph has no labels yet; a graph not finalized has no adjacency.
  graph.addVertex(Eigen::VectorXd::Constant(1, 4.0));
  graph.addEdge(3, 4);
  EXPECT_EQ(source.adjacentLabels(graph, transit), nullptr);
  graph.finalize();
  EXPECT_EQ(source.adjacentLabels(graph, transit), nullptr);
  source.labels(4, transit, Termination::never());
  view = source.adjacentLabels(graph, transit);
  ASSERT_NE(view, nullptr);
  expectViewMatches(graph, source, *view, transit);

  source.clearCache();
  EXPECT_EQ(source.adjacentLabels(graph, transit), nullptr);
}

TEST(CachedLabelSource, RejectsUnknownEdgesAndModes) {
  LabeledGraph graph(1);
  graph.addVertex(Eigen::VectorXd::Constant(1, 0.0));
  graph.addVertex(Eigen::VectorXd::Constant(1, 1.0));
  const EdgeId e = graph.addEdge(0, 1);
  graph.finalize();
  IntervalLabels source(graph, {0.5});
  expectError(ErrorKind::InvalidArgument,
              [&] { source.labels(e + 1, LabelMode::transit(), Termination::never()); });
  expectError(ErrorKind::InvalidArgument,
              [&] { source.labels(-1, LabelMode::transit(), Termination::never()); });
  expectError(ErrorKind::InvalidArgument,
              [&] { source.labels(e, LabelMode::transfer(1, 0), Termination::never()); });
  expectError(ErrorKind::InvalidArgument,
              [&] { source.labels(e, LabelMode::transfer(0, 2), Termination::never()); });
}
