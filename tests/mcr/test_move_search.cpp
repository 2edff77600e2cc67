// The whole-move search (transit-in, transfer per grasp or grasp class, transit-out) against brute
// force over (grasp at each end, three simple paths) on random small labeled graphs.

#include <gtest/gtest.h>

#include <cstdio>

#include "random_labeled_graph.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/mcr/move_search.hpp"

using namespace rearrange;
using rearrange::testing::compareCost;
using rearrange::testing::PathCost;
using rearrange::testing::TableLabelSource;

namespace {

constexpr int kPoses = 6;
constexpr int kGrasps = 3;
constexpr TypeId kType = 0;
constexpr PoseId kFrom = 0;
constexpr PoseId kTo = 1;

struct MoveCase {
  roadmap::LabeledGraph graph{2};
  TableLabelSource source;
  mcr::MoveQuery query;
  std::vector<GraspId> classes;  ///< findMove()'s grasp classes (empty: each grasp its own)
  std::set<PoseId> hard, soft;
};

Eigen::Vector2d randomPoint(Rng& rng) { return Eigen::Vector2d(rng.uniform01(), rng.uniform01()); }

/// The class of grasp g in `c` (each grasp its own without classes).
GraspId classOf(const MoveCase& c, GraspId g) {
  return c.classes.empty() ? g : c.classes[static_cast<std::size_t>(g)];
}

/// The vertices whose configurations are the waypoints of `path` (the search returns waypoints).
std::vector<VertexId> verticesOf(const roadmap::LabeledGraph& graph, const JointPath& path) {
  std::vector<VertexId> out;
  for (const Eigen::VectorXd& q : path) {
    VertexId at = kInvalidId;
    for (VertexId v = 0; v < static_cast<VertexId>(graph.vertexCount()) && at == kInvalidId; ++v)
      if (graph.configuration(v) == q) at = v;
    EXPECT_NE(at, kInvalidId) << "a waypoint that is no vertex";
    out.push_back(at);
  }
  return out;
}

void makeCase(MoveCase& c, std::uint64_t seed, std::vector<GraspId> classes = {}) {
  Rng rng(seed);
  const int n = 5 + static_cast<int>(rng.index(3));
  rearrange::testing::randomRoadmap(c.graph, n, 0.5, rng);
  auto joinRandomly = [&](VertexId v) {
    const int joins = 1 + static_cast<int>(rng.index(2));
    for (int j = 0; j < joins; ++j) c.graph.addEdge(v, static_cast<VertexId>(rng.index(n)));
  };
  joinRandomly(c.graph.setHome(randomPoint(rng)));
  // Grasp vertices for the moved object's poses and one other pose; some grasp vertices get an
  // extra edge so that passing through them would be possible (and must not happen).
  for (PoseId pose : {kFrom, kTo, PoseId{2}})
    for (GraspId g = 0; g < kGrasps; ++g) {
      if (!rng.bernoulli(0.7)) continue;
      const roadmap::GraspVertices added =
          c.graph.addGrasp(pose, g, randomPoint(rng), randomPoint(rng));
      joinRandomly(added.preGrasp);
      if (rng.bernoulli(0.3)) c.graph.addEdge(added.vertex, static_cast<VertexId>(rng.index(n)));
    }
  c.graph.finalize();
  for (EdgeId e = 0; e < static_cast<EdgeId>(c.graph.edgeCount()); ++e) {
    rearrange::testing::randomLabels(c.source, e, roadmap::LabelMode::transit(), kPoses, 0.15, rng);
    for (GraspId g = 0; g < kGrasps; ++g) {
      const roadmap::LabelMode transfer = roadmap::LabelMode::transfer(kType, g);
      if (rng.bernoulli(0.05))
        c.source.block(e, transfer);
      else
        rearrange::testing::randomLabels(c.source, e, transfer, kPoses, 0.15, rng);
    }
  }
  c.query.from = kFrom;
  c.query.to = kTo;
  c.classes = std::move(classes);
  for (PoseId p = 0; p < kPoses; ++p) {
    const double hardChance = p == kFrom ? 0.3 : p == kTo ? 0.05 : 0.15;
    if (rng.bernoulli(hardChance)) {
      c.query.hard.push_back(p);
      c.hard.insert(p);
    }
    if (rng.bernoulli(0.7)) {
      c.query.soft.push_back(p);
      c.soft.insert(p);
    }
  }
}

/// The non-dominated paths of a segment (enough for the optimum of a union over segments).
std::vector<PathCost> pareto(const std::vector<PathCost>& paths) {
  std::vector<PathCost> out;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    bool dominated = false;
    for (std::size_t j = 0; j < paths.size() && !dominated; ++j) {
      if (i == j) continue;
      const bool subset = std::includes(paths[i].labels.begin(), paths[i].labels.end(),
                                        paths[j].labels.begin(), paths[j].labels.end());
      const bool strictly =
          paths[j].labels != paths[i].labels || paths[j].length < paths[i].length || j < i;
      dominated = subset && paths[j].length <= paths[i].length && strictly;
    }
    if (!dominated) out.push_back(paths[i]);
  }
  return out;
}

