#pragma once
/// @file
/// An arrangement: one PoseId per object. Equality is equality of the id vectors.

#include <cstddef>
#include <functional>
#include <initializer_list>
#include <vector>

#include "rearrange/core/fnv_hash.hpp"
#include "rearrange/core/ids.hpp"

namespace rearrange {

/// @brief One PoseId per object: a placement of every object. Equal iff the id vectors are equal;
/// hashable.
class Arrangement {
 public:
  Arrangement() = default;
  explicit Arrangement(std::vector<PoseId> poses) : poses_(std::move(poses)) {}
  Arrangement(std::initializer_list<PoseId> poses) : poses_(poses) {}

  std::size_t size() const { return poses_.size(); }
  PoseId operator[](ObjectId o) const { return poses_[static_cast<std::size_t>(o)]; }
  PoseId& operator[](ObjectId o) { return poses_[static_cast<std::size_t>(o)]; }
  const std::vector<PoseId>& poses() const { return poses_; }

  /// Objects whose pose differs between this and `other` (same size required).
  std::vector<ObjectId> differingObjects(const Arrangement& other) const {
    std::vector<ObjectId> out;
    for (std::size_t i = 0; i < poses_.size(); ++i)
      if (poses_[i] != other.poses_[i]) out.push_back(static_cast<ObjectId>(i));
    return out;
  }

  friend bool operator==(const Arrangement& a, const Arrangement& b) { return a.poses_ == b.poses_; }
  friend bool operator!=(const Arrangement& a, const Arrangement& b) { return !(a == b); }

 private:
  std::vector<PoseId> poses_;
};

/// Hash for unordered containers of arrangements.
struct ArrangementHash {
  std::size_t operator()(const Arrangement& a) const {
    Fnv1a h;
    for (PoseId p : a.poses()) h.word(static_cast<std::size_t>(p));
    return static_cast<std::size_t>(h.value());
  }
};

}  // namespace rearrange
