#pragma once
/// @file
/// NearestNeighbors: exact nearest-neighbour search over arrangements by linear scan.
/// Each query evaluates the distance to every stored arrangement (O(n k) pose distances for n
/// arrangements of k objects), which is small beside one primitive call. Ties go to the
/// arrangement added first, so results are deterministic.

#include <algorithm>
#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/error.hpp"

namespace rearrange {

/// @brief Linear-scan k-nearest-neighbour queries over arrangements under a given distance.
class NearestNeighbors {
 public:
  using Distance = std::function<double(const Arrangement&, const Arrangement&)>;

  explicit NearestNeighbors(Distance distance) : distance_(std::move(distance)) {}

  /// Stores `arrangement` under the caller's `id`.
  void add(std::size_t id, const Arrangement& arrangement) {
    ids_.push_back(id);
    arrangements_.push_back(arrangement);
  }

  std::size_t size() const { return ids_.size(); }
  void clear() {
    ids_.clear();
    arrangements_.clear();
  }

  /// The id of the stored arrangement nearest to `query` (the first added among equals).
  /// @throws Error (InvalidArgument) if nothing is stored.
  std::size_t nearest(const Arrangement& query) const {
    requireNonEmpty();
    std::size_t best = 0;
    double bestDistance = distance_(query, arrangements_[0]);
    for (std::size_t i = 1; i < arrangements_.size(); ++i) {
      const double d = distance_(query, arrangements_[i]);
      if (d < bestDistance) {
        bestDistance = d;
        best = i;
      }
    }
    return ids_[best];
  }

  /// The ids of the min(k, size()) stored arrangements nearest to `query`, nearest first (the
  /// first added among equals).
  std::vector<std::size_t> nearestK(const Arrangement& query, std::size_t k) const {
    std::vector<std::pair<double, std::size_t>> scored;
    scored.reserve(arrangements_.size());
    for (std::size_t i = 0; i < arrangements_.size(); ++i)
      scored.emplace_back(distance_(query, arrangements_[i]), i);
    k = std::min(k, scored.size());
    std::partial_sort(scored.begin(), scored.begin() + k, scored.end());
    std::vector<std::size_t> out;
    out.reserve(k);
    for (std::size_t i = 0; i < k; ++i) out.push_back(ids_[scored[i].second]);
    return out;
  }

 private:
  void requireNonEmpty() const {
    if (ids_.empty())
      throw Error(ErrorKind::InvalidArgument, "NearestNeighbors", "no arrangement stored");
  }

  Distance distance_;
  std::vector<std::size_t> ids_;
  std::vector<Arrangement> arrangements_;
};

}  // namespace rearrange