struct Brute {
  bool found = false;
  std::size_t count = 0;
  double length = 0.0;
};

Brute bruteForce(const MoveCase& c, bool feasible) {
  const std::set<PoseId> soft = feasible ? std::set<PoseId>{} : c.soft;
  std::set<PoseId> hardIn = c.hard, hardTransfer = c.hard, hardOut = c.hard;
  hardIn.insert(kFrom);
  hardTransfer.erase(kFrom);
  hardOut.insert(kTo);
  const VertexId home = c.graph.home();
  Brute best;
  for (const roadmap::GraspVertices& g : c.graph.graspsAt(kFrom))
    for (const roadmap::GraspVertices& h : c.graph.graspsAt(kTo)) {
      if (classOf(c, h.grasp) != classOf(c, g.grasp)) continue;
      const VertexId at = h.vertex;
      const auto in = pareto(rearrange::testing::simplePaths(
          c.graph, c.source, home, g.vertex, roadmap::LabelMode::transit(), hardIn, soft));
      const auto transfer = pareto(rearrange::testing::simplePaths(
          c.graph, c.source, g.vertex, at, roadmap::LabelMode::transfer(kType, classOf(c, g.grasp)),
          hardTransfer, soft));
      const auto out = pareto(rearrange::testing::simplePaths(
          c.graph, c.source, at, home, roadmap::LabelMode::transit(), hardOut, soft));
      for (const PathCost& a : in)
        for (const PathCost& b : transfer)
          for (const PathCost& d : out) {
            std::set<PoseId> all = a.labels;
            all.insert(b.labels.begin(), b.labels.end());
            all.insert(d.labels.begin(), d.labels.end());
            const double length = a.length + b.length + d.length;
            if (!best.found || compareCost(all.size(), length, best.count, best.length) < 0)
              best = {true, all.size(), length};
          }
    }
  return best;
}

/// The result is a real move: segments join at the right vertices over graph edges, avoid the
/// hard poses of each segment, and its labels and length are those of its edges.
void expectConsistent(const MoveCase& c, const mcr::MoveResult& r, bool feasible) {
  const VertexId home = c.graph.home();
  const Move& m = r.move;
  EXPECT_EQ(m.object, c.query.object);
  EXPECT_EQ(m.from, kFrom);
  EXPECT_EQ(m.to, kTo);
  ASSERT_NE(m.grasp, kInvalidId);
  ASSERT_EQ(classOf(c, m.placeGrasp), classOf(c, m.grasp));
  const VertexId atFrom = c.graph.graspVertex(kFrom, m.grasp),
                 atTo = c.graph.graspVertex(kTo, m.placeGrasp);
  const std::vector<VertexId> transitIn = verticesOf(c.graph, m.transitIn),
                              transfer = verticesOf(c.graph, m.transfer),
                              transitOut = verticesOf(c.graph, m.transitOut);
  ASSERT_EQ(transitIn.front(), home);
  ASSERT_EQ(transitIn.back(), atFrom);
  ASSERT_EQ(transfer.front(), atFrom);
  ASSERT_EQ(transfer.back(), atTo);
  ASSERT_EQ(transitOut.front(), atTo);
  ASSERT_EQ(transitOut.back(), home);
  std::set<PoseId> labels;
  double length = 0.0;
  auto walk = [&](const std::vector<VertexId>& path, const roadmap::LabelMode& mode,
                  PoseId extraHard, PoseId notHard) {
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      if (i > 0) {
        EXPECT_NE(c.graph.kind(path[i]), roadmap::VertexKind::Grasp) << "passes a grasp vertex";
      }
      const EdgeId e = c.graph.findEdge(path[i], path[i + 1]);
      ASSERT_NE(e, kInvalidId);
      bool blocked = false;
      for (PoseId p : c.source.get(e, mode, blocked)) {
        const bool hard = (c.hard.count(p) > 0 && p != notHard) || p == extraHard;
        EXPECT_FALSE(hard) << "touches hard pose " << p;
        if (c.soft.count(p)) labels.insert(p);
      }
      EXPECT_FALSE(blocked);
      length += c.graph.edgeCost(e);
    }
  };
  walk(transitIn, roadmap::LabelMode::transit(), kFrom, kInvalidId);
  walk(transfer, roadmap::LabelMode::transfer(kType, classOf(c, m.grasp)), kInvalidId, kFrom);
  walk(transitOut, roadmap::LabelMode::transit(), kTo, kInvalidId);
  EXPECT_NEAR(length, r.length, 1e-9);
  if (!feasible) {
    EXPECT_EQ(std::vector<PoseId>(labels.begin(), labels.end()), r.labels);
  }
}

}  // namespace

