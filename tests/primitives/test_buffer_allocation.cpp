#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <optional>
#include <tuple>
#include <utility>

#include "rearrange/core/rng.hpp"
#include "rearrange/primitives/buffer_allocation.hpp"
#include "rearrange/space/planar_scenes.hpp"

using namespace rearrange;

namespace {

// (goal labels broken, objects buffered, most in buffers at once) of placing `objects` in
// `order` under the model of bufferOrder(), written as a plain simulation, independent of the
// search.
using Cost = std::tuple<std::size_t, std::size_t, std::size_t>;
Cost simulate(const std::vector<ObjectId>& order, const std::vector<PathLabels>& paths,
              const Arrangement& start, const Arrangement& goal) {
  const std::size_t n = order.size();
  const auto on = [](const std::vector<PoseId>& set, PoseId p) {
    return std::find(set.begin(), set.end(), p) != set.end();
  };
  std::vector<bool> placed(n, false), left(n, false);
  std::size_t buffered = 0, risk = 0, most = 0;
  for (ObjectId o : order) {
    // The objects on o's path, and those on the reach of each that must leave, recursively.
    std::vector<ObjectId> stack;
    for (ObjectId p = 0; p < static_cast<ObjectId>(n); ++p)
      if (p != o && on(paths[o].move, start[p])) stack.push_back(p);
    while (!stack.empty()) {
      const ObjectId p = stack.back();
      stack.pop_back();
      if (left[p] || placed[p]) continue;
      left[p] = true;
      ++buffered;
      for (ObjectId q = 0; q < static_cast<ObjectId>(n); ++q)
        if (q != p && on(paths[p].reach, start[q])) stack.push_back(q);
    }
    for (ObjectId p = 0; p < static_cast<ObjectId>(n); ++p)
      risk += p != o && placed[p] &&
              (left[o] ? on(paths[o].retreat, goal[p])
                       : on(paths[o].move, goal[p]) && goal[p] != start[o]);
    std::size_t held = 0;
    for (ObjectId p = 0; p < static_cast<ObjectId>(n); ++p) held += left[p] && !placed[p];
    most = std::max(most, held);
    left[o] = placed[o] = true;
  }
  return Cost(risk, buffered, most);
}

// Random labels over the start and goal poses of n objects (start i = i, goal i = 100 + i):
// reaches among the start poses of the move's labels, retreats among its goal poses.
std::vector<PathLabels> randomLabels(std::size_t n, Rng& rng) {
  std::vector<PathLabels> paths(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      if (rng.uniform01() < 0.35) {
        paths[i].move.push_back(static_cast<PoseId>(j));
        if (rng.uniform01() < 0.4) paths[i].reach.push_back(static_cast<PoseId>(j));
      }
      if (rng.uniform01() < 0.2) {
        paths[i].move.push_back(static_cast<PoseId>(100 + j));
        if (rng.uniform01() < 0.5) paths[i].retreat.push_back(static_cast<PoseId>(100 + j));
      }
      std::sort(paths[i].move.begin(), paths[i].move.end());
    }
  return paths;
}

Plan planOf(const ExtendResult& r) {
  Plan p;
  p.append(r.moves);
  return p;
}

}  // namespace

