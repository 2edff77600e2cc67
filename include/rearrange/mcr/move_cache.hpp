#pragma once
/// @file
/// MoveCache: the answers of move queries asked before, so a repeated query costs a hash lookup
/// instead of a search.
///
/// An answer of mcr::findMove() is a function of the query and of the graph with its labels: the
/// hard and soft poses act as sets (their order and repetitions change nothing), and the labels
/// of an edge are the same whenever they are computed. The plan improvement asks the same
/// queries over and over: its local rewrites re-check every move of the plan after each change,
/// and buffer allocation re-plans the same objects in the same arrangements. On a confined
/// 16-object shelf solve, 60 % of 200 000 queries repeated an earlier one and took 35 % of the
/// run (benchmarks/RESULTS.md). A space keeps one MoveCache, answers through answer(), and
/// clears it when its graph changes (a pose added). Answers the termination condition cut short
/// are not kept: they say nothing about the query. The memory is bounded (least recently used
/// answers go first).

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <list>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rearrange/core/fnv_hash.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/mcr/move_search.hpp"

namespace rearrange::mcr {

/// @brief Answers of earlier move queries, least recently used dropped beyond a byte budget.
/// Not thread-safe: one per space, as the space's LayeredSearch.
class MoveCache {
 public:
  /// The default budget: about 60 000 answers of the SDA10F's moves.
  static constexpr std::size_t kDefaultBytes = std::size_t{128} << 20;

  explicit MoveCache(std::size_t maxBytes = kDefaultBytes) : maxBytes_(maxBytes) {}

  /// The answer to `query`: the one kept for it, else `search()`'s (a MoveResult), kept unless
  /// the search was stopped. A kept answer comes with counters of one query and no work.
  template <class Search>
  MoveResult answer(const MoveQuery& query, Search&& search) {
    Key key = keyOf(query);
    if (const auto found = index_.find(key); found != index_.end()) {
      entries_.splice(entries_.begin(), entries_, found->second);  // most recently used
      ++hits_;
      MoveResult out = found->second->result;
      out.counters = SearchCounters{};
      out.counters.queries = 1;
      return out;
    }
    MoveResult out = search();
    if (!out.stopped && maxBytes_ > 0) keep(std::move(key), out);
    return out;
  }

  /// Forgets every answer (the graph they were found on changed).
  void clear() {
    index_.clear();
    entries_.clear();
    bytes_ = 0;
  }

  /// Queries answered from the cache since it was made.
  std::uint64_t hits() const { return hits_; }
  /// Answers kept now.
  std::size_t size() const { return entries_.size(); }

 private:
  /// The query's canonical form: object, from, to, strategy, the sorted distinct hard poses,
  /// then (but for Feasible, which ignores them) the sorted distinct soft poses.
  using Key = std::vector<std::int32_t>;
  struct KeyHash {
    std::size_t operator()(const Key& key) const {
      Fnv1a h;
      for (std::int32_t v : key) h.word(static_cast<std::uint32_t>(v));
      return static_cast<std::size_t>(h.value());
    }
  };
  struct Entry {
    Key key;
    MoveResult result;
    std::size_t bytes;
  };

  static Key keyOf(const MoveQuery& query) {
    Key key{query.object, query.from, query.to, static_cast<std::int32_t>(query.strategy)};
    const auto appendSet = [&key](std::vector<PoseId> poses) {
      std::sort(poses.begin(), poses.end());
      poses.erase(std::unique(poses.begin(), poses.end()), poses.end());
      key.push_back(static_cast<std::int32_t>(poses.size()));
      key.insert(key.end(), poses.begin(), poses.end());
    };
    appendSet(query.hard);
    if (query.strategy != Strategy::Feasible) appendSet(query.soft);
    return key;
  }

  static std::size_t bytesOf(const Key& key, const MoveResult& result) {
    std::size_t bytes = sizeof(Entry) + 2 * key.size() * sizeof(std::int32_t) + 64;
    bytes += result.labels.size() * sizeof(PoseId);
    for (const JointPath* path :
         {&result.move.transitIn, &result.move.transfer, &result.move.transitOut})
      for (const Eigen::VectorXd& q : *path)
        bytes += sizeof(Eigen::VectorXd) + static_cast<std::size_t>(q.size()) * sizeof(double);
    return bytes;
  }

  void keep(Key key, const MoveResult& result) {
    const std::size_t bytes = bytesOf(key, result);
    if (bytes > maxBytes_) return;
    while (bytes_ + bytes > maxBytes_) {
      bytes_ -= entries_.back().bytes;
      index_.erase(entries_.back().key);
      entries_.pop_back();
    }
    entries_.push_front(Entry{key, result, bytes});
    index_.emplace(std::move(key), entries_.begin());
    bytes_ += bytes;
  }

  std::size_t maxBytes_;
  std::size_t bytes_ = 0;
  std::uint64_t hits_ = 0;
  std::list<Entry> entries_;  ///< most recently used first
  std::unordered_map<Key, std::list<Entry>::iterator, KeyHash> index_;
};

}  // namespace rearrange::mcr
