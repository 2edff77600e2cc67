// MoveCache: repeated queries answered from the cache as sets of poses, stopped answers not kept,
// the byte budget, and clear().

#include <gtest/gtest.h>

#include "rearrange/mcr/move_cache.hpp"

using namespace rearrange;
using rearrange::mcr::MoveCache;
using rearrange::mcr::MoveQuery;
using rearrange::mcr::MoveResult;

namespace {

/// A search that records its calls and answers with a move whose transit-in has `waypoints`
/// configurations of 7 joints.
struct CountingSearch {
  int calls = 0;
  bool stop = false;
  int waypoints = 3;
  MoveResult operator()() {
    ++calls;
    MoveResult r;
    r.found = !stop;
    r.stopped = stop;
    r.labels = {4, 9};
    r.length = 1.5 + calls;
    r.counters.queries = 1;
    r.counters.nodesExpanded = 100;
    r.move.object = 0;
    for (int i = 0; i < waypoints; ++i) r.move.transitIn.push_back(Eigen::VectorXd::Constant(7, i));
    return r;
  }
};

MoveQuery query(std::vector<PoseId> hard, std::vector<PoseId> soft, mcr::Strategy strategy) {
  MoveQuery q{0, 1, 2, std::move(hard), std::move(soft)};
  q.strategy = strategy;
  return q;
}

}  // namespace

TEST(MoveCache, ARepeatedQueryIsAnsweredWithoutASearchWhateverTheOrderOfItsPoses) {
  MoveCache cache;
  CountingSearch search;
  const MoveResult first =
      cache.answer(query({5, 3}, {7, 4, 9}, mcr::Strategy::Greedy), [&] { return search(); });
  const MoveResult again =
      cache.answer(query({3, 5, 3}, {9, 7, 4, 4}, mcr::Strategy::Greedy), [&] { return search(); });
  EXPECT_EQ(search.calls, 1);
  EXPECT_EQ(cache.hits(), 1u);
  EXPECT_EQ(again.length, first.length);
  EXPECT_EQ(again.labels, first.labels);
  EXPECT_EQ(again.move.transitIn, first.move.transitIn);
  EXPECT_EQ(again.counters.queries, 1u);
  EXPECT_EQ(again.counters.nodesExpanded, 0u) << "a kept answer costs no search";
}

TEST(MoveCache, QueriesThatDifferInAnythingTheSearchReadsAreSearchedApart) {
  MoveCache cache;
  CountingSearch search;
  auto ask = [&](const MoveQuery& q) { cache.answer(q, [&] { return search(); }); };
  ask(query({3}, {4}, mcr::Strategy::Greedy));
  ask(query({3}, {4}, mcr::Strategy::Exact));       // another strategy
  ask(query({3}, {4, 6}, mcr::Strategy::Exact));    // another soft set
  ask(query({3, 6}, {4}, mcr::Strategy::Exact));    // another hard set
  ask(query({3, 6}, {}, mcr::Strategy::Exact));     // hard {3, 6}, soft {} is not hard {3}, soft {6}
  MoveQuery other = query({3}, {4}, mcr::Strategy::Greedy);
  other.to = 8;
  ask(other);
  EXPECT_EQ(search.calls, 6);
  // A feasible query ignores its soft poses, and so does its key.
  ask(query({3}, {}, mcr::Strategy::Feasible));
  ask(query({3}, {1, 2}, mcr::Strategy::Feasible));
  EXPECT_EQ(search.calls, 7);
}

TEST(MoveCache, AnAnswerCutShortByTheTerminationIsNotKept) {
  MoveCache cache;
  CountingSearch search;
  search.stop = true;
  cache.answer(query({3}, {}, mcr::Strategy::Feasible), [&] { return search(); });
  search.stop = false;
  const MoveResult r = cache.answer(query({3}, {}, mcr::Strategy::Feasible), [&] { return search(); });
  EXPECT_EQ(search.calls, 2);
  EXPECT_TRUE(r.found);
  EXPECT_EQ(cache.size(), 1u);
}

TEST(MoveCache, TheLeastRecentlyUsedAnswerGoesBeyondTheBudget) {
  CountingSearch search;
  // A budget of two or three answers (8 waypoints of 7 joints: 600-1000 bytes each).
  MoveCache cache(2 * 1024);
  search.waypoints = 8;
  auto ask = [&](PoseId hard) {
    cache.answer(query({hard}, {}, mcr::Strategy::Feasible), [&] { return search(); });
  };
  ask(10);
  ask(11);
  ask(10);  // 10 is now the most recently used
  ask(12);
  ask(13);
  const int calls = search.calls;
  ask(13);
  EXPECT_EQ(search.calls, calls) << "the newest answer is kept";
  ask(11);
  EXPECT_EQ(search.calls, calls + 1) << "the oldest answer was dropped";
  EXPECT_LE(cache.size(), 3u);
  // An answer larger than the whole budget is never kept.
  MoveCache none(0);
  none.answer(query({1}, {}, mcr::Strategy::Feasible), [&] { return search(); });
  EXPECT_EQ(none.size(), 0u);
}

TEST(MoveCache, ClearForgetsEveryAnswer) {
  MoveCache cache;
  CountingSearch search;
  cache.answer(query({3}, {}, mcr::Strategy::Feasible), [&] { return search(); });
  cache.clear();
  EXPECT_EQ(cache.size(), 0u);
  cache.answer(query({3}, {}, mcr::Strategy::Feasible), [&] { return search(); });
  EXPECT_EQ(search.calls, 2);
}