// The search finds what trying every order finds: the least risk, then the fewest buffered
// objects (then the fewest at once), or the fewest at once (then the fewest buffered).
TEST(BufferOrder, MatchesEveryOrderTriedOnRandomConstraints) {
  Rng rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 2 + rng.index(5);
    std::vector<ObjectId> objects(n);
    std::iota(objects.begin(), objects.end(), 0);
    std::vector<PoseId> s(n), g(n);
    for (std::size_t i = 0; i < n; ++i) {
      s[i] = static_cast<PoseId>(i);
      g[i] = static_cast<PoseId>(100 + i);
    }
    const Arrangement start(s), goal(g);
    const std::vector<PathLabels> paths = randomLabels(n, rng);
    const auto atOnceFirst = [](const Cost& c) {
      return Cost(std::get<0>(c), std::get<2>(c), std::get<1>(c));
    };
    Cost bestMoves{n * n, n, n}, bestAtOnce{n * n, n, n};
    std::vector<ObjectId> order = objects;
    do {
      const Cost cost = simulate(order, paths, start, goal);
      bestMoves = std::min(bestMoves, cost);
      bestAtOnce = std::min(bestAtOnce, atOnceFirst(cost));
    } while (std::next_permutation(order.begin(), order.end()));

    for (BufferObjective objective : {BufferObjective::FewestMoves, BufferObjective::FewestAtOnce}) {
      const BufferOrder found = bufferOrder(objects, paths, start, goal, objective);
      EXPECT_TRUE(found.exact);
      ASSERT_EQ(found.order.size(), n);
      const Cost cost = simulate(found.order, paths, start, goal);
      EXPECT_EQ(std::get<0>(cost), found.risk) << "trial " << trial;
      EXPECT_EQ(std::get<1>(cost), found.buffered.size()) << "trial " << trial;
      EXPECT_EQ(std::get<2>(cost), found.mostAtOnce) << "trial " << trial;
      if (objective == BufferObjective::FewestMoves) {
        EXPECT_EQ(cost, bestMoves) << "trial " << trial;
      } else {
        EXPECT_EQ(atOnceFirst(cost), bestAtOnce) << "trial " << trial;
      }
    }
  }
}

// Two objects whose paths cross each other's start: one of them waits in a buffer.
TEST(BufferOrder, ASwapBuffersOneObject) {
  const Arrangement start({1, 2}), goal({11, 12});
  const BufferOrder order = bufferOrder({0, 1}, {{{2}, {}, {}}, {{1}, {}, {}}}, start, goal);
  EXPECT_EQ(order.risk, 0u);
  EXPECT_EQ(order.order.size(), 2u);
  EXPECT_EQ(order.buffered.size(), 1u);
  EXPECT_EQ(order.mostAtOnce, 1u);
  // The one placed first had the other moved out of its way.
  EXPECT_NE(order.buffered.front(), order.order.front());
}

// Each path crosses the other's goal: every order breaks one goal label.
TEST(BufferOrder, AGoalCycleBreaksOneGoalLabel) {
  const Arrangement start({1, 2}), goal({11, 12});
  const BufferOrder order = bufferOrder({0, 1}, {{{12}, {}, {12}}, {{11}, {}, {11}}}, start, goal);
  EXPECT_EQ(order.order.size(), 2u);
  EXPECT_EQ(order.risk, 1u);
  EXPECT_TRUE(order.buffered.empty());
}

// The deep object of a corridor cannot leave before the one at the mouth: swapping them sends
// both to buffers (four moves), not one (the three-move order breaks the mouth object's path).
TEST(BufferOrder, TheReachOfADeepObjectSendsBothToBuffers) {
  // Object 0 deep at pose 0 to pose 1, object 1 at the mouth (pose 1) to pose 0: the way to 0
  // passes 1, the way back from pose 0 passes pose 1.
  const Arrangement start({0, 1}), goal({1, 0});
  const BufferOrder order =
      bufferOrder({0, 1}, {{{0, 1}, {1}, {}}, {{0, 1}, {}, {1}}}, start, goal);
  EXPECT_EQ(order.risk, 0u);
  EXPECT_EQ(order.buffered, std::vector<ObjectId>({0, 1}));
  EXPECT_EQ(order.order, std::vector<ObjectId>({1, 0}));
}

// A component beyond the exact size is ordered greedily and said to be so; constraints
// between components hold without buffers.
TEST(BufferOrder, ChainsNeedNoBufferAndLargeComponentsAreGreedy) {
  // 0's path crosses 1's start, 1's crosses 2's: 2, 1, 0 with no buffer.
  const Arrangement start({1, 2, 3}), goal({11, 12, 13});
  const BufferOrder chain = bufferOrder({0, 1, 2}, {{{2}, {}, {}}, {{3}, {}, {}}, {}}, start, goal);
  EXPECT_EQ(chain.risk, 0u);
  EXPECT_EQ(chain.order, std::vector<ObjectId>({2, 1, 0}));
  EXPECT_TRUE(chain.buffered.empty());
  // A cycle of 3 ordered with an exact limit of 2.
  const BufferOrder cycle =
      bufferOrder({0, 1, 2}, {{{2}, {}, {}}, {{3}, {}, {}}, {{1}, {}, {}}}, start, goal,
                  BufferObjective::FewestMoves, 2);
  EXPECT_FALSE(cycle.exact);
  EXPECT_EQ(cycle.risk, 0u);
  EXPECT_EQ(cycle.buffered.size(), 1u);
}

