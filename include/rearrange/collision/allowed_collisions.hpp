#pragma once
/// @file
/// The allowed-collision matrix: pairs of robot links whose contact is never reported (adjacent
/// links that overlap at their joint by design, and pairs that cannot collide within the joint
/// limits). Link names are unordered pairs. Computing one from random samples lives in
/// collision/collision_checker.hpp (computeAllowedCollisions, in allowed_collisions.cpp).

#include <set>
#include <string>
#include <utility>
#include <vector>

namespace rearrange::collision {

/// @brief The allowed-collision matrix: unordered pairs of robot links whose contact is never
/// reported.
class AllowedCollisions {
 public:
  using Pair = std::pair<std::string, std::string>;

  AllowedCollisions() = default;
  explicit AllowedCollisions(const std::vector<Pair>& pairs) {
    for (const Pair& p : pairs) allow(p.first, p.second);
  }

  /// Allows contact between links a and b (in either order).
  void allow(const std::string& a, const std::string& b) { pairs_.insert(ordered(a, b)); }
  /// Adds every pair of `other`.
  void merge(const AllowedCollisions& other) {
    pairs_.insert(other.pairs_.begin(), other.pairs_.end());
  }
  bool allowed(const std::string& a, const std::string& b) const {
    return pairs_.count(ordered(a, b)) > 0;
  }
  std::size_t size() const { return pairs_.size(); }
  /// The pairs, each with its names in lexicographic order, sorted.
  std::vector<Pair> pairs() const { return {pairs_.begin(), pairs_.end()}; }

 private:
  static Pair ordered(const std::string& a, const std::string& b) {
    return a < b ? Pair(a, b) : Pair(b, a);
  }
  std::set<Pair> pairs_;
};

}  // namespace rearrange::collision
