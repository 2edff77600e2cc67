#pragma once
/// @file
/// ArrangementGraph: the graph the task planners build in the space of arrangements. Nodes are
/// distinct arrangements (an arrangement equal to a node is that node); an edge holds the moves
/// that take its first node to its second, and is traversed backwards with the moves reversed
/// (Move::reversed(), valid whenever the moves are). Connectivity is kept with union-find; the
/// plan between two nodes is the path with the fewest moves (Dijkstra, ties by node id).

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/plan.hpp"

namespace rearrange {

/// @brief A graph of arrangements (each stored once) joined by the moves between them, with a parent
/// per node: the trees of BiRRT and the roadmap of ArrangementPRM.
class ArrangementGraph {
 public:
  using NodeId = std::size_t;

  /// The node of `arrangement`, added if new; `second` is true iff it was added.
  std::pair<NodeId, bool> insert(const Arrangement& arrangement) {
    const auto [it, added] = index_.emplace(arrangement, nodes_.size());
    if (added) {
      nodes_.push_back(arrangement);
      adjacent_.emplace_back();
      parent_.push_back(it->second);
    }
    return {it->second, added};
  }

  /// The node equal to `arrangement`, if any.
  std::optional<NodeId> find(const Arrangement& arrangement) const {
    const auto it = index_.find(arrangement);
    if (it == index_.end()) return std::nullopt;
    return it->second;
  }

  const Arrangement& arrangement(NodeId node) const { return nodes_.at(node); }
  std::size_t size() const { return nodes_.size(); }
  std::size_t edgeCount() const { return edges_.size(); }

  /// Adds an edge whose `moves` take node `from` to node `to` (ignored if from == to).
  /// @throws std::out_of_range if either is not a node.
  void addEdge(NodeId from, NodeId to, std::vector<Move> moves) {
    if (from == to) return;
    adjacent_.at(from).push_back(edges_.size());
    adjacent_.at(to).push_back(edges_.size());
    edges_.push_back(Edge{from, to, std::move(moves)});
    parent_[root(from)] = root(to);
  }

  /// True iff a path of edges joins a and b.
  bool connected(NodeId a, NodeId b) { return root(a) == root(b); }

  /// The moves along the path from `from` to `to` with the fewest moves.
  /// @throws std::logic_error if the nodes are not connected.
  std::vector<Move> shortestMoves(NodeId from, NodeId to) const {
    constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
    std::vector<std::size_t> dist(nodes_.size(), kNone), via(nodes_.size(), kNone);
    using Item = std::pair<std::size_t, NodeId>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    dist[from] = 0;
    open.emplace(0, from);
    while (!open.empty()) {
      const auto [d, u] = open.top();
      open.pop();
      if (d != dist[u]) continue;
      if (u == to) break;
      for (std::size_t e : adjacent_[u]) {
        const NodeId v = edges_[e].from == u ? edges_[e].to : edges_[e].from;
        const std::size_t nd = d + edges_[e].moves.size();
        if (nd < dist[v]) {
          dist[v] = nd;
          via[v] = e;
          open.emplace(nd, v);
        }
      }
    }
    if (dist[to] == kNone) throw std::logic_error("ArrangementGraph: nodes are not connected");
    std::vector<std::size_t> path;
    for (NodeId n = to; n != from;) {
      path.push_back(via[n]);
      n = edges_[via[n]].from == n ? edges_[via[n]].to : edges_[via[n]].from;
    }
    std::vector<Move> out;
    NodeId at = from;
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      const Edge& e = edges_[*it];
      if (e.from == at) {
        out.insert(out.end(), e.moves.begin(), e.moves.end());
        at = e.to;
      } else {
        for (auto m = e.moves.rbegin(); m != e.moves.rend(); ++m) out.push_back(m->reversed());
        at = e.from;
      }
    }
    return out;
  }

  void clear() { *this = ArrangementGraph(); }

 private:
  struct Edge {
    NodeId from;
    NodeId to;
    std::vector<Move> moves;
  };

  NodeId root(NodeId n) {
    while (parent_[n] != n) n = parent_[n] = parent_[parent_[n]];
    return n;
  }

  std::vector<Arrangement> nodes_;
  std::unordered_map<Arrangement, NodeId, ArrangementHash> index_;
  std::vector<std::vector<std::size_t>> adjacent_;  ///< edge ids at each node
  std::vector<Edge> edges_;
  std::vector<NodeId> parent_;  ///< union-find forest
};

}  // namespace rearrange
