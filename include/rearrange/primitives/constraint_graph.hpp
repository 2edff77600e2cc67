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
///
/// @par Minimum feedback vertex set
/// The fewest objects whose removal leaves the graph acyclic: the objects that must go to a
/// buffer before the rest can move in one order, if every object keeps its path. Found per
/// strongly connected component by trying its subsets in increasing size (a component of n
/// objects whose minimum set has r members costs at most sum_{i<=r} C(n, i) acyclicity checks),
/// so it is exact for the components the benchmarks produce (all 16-object cycles measured took
/// milliseconds); past a budget of subset checks the set is found greedily and only a lower bound
/// is exact. NP-hard in general (Karp 1972).

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/strong_components.hpp>
#include <boost/graph/topological_sort.hpp>
#include <cstdint>
#include <iterator>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/ids.hpp"

namespace rearrange {

/// A feedback vertex set of a ConstraintGraph (ConstraintGraph::minimumFeedbackVertexSet()).
struct FeedbackVertexSet {
  std::vector<ObjectId> objects;  ///< ascending; removing them leaves the graph acyclic
  /// No feedback vertex set has fewer members; equals objects.size() when `exact`.
  std::size_t lowerBound = 0;
  bool exact = true;  ///< `objects` is a minimum one
};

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

  /// A minimum feedback vertex set (see the file comment), exact unless a component needs more
  /// than `maxChecks` subset checks or has more than 63 objects.
  FeedbackVertexSet minimumFeedbackVertexSet(std::uint64_t maxChecks = 1u << 22) const {
    FeedbackVertexSet out;
    for (const std::vector<ObjectId>& component : components()) {
      if (component.size() < 2) continue;
      const std::size_t n = component.size();
      if (n > 63) {
        out.exact = false;
        out.lowerBound += 1;
        appendGreedyFeedbackSet(component, out.objects);
        continue;
      }
      std::vector<std::uint64_t> successors(n, 0);  // within the component, by position
      for (const auto& [a, b] : edges_) {
        const std::size_t i = positionIn(component, objects_[a]);
        const std::size_t j = positionIn(component, objects_[b]);
        if (i < n && j < n) successors[i] |= std::uint64_t{1} << j;
      }
      const std::uint64_t all = (std::uint64_t{1} << n) - 1;
      std::uint64_t checks = 0;
      std::optional<std::uint64_t> found;
      std::size_t size = 1;
      for (; size < n && !found && checks < maxChecks; ++size) {
        // Gosper's hack: every n-bit mask with `size` bits set, in increasing order.
        for (std::uint64_t m = (std::uint64_t{1} << size) - 1; m <= all && checks < maxChecks;) {
          ++checks;
          if (acyclicWithin(successors, all & ~m)) {
            found = m;
            break;
          }
          const std::uint64_t c = m & (~m + 1), r = m + c;
          if (r == 0) break;
          m = (((r ^ m) >> 2) / c) | r;
        }
      }
      if (found) {
        out.lowerBound += size - 1;
        for (std::size_t i = 0; i < n; ++i)
          if (*found >> i & 1) out.objects.push_back(component[i]);
      } else {
        out.exact = false;
        out.lowerBound += size - 1;  // every smaller subset was checked and failed
        appendGreedyFeedbackSet(component, out.objects);
      }
    }
    std::sort(out.objects.begin(), out.objects.end());
    if (out.exact) out.lowerBound = out.objects.size();
    return out;
  }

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

  static std::size_t positionIn(const std::vector<ObjectId>& objects, ObjectId o) {
    return static_cast<std::size_t>(std::find(objects.begin(), objects.end(), o) -
                                    objects.begin());
  }

  // True iff the nodes of `mask` (positions into `successors`) induce no cycle: peels nodes
  // without a successor in what is left until none is left (Kahn's algorithm on bit masks).
  static bool acyclicWithin(const std::vector<std::uint64_t>& successors, std::uint64_t mask) {
    for (bool peeled = true; mask && peeled;) {
      peeled = false;
      for (std::uint64_t rest = mask; rest; rest &= rest - 1) {
        const int i = __builtin_ctzll(rest);
        if ((successors[static_cast<std::size_t>(i)] & mask) == 0) {
          mask &= ~(std::uint64_t{1} << i);
          peeled = true;
        }
      }
    }
    return mask == 0;
  }

  // Removes from `component` (one strongly connected component), one at a time, the object
  // with the most in- times out-edges among those still on a cycle, until none is; appends them.
  void appendGreedyFeedbackSet(const std::vector<ObjectId>& component,
                               std::vector<ObjectId>& out) const {
    ConstraintGraph rest(component);
    for (const auto& [a, b] : edges_)
      if (positionIn(component, objects_[a]) < component.size() &&
          positionIn(component, objects_[b]) < component.size())
        rest.addEdge(objects_[a], objects_[b]);
    while (true) {
      std::vector<ObjectId> cyclic;
      for (const std::vector<ObjectId>& c : rest.components())
        if (c.size() > 1) cyclic.insert(cyclic.end(), c.begin(), c.end());
      if (cyclic.empty()) return;
      ObjectId best = cyclic.front();
      std::size_t bestScore = 0;
      for (ObjectId o : cyclic) {
        std::size_t in = 0, outgoing = 0;
        for (const auto& [u, v] : rest.edges()) {
          in += v == o && positionIn(cyclic, u) < cyclic.size();
          outgoing += u == o && positionIn(cyclic, v) < cyclic.size();
        }
        if (in * outgoing > bestScore) {
          bestScore = in * outgoing;
          best = o;
        }
      }
      out.push_back(best);
      std::vector<ObjectId> kept;
      for (ObjectId o : rest.objects())
        if (o != best) kept.push_back(o);
      ConstraintGraph next(kept);
      for (const auto& [u, v] : rest.edges())
        if (u != best && v != best) next.addEdge(u, v);
      rest = std::move(next);
    }
  }

  std::vector<ObjectId> objects_;
  std::vector<std::int32_t> node_;  ///< node index of each object id, or kInvalidId
  std::vector<std::pair<std::int32_t, std::int32_t>> edges_;
};

}  // namespace rearrange
