#pragma once
// Random small labeled graphs and brute-force references for the search tests.

#include <algorithm>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include "rearrange/core/rng.hpp"
#include "rearrange/roadmap/label_source.hpp"
#include "rearrange/roadmap/labeled_graph.hpp"

namespace rearrange::testing {

/// Labels stored in a table, (mode, edge) -> sorted poses; unknown entries are empty.
class TableLabelSource : public roadmap::LabelSource {
 public:
  roadmap::EdgeLabels labels(EdgeId edge, const roadmap::LabelMode& mode,
                             const Termination&) override {
    const auto it = table_.find(key(edge, mode));
    if (it == table_.end()) return {};
    return roadmap::EdgeLabels{blocked_.count(key(edge, mode)) > 0,
                               roadmap::Span<PoseId>(it->second.data(), it->second.size())};
  }
  std::uint64_t labelsComputed() const override { return 0; }

  void set(EdgeId edge, const roadmap::LabelMode& mode, std::vector<PoseId> poses) {
    std::sort(poses.begin(), poses.end());
    table_[key(edge, mode)] = std::move(poses);
  }
  void block(EdgeId edge, const roadmap::LabelMode& mode) {
    blocked_.insert(key(edge, mode));
    table_[key(edge, mode)].clear();
  }
  /// The labels as a set; `blocked` tells whether the motion is blocked.
  std::set<PoseId> get(EdgeId edge, const roadmap::LabelMode& mode, bool& blocked) const {
    blocked = blocked_.count(key(edge, mode)) > 0;
    const auto it = table_.find(key(edge, mode));
    if (it == table_.end()) return {};
    return std::set<PoseId>(it->second.begin(), it->second.end());
  }

 private:
  using Key = std::tuple<EdgeId, int, TypeId, GraspId>;
  static Key key(EdgeId e, const roadmap::LabelMode& m) {
    return Key{e, static_cast<int>(m.kind), m.heldType, m.grasp};
  }
  std::map<Key, std::vector<PoseId>> table_;
  std::set<Key> blocked_;
};

/// Random labels (each of `poses` with probability p) for `edge` in `mode`.
inline void randomLabels(TableLabelSource& source, EdgeId edge, const roadmap::LabelMode& mode,
                         int poses, double p, Rng& rng) {
  std::vector<PoseId> labels;
  for (PoseId q = 0; q < poses; ++q)
    if (rng.bernoulli(p)) labels.push_back(q);
  source.set(edge, mode, std::move(labels));
}

/// n roadmap vertices at random points of the unit square, each pair joined with probability p.
inline void randomRoadmap(roadmap::LabeledGraph& graph, int n, double p, Rng& rng) {
  for (int i = 0; i < n; ++i) graph.addVertex(Eigen::Vector2d(rng.uniform01(), rng.uniform01()));
  for (VertexId a = 0; a < n; ++a)
    for (VertexId b = a + 1; b < n; ++b)
      if (rng.bernoulli(p)) graph.addEdge(a, b);
}

/// A path's labels and length.
struct PathCost {
  std::set<PoseId> labels;
  double length = 0.0;
};

/// Every simple path from s to t whose inner vertices are not grasp vertices and whose edges in
/// `mode` are not blocked and hit no pose of `hard`; each with its labels ∩ soft and length.
inline std::vector<PathCost> simplePaths(const roadmap::LabeledGraph& graph,
                                         const TableLabelSource& source, VertexId s, VertexId t,
                                         const roadmap::LabelMode& mode,
                                         const std::set<PoseId>& hard,
                                         const std::set<PoseId>& soft) {
  std::vector<PathCost> out;
  std::vector<bool> onPath(graph.vertexCount(), false);
  PathCost current;
  std::vector<std::set<PoseId>> labelStack;
  auto dfs = [&](auto&& self, VertexId v) -> void {
    if (v == t) {
      out.push_back(current);
      return;
    }
    if (v != s && graph.kind(v) == roadmap::VertexKind::Grasp) return;
    onPath[v] = true;
    for (const roadmap::Neighbor& n : graph.neighbors(v)) {
      if (onPath[n.vertex]) continue;
      bool blocked = false;
      const std::set<PoseId> labels = source.get(n.edge, mode, blocked);
      if (blocked) continue;
      bool forbidden = false;
      for (PoseId p : labels) forbidden |= hard.count(p) > 0;
      if (forbidden) continue;
      const PathCost saved = current;
      for (PoseId p : labels)
        if (soft.count(p)) current.labels.insert(p);
      current.length += graph.edgeCost(n.edge);
      self(self, n.vertex);
      current = saved;
    }
    onPath[v] = false;
  };
  dfs(dfs, s);
  return out;
}

/// Lexicographic (|labels|, length) comparison with a tolerance on length: -1, 0 or 1.
inline int compareCost(std::size_t countA, double lengthA, std::size_t countB, double lengthB) {
  if (countA != countB) return countA < countB ? -1 : 1;
  if (std::abs(lengthA - lengthB) <= 1e-9) return 0;
  return lengthA < lengthB ? -1 : 1;
}

}  // namespace rearrange::testing