class MoveSearchBruteForce : public ::testing::TestWithParam<std::vector<GraspId>> {};

// Without grasp classes (a move keeps its grasp) and with grasps 0 and 1 of one class (a move
// may pick with one and place with the other, labelled in the class's mode).
INSTANTIATE_TEST_SUITE_P(GraspClasses, MoveSearchBruteForce,
                         ::testing::Values(std::vector<GraspId>{}, std::vector<GraspId>{0, 0, 2}));

TEST_P(MoveSearchBruteForce, ExactGreedyAndFeasible) {
  mcr::LayeredSearch search;
  int found = 0, greedyOptimal = 0, regrasped = 0;
  // Every query with the pose distance bounds and with landmark bounds alone, each with the
  // transit-in searched from the grasps back to home and forwards from home.
  for (std::uint64_t run = 0; run < 1600; ++run) {
    const std::uint64_t seed = run / 4 + 1;
    search.setPoseDistanceBounds(run % 2 == 0);
    search.setStartLayerFromItsEnds(run / 2 % 2 == 0);
    MoveCase c;
    makeCase(c, seed, GetParam());
    const Brute mcrBest = bruteForce(c, false);
    const Brute feasibleBest = bruteForce(c, true);
    auto find = [&](mcr::Strategy strategy) {
      return mcr::findMove(search, c.graph, c.source, c.query.with(strategy), kType, c.classes);
    };
    const auto exact = find(mcr::Strategy::Exact);
    const auto greedy = find(mcr::Strategy::Greedy);
    const auto feasible = find(mcr::Strategy::Feasible);
    ASSERT_EQ(exact.found, mcrBest.found) << "seed " << seed;
    ASSERT_EQ(greedy.found, mcrBest.found) << "seed " << seed;
    ASSERT_EQ(feasible.found, feasibleBest.found) << "seed " << seed;
    if (!mcrBest.found) continue;
    ++found;
    EXPECT_EQ(compareCost(exact.labels.size(), exact.length, mcrBest.count, mcrBest.length), 0)
        << "seed " << seed << ": exact " << exact.labels.size() << "/" << exact.length
        << ", brute force " << mcrBest.count << "/" << mcrBest.length;
    const int g =
        compareCost(greedy.labels.size(), greedy.length, exact.labels.size(), exact.length);
    EXPECT_GE(g, 0) << "seed " << seed;
    greedyOptimal += g == 0;
    EXPECT_NEAR(feasible.length, feasibleBest.length, 1e-9) << "seed " << seed;
    EXPECT_TRUE(feasible.labels.empty());
    expectConsistent(c, exact, false);
    expectConsistent(c, greedy, false);
    expectConsistent(c, feasible, true);
    regrasped += exact.move.grasp != exact.move.placeGrasp;
  }
  EXPECT_GT(found, 400);
  if (GetParam().empty()) {
    EXPECT_EQ(regrasped, 0);
  } else {
    EXPECT_GT(regrasped, 40);  // the classes matter: some optimal moves change grasp
  }
  std::printf("[ greedy MCR ] optimal on %d of %d random move queries (%.1f %%)\n", greedyOptimal,
              found, 100.0 * greedyOptimal / found);
}