// The corridor cycle needs every object out of the corridor once: 2k moves, the optimum.
TEST(BufferAllocation, SolvesTheCorridorCycleWithTheFewestMoves) {
  for (int k : {2, 3, 4}) {
    const PlanarProblem p = planarCorridorCycle(k);
    PlanarSpace space(p.scene);
    BufferAllocation primitive(space);
    const ExtendResult r =
        primitive.extend(p.instance.start, p.instance.goal, false, Termination::never());
    ASSERT_TRUE(r.complete) << "k=" << k;
    EXPECT_EQ(r.moves.size(), static_cast<std::size_t>(2 * k)) << "k=" << k;
    EXPECT_EQ(space.checkPlan(p.instance, planOf(r)), std::nullopt) << "k=" << k;
  }
}

// Open fields: every object once when the paths allow an order; cluttered fields: whatever
// it returns, complete or partial, is executable from the start.
TEST(BufferAllocation, ReturnsExecutableMovesOnOpenAndClutteredFields) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const PlanarProblem& p : {planarOpenField(6, seed), planarClutteredField(6, seed)}) {
      PlanarSpace space(p.scene);
      BufferAllocation primitive(space);
      const ExtendResult partial =
          primitive.extend(p.instance.start, p.instance.goal, true, Termination::never());
      Instance part{p.instance.objectTypes, p.instance.start, partial.reached};
      EXPECT_EQ(space.checkPlan(part, planOf(partial)), std::nullopt) << "seed " << seed;
      EXPECT_EQ(partial.complete, partial.reached == p.instance.goal);
      const ExtendResult complete =
          primitive.extend(p.instance.start, p.instance.goal, false, Termination::never());
      EXPECT_EQ(complete.complete, partial.complete) << "seed " << seed;
      if (!complete.complete) {
        EXPECT_TRUE(complete.moves.empty());
        continue;
      }
      EXPECT_EQ(space.checkPlan(p.instance, planOf(complete)), std::nullopt) << "seed " << seed;
      EXPECT_GE(complete.moves.size(), p.instance.start.differingObjects(p.instance.goal).size());
    }
  }
}

// A termination that says stop at once: nothing moves and the result says why.
TEST(BufferAllocation, StopsWhenTold) {
  const PlanarProblem p = planarCorridorCycle(3);
  PlanarSpace space(p.scene);
  BufferAllocation primitive(space);
  const ExtendResult r =
      primitive.extend(p.instance.start, p.instance.goal, true, Termination::afterWork(0));
  EXPECT_TRUE(r.stopped);
  EXPECT_TRUE(r.moves.empty());
  EXPECT_EQ(r.reached, p.instance.start);
}

// The corridor cycle of 3 needs 6 moves. A budget of 6 changes nothing; below it the call gives
// up, not stopped by the termination, having asked fewer queries; below the 3 objects to move it
// asks none.
TEST(BufferAllocation, GivesUpOnceItsMoveBudgetCannotBeKept) {
  const PlanarProblem p = planarCorridorCycle(3);
  const auto run = [&](std::size_t budget) {
    PlanarSpace space(p.scene);
    BufferAllocation primitive(space);
    return primitive.extendWithin(p.instance.start, p.instance.goal, true, Termination::never(),
                                  budget);
  };
  const ExtendResult unbounded = run(kAnyMoveCount);
  ASSERT_TRUE(unbounded.complete);
  ASSERT_EQ(unbounded.moves.size(), 6u);
  const ExtendResult enough = run(6);
  EXPECT_TRUE(enough.complete);
  EXPECT_EQ(enough.moves.size(), 6u);
  EXPECT_EQ(enough.counters.queries, unbounded.counters.queries);
  const ExtendResult short1 = run(5);
  EXPECT_FALSE(short1.complete);
  EXPECT_FALSE(short1.stopped);
  EXPECT_LE(short1.moves.size(), 5u);
  EXPECT_LT(short1.counters.queries, unbounded.counters.queries);
  const ExtendResult none = run(2);
  EXPECT_FALSE(none.complete);
  EXPECT_TRUE(none.moves.empty());
  EXPECT_EQ(none.counters.queries, 0u);
}
