#pragma once
/// @file
/// ConstraintGraph: the ordering constraints between objects whose transfer paths are fixed.
///
/// @par Short description
/// Nodes are objects; an edge `oi -> oj` means oj must move before oi. Given the path Π[oj] of
/// every object and the start and goal arrangements: if αI[oi] ∈ labels(Π[oj]) the edge
/// `oj -> oi` is added (oi must leave first), and if αF[oi] ∈ labels(Π[oj]) the edge `oi -> oj`
/// (oj must pass before oi arrives). The execution order puts v before u for every edge u -> v;
/// it exists iff the graph is acyclic. Strongly connected components (Boost.Graph's
/// strong_components) group the coupled objects, and the condensation is ordered with Boost's
/// topological_sort.
///
/// @par External documentation
/// A. Krontiris, K. E. Bekris, "Efficiently Solving General Rearrangement Tasks: A Fast Extension
/// Primitive for an Incremental Sampling-Based Planner", ICRA 2016: Definition 1, Alg. 2
/// lines 3-9, Alg. 4 lines 1-9.

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/strong_components.hpp>
#include <boost/graph/topological_sort.hpp>
#include <iterator>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/ids.hpp"

namespace rearrange {

/// @brief The ordering constraints between objects whose transfer paths are fixed (the paper's
/// Definition 1): an edge oi -> oj means oj must move before oi. Built from the MCR paths of one
/// fmRS call; its strongly connected components are the coupled objects and the topological
/// order of their condensation is the execution order (see the file comment).
class ConstraintGraph {
 public:
  /// A graph with the given objects as nodes and no edges.
  /// @throws Error (InvalidArgument) if an object id is negative or repeated.
  explicit ConstraintGraph(std::vector<ObjectId> objects) : objects_(std::move(objects)) {
    for (std::size_t i = 0; i < objects_.size(); ++i) {
      const ObjectId o = objects_[i];
      if (o < 0) throw Error(ErrorKind::InvalidArgument, "objects", "negative object id");
      if (static_cast<std::size_t>(o) >= node_.size()) node_.resize(o + 1, kInvalidId);
      if (node_[o] != kInvalidId)
        throw Error(ErrorKind::InvalidArgument, "objects",
                    "object " + std::to_string(o) + " given twice");
      node_[o] = static_cast<std::int32_t>(i);
    }
  }

  /// Definition 1: `labels[i]` are the labels of the path of `objects[i]`; `start` and `goal`
  /// are αI and αF (indexed by object id).
  /// @throws Error (InvalidArgument) if labels and objects differ in size, or as the constructor.
  static ConstraintGraph fromLabels(std::vector<ObjectId> objects,
                                    const std::vector<std::vector<PoseId>>& labels,
                                    const Arrangement& start, const Arrangement& goal) {
    if (labels.size() != objects.size())
      throw Error(ErrorKind::InvalidArgument, "labels", "one label set per object required");
    ConstraintGraph g(std::move(objects));
    for (std::size_t j = 0; j < g.objects_.size(); ++j) {
      const ObjectId oj = g.objects_[j];
      for (PoseId p : labels[j]) {
        for (ObjectId oi : g.objects_) {
          if (oi == oj) continue;
          if (start[oi] == p) g.addEdge(oj, oi);
          if (goal[oi] == p) g.addEdge(oi, oj);
        }
      }
    }
    return g;
  }

  /// The nodes, in the order given.
  const std::vector<ObjectId>& objects() const { return objects_; }

  /// Adds `u -> v` (v must move before u); repeated edges are kept once.
  /// @throws Error (InvalidArgument) if u or v is not a node, or u == v.
  void addEdge(ObjectId u, ObjectId v) {
    const std::int32_t a = nodeOf(u), b = nodeOf(v);
    if (a == b) throw Error(ErrorKind::InvalidArgument, "edge", "self loop on one object");
    if (!hasEdge(u, v)) edges_.emplace_back(a, b);
  }

  /// True iff `u -> v` is an edge.
  /// @throws Error (InvalidArgument) if u or v is not a node.
  bool hasEdge(ObjectId u, ObjectId v) const {
    const std::pair<std::int32_t, std::int32_t> e(nodeOf(u), nodeOf(v));
    return std::find(edges_.begin(), edges_.end(), e) != edges_.end();
  }

  /// The edges as (u, v) object pairs, in insertion order.
  std::vector<std::pair<ObjectId, ObjectId>> edges() const {
    std::vector<std::pair<ObjectId, ObjectId>> out;
    out.reserve(edges_.size());
    for (const auto& [a, b] : edges_) out.emplace_back(objects_[a], objects_[b]);
    return out;
  }

  /// The strongly connected components in execution order: for every edge u -> v between two
  /// components, v's component comes first. Objects inside a component keep the node order.
  std::vector<std::vector<ObjectId>> components() const {
    using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
    const std::size_t n = objects_.size();
    Graph g(n);
    for (const auto& [a, b] : edges_) boost::add_edge(a, b, g);
    std::vector<int> component(n, 0);
    const int count = n == 0 ? 0
                             : boost::strong_components(
                                   g, boost::make_iterator_property_map(
                                          component.begin(), boost::get(boost::vertex_index, g)));
    Graph condensed(count);
    for (const auto& [a, b] : edges_)
      if (component[a] != component[b]) boost::add_edge(component[a], component[b], condensed);
    // Boost writes the reverse topological order: for an edge u -> v, v first. That is the
    // execution order.
    std::vector<Graph::vertex_descriptor> order;
    boost::topological_sort(condensed, std::back_inserter(order));
    std::vector<std::vector<ObjectId>> out(count);
    std::vector<std::size_t> rank(count);
    for (std::size_t r = 0; r < order.size(); ++r) rank[order[r]] = r;
    for (std::size_t i = 0; i < n; ++i) out[rank[component[i]]].push_back(objects_[i]);
    return out;
  }

  /// True iff the graph has no cycle.
  bool isAcyclic() const { return executionOrder().has_value(); }

  /// Alg. 2 line 11: an order of all objects in which v precedes u for every edge u -> v, or
  /// nullopt if the graph has a cycle.
  std::optional<std::vector<ObjectId>> executionOrder() const {
    std::vector<ObjectId> order;
    for (const std::vector<ObjectId>& c : components()) {
      if (c.size() != 1) return std::nullopt;
      order.push_back(c.front());
    }
    return order;
  }

 private:
  std::int32_t nodeOf(ObjectId o) const {
    if (o < 0 || static_cast<std::size_t>(o) >= node_.size() || node_[o] == kInvalidId)
      throw Error(ErrorKind::InvalidArgument, "edge",
                  "object " + std::to_string(o) + " is not a node of the constraint graph");
    return node_[o];
  }

  std::vector<ObjectId> objects_;
  std::vector<std::int32_t> node_;  ///< node index of each object id, or kInvalidId
  std::vector<std::pair<std::int32_t, std::int32_t>> edges_;
};

}  // namespace rearrange