TEST(MoveSearch, ChoosesTheGraspThatMinimisesTheUnionOfLabels) {
  // 1-D: home at 0, grasps 0 and 1 of `from` at 1 and 2, of `to` at -1 and -2. Transfers go
  // across (pre-grasp to pre-grasp); transfers through home are blocked.
  roadmap::LabeledGraph graph(1);
  auto at = [](double x) { return Eigen::VectorXd::Constant(1, x); };
  const VertexId home = graph.setHome(at(0.0));
  const auto f0 = graph.addGrasp(kFrom, 0, at(1.0), at(0.9));
  const auto f1 = graph.addGrasp(kFrom, 1, at(2.0), at(1.9));
  const auto t0 = graph.addGrasp(kTo, 0, at(-1.0), at(-0.9));
  const auto t1 = graph.addGrasp(kTo, 1, at(-2.0), at(-1.9));
  const EdgeId homeF0 = graph.addEdge(home, f0.preGrasp);
  const EdgeId homeF1 = graph.addEdge(home, f1.preGrasp);
  const EdgeId homeT0 = graph.addEdge(home, t0.preGrasp);
  const EdgeId homeT1 = graph.addEdge(home, t1.preGrasp);
  const EdgeId across0 = graph.addEdge(f0.preGrasp, t0.preGrasp);
  const EdgeId across1 = graph.addEdge(f1.preGrasp, t1.preGrasp);
  graph.finalize();
  TableLabelSource source;
  for (GraspId g : {0, 1})
    for (EdgeId e : {homeF0, homeF1, homeT0, homeT1})
      source.block(e, roadmap::LabelMode::transfer(kType, g));
  const roadmap::LabelMode transit = roadmap::LabelMode::transit();
  source.set(across0, roadmap::LabelMode::transfer(kType, 0), {5});
  source.set(homeF1, transit, {5});
  source.set(across1, transit, {5});  // every way to grasp 1 at `from` hits 5
  mcr::LayeredSearch search;
  mcr::MoveQuery q;
  std::vector<GraspId> classes;  // each grasp its own class unless set
  auto find = [&](mcr::Strategy strategy) {
    return mcr::findMove(search, graph, source, q.with(strategy), kType, classes);
  };
  q.from = kFrom;
  q.to = kTo;
  q.soft = {4, 5};
  // Both grasps cost {5} (grasp 0 in transfer, grasp 1 in transit-in); grasp 0 is shorter.
  auto r = find(mcr::Strategy::Exact);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.move.grasp, 0);
  EXPECT_EQ(r.labels, (std::vector<PoseId>{5}));
  EXPECT_NEAR(r.length, 4.0, 1e-12);
  // Every way home from grasp 0 at `to` now hits 4: grasp 0 costs {4, 5}, grasp 1 still {5}.
  source.set(homeT0, transit, {4});
  source.set(across0, transit, {4});
  for (mcr::Strategy s : {mcr::Strategy::Exact, mcr::Strategy::Greedy}) {
    r = find(s);
    ASSERT_TRUE(r.found);
    EXPECT_EQ(r.move.grasp, 1);
    EXPECT_EQ(r.labels, (std::vector<PoseId>{5}));
    EXPECT_EQ(verticesOf(graph, r.move.transitIn),
              (std::vector<VertexId>{home, f1.preGrasp, f1.vertex}));
    EXPECT_EQ(verticesOf(graph, r.move.transitOut),
              (std::vector<VertexId>{t1.vertex, t1.preGrasp, home}));
  }
}

TEST(MoveSearch, OwnPosesAreHardForTransitsOnly) {
  // Home, `from` and `to` in a triangle. The object at `from` blocks transit-in when on its
  // edges, the object at `to` transit-out; on the transfer edge `from` is carried, not hard.
  roadmap::LabeledGraph graph(1);
  const VertexId home = graph.setHome(Eigen::VectorXd::Constant(1, 0.0));
  const auto f = graph.addGrasp(kFrom, 0, Eigen::VectorXd::Constant(1, 1.0),
                                Eigen::VectorXd::Constant(1, 0.9));
  const auto t = graph.addGrasp(kTo, 0, Eigen::VectorXd::Constant(1, -1.0),
                                Eigen::VectorXd::Constant(1, -0.9));
  const EdgeId in = graph.addEdge(home, f.preGrasp);
  const EdgeId out = graph.addEdge(home, t.preGrasp);
  const EdgeId across = graph.addEdge(f.preGrasp, t.preGrasp);
  graph.finalize();
  TableLabelSource source;
  const auto transfer = roadmap::LabelMode::transfer(kType, 0);
  source.set(across, transfer, {kFrom, kTo});
  source.block(in, transfer);
  source.block(out, transfer);
  source.set(across, roadmap::LabelMode::transit(), {kFrom, kTo});  // closes the way round
  mcr::LayeredSearch search;
  mcr::MoveQuery q;
  std::vector<GraspId> classes;  // each grasp its own class unless set
  auto find = [&](mcr::Strategy strategy) {
    return mcr::findMove(search, graph, source, q.with(strategy), kType, classes);
  };
  q.from = kFrom;
  q.to = kTo;
  q.hard = {kFrom};  // listed, but carried during transfer
  q.soft = {kFrom, kTo};
  auto r = find(mcr::Strategy::Greedy);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.labels, (std::vector<PoseId>{kFrom, kTo}));
  source.set(in, roadmap::LabelMode::transit(), {kFrom});
  EXPECT_FALSE(find(mcr::Strategy::Greedy).found);
  source.set(in, roadmap::LabelMode::transit(), {});
  source.set(out, roadmap::LabelMode::transit(), {kTo});
  EXPECT_FALSE(find(mcr::Strategy::Greedy).found);
  source.set(out, roadmap::LabelMode::transit(), {kFrom});  // from is empty after the move
  q.hard.clear();
  r = find(mcr::Strategy::Feasible);
  EXPECT_TRUE(r.found);
}

