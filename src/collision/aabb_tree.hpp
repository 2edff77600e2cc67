#pragma once
/// @file
/// Internal to src/collision: a static bounding-volume hierarchy over a fixed list of AABBs, for
/// the broad phase against static obstacles and placement sets. Built once, queried without
/// allocation.

#include <algorithm>
#include <vector>

#include "rearrange/geometry/shape.hpp"

namespace rearrange::collision {

class AabbTree {
 public:
  AabbTree() = default;
  explicit AabbTree(const std::vector<geometry::Aabb>& boxes) : boxes_(boxes) {
    order_.resize(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) order_[i] = static_cast<int>(i);
    if (!boxes.empty()) build(0, static_cast<int>(boxes.size()));
  }

  /// Calls visit(i) for every box i overlapping `box`; stops early when visit returns true.
  /// Returns whether it stopped early.
  template <typename Visit>
  bool query(const geometry::Aabb& box, Visit&& visit) const {
    if (nodes_.empty()) return false;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (!node.box.overlaps(box)) continue;
      if (node.left < 0) {
        for (int k = node.begin; k < node.end; ++k)
          if (boxes_[order_[k]].overlaps(box) && visit(order_[k])) return true;
      } else {
        stack[top++] = node.left;
        stack[top++] = node.right;
      }
    }
    return false;
  }

 private:
  struct Node {
    geometry::Aabb box;
    int left = -1, right = -1;  ///< children; -1 for a leaf
    int begin = 0, end = 0;     ///< a leaf's range in order_
  };
  static constexpr int kLeafSize = 4;

  /// Builds the node for order_[begin, end) by a median split along the widest axis of the
  /// centres; returns its index. Depth stays below log2(n) + 1, well inside the query stack.
  int build(int begin, int end) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    geometry::Aabb box, centres;
    for (int k = begin; k < end; ++k) {
      box.extend(boxes_[order_[k]]);
      centres.extend(0.5 * (boxes_[order_[k]].min + boxes_[order_[k]].max));
    }
    nodes_[index].box = box;
    if (end - begin <= kLeafSize) {
      nodes_[index].begin = begin;
      nodes_[index].end = end;
      return index;
    }
    int axis = 0;
    (centres.max - centres.min).maxCoeff(&axis);
    const int mid = (begin + end) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](int a, int b) {
                       return boxes_[a].min[axis] + boxes_[a].max[axis] <
                              boxes_[b].min[axis] + boxes_[b].max[axis];
                     });
    const int left = build(begin, mid);
    const int right = build(mid, end);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
  }

  std::vector<geometry::Aabb> boxes_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace rearrange::collision