TEST(MoveSearch, RejectsBadQueries) {
  roadmap::LabeledGraph graph(1);
  graph.addVertex(Eigen::VectorXd::Constant(1, 0.0));
  graph.finalize();
  TableLabelSource source;
  mcr::LayeredSearch search;
  mcr::MoveQuery q;
  std::vector<GraspId> classes;  // each grasp its own class unless set
  auto find = [&](mcr::Strategy strategy) {
    return mcr::findMove(search, graph, source, q.with(strategy), kType, classes);
  };
  q.from = 0;
  q.to = 1;
  EXPECT_THROW(find(mcr::Strategy::Greedy), Error);  // no home
  graph.setHome(Eigen::VectorXd::Constant(1, 1.0));
  graph.finalize();
  q.to = 0;
  EXPECT_THROW(find(mcr::Strategy::Greedy), Error);  // to itself
  q.to = 1;
  const auto r = find(mcr::Strategy::Greedy);  // no grasps
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.counters.queries, 1u);
}

TEST(MoveSearch, RegraspsWithinAGraspClassOnly) {
  // `from` has only grasp 0, `to` only grasp 1: no move keeps its grasp. With grasps 0 and 1 in
  // one class the move picks with 0, places with 1, and its transfer reads the class's labels.
  roadmap::LabeledGraph graph(1);
  auto at = [](double x) { return Eigen::VectorXd::Constant(1, x); };
  const VertexId home = graph.setHome(at(0.0));
  const auto f = graph.addGrasp(kFrom, 0, at(1.0), at(0.9));
  const auto t = graph.addGrasp(kTo, 1, at(-1.0), at(-0.9));
  const EdgeId homeF = graph.addEdge(home, f.preGrasp);
  const EdgeId homeT = graph.addEdge(home, t.preGrasp);
  const EdgeId across = graph.addEdge(f.preGrasp, t.preGrasp);
  graph.finalize();
  TableLabelSource source;
  for (EdgeId e : {homeF, homeT}) source.block(e, roadmap::LabelMode::transfer(kType, 0));
  source.set(across, roadmap::LabelMode::transfer(kType, 0), {3});
  source.block(across, roadmap::LabelMode::transfer(kType, 1));  // not the class's mode: unused
  mcr::LayeredSearch search;
  mcr::MoveQuery q;
  std::vector<GraspId> classes;  // each grasp its own class unless set
  auto find = [&](mcr::Strategy strategy) {
    return mcr::findMove(search, graph, source, q.with(strategy), kType, classes);
  };
  q.from = kFrom;
  q.to = kTo;
  q.soft = {3};
  EXPECT_FALSE(find(mcr::Strategy::Exact).found);
  classes = {0, 0};
  const auto r = find(mcr::Strategy::Exact);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.move.grasp, 0);
  EXPECT_EQ(r.move.placeGrasp, 1);
  EXPECT_EQ(r.labels, (std::vector<PoseId>{3}));
  EXPECT_EQ(verticesOf(graph, r.move.transfer),
            (std::vector<VertexId>{f.vertex, f.preGrasp, t.preGrasp, t.vertex}));
  classes = {0, 1};  // two classes: no regrasp
  EXPECT_FALSE(find(mcr::Strategy::Greedy).found);
  classes = {0};  // grasp 1 has no class
  EXPECT_THROW(find(mcr::Strategy::Greedy), Error);
}
