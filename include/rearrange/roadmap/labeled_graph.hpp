#pragma once
/// @file
/// LabeledGraph: the roadmap every move query searches, in flat arrays. Vertices hold
/// configurations of dimension d (stored contiguously, d doubles per vertex); edges are
/// undirected, one EdgeId per pair of vertices, and the directed adjacency (both directions of
/// every edge, sharing its id) is in compressed sparse row form. An edge's cost is the
/// Euclidean length of the straight segment between its configurations (radians for an arm,
/// metres for the planar gripper); that is what makes the searches' distance heuristic
/// admissible.
///
/// Special vertices (docs/architecture.md): one home vertex; for every (pose, grasp) with a grasp
/// configuration, a grasp vertex q(pose, grasp) and a pre-grasp vertex retreated from it, joined
/// by the approach edge. The builder joins the pre-grasp vertex to the roadmap with ordinary
/// edges; the grasp vertex has the approach edge only. Grasp vertices of a pose may be added
/// after the roadmap was built (a problem pose that is not in the pool): add them, join the
/// pre-grasp vertices, and call finalize() again.
///
/// The graph knows nothing about objects or collisions: edge labels come from a
/// roadmap::LabelSource. Building: addVertex / setHome / addGrasp / addEdge, then finalize()
/// (O(V + E)), which the searches require. Any mutation makes the graph un-finalized.
///
/// distanceLowerBound() is the searches' heuristic: the larger of the Euclidean distance and the
/// landmark (ALT) bound |d(L, a) - d(L, b)| over kLandmarks landmark vertices L, d the
/// shortest-path distance in this graph. Every path a search may take uses edges of this graph,
/// so both are lower bounds of its cost, and both are consistent. Landmarks are home and then,
/// one by one, the vertex farthest (by d) from those chosen; their distances are computed by
/// prepareDistanceBounds() or else on the first call after finalize() (a few Dijkstra runs),
/// thread-safely.
///
/// An ALT bound towards an arbitrary vertex is weak (every vertex as far from home as another
/// gets about the same bound), and the searches' most frequent target is a pose's grasp
/// vertices: a move's transit to its object and its transfer to the goal. So the graph also
/// keeps, per pose, the exact shortest-path distance from every vertex to the nearest grasp
/// vertex of the pose (distancesToPose(), one Dijkstra run from those vertices, computed on the
/// first request for the pose after finalize() or by prepareDistanceBounds(), thread-safely).

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <queue>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rearrange/core/error.hpp"
#include "rearrange/core/ids.hpp"
#include "rearrange/roadmap/span.hpp"

namespace rearrange::roadmap {

/// What a vertex stands for.
enum class VertexKind : std::uint8_t {
  Roadmap,   ///< an ordinary roadmap configuration
  Home,      ///< the retracted configuration every move starts and ends at
  PreGrasp,  ///< retreated from a grasp configuration along the approach direction
  Grasp,     ///< q(pose, grasp): the gripper around an object at the pose
};

/// The vertices and approach edge of one (pose, grasp).
struct GraspVertices {
  GraspId grasp = kInvalidId;
  VertexId vertex = kInvalidId;    ///< the grasp vertex q(pose, grasp)
  VertexId preGrasp = kInvalidId;  ///< the pre-grasp vertex
  EdgeId approach = kInvalidId;    ///< the edge preGrasp -- vertex
};

/// One entry of a vertex's adjacency: the vertex across an edge, and the edge.
struct Neighbor {
  VertexId vertex = kInvalidId;
  EdgeId edge = kInvalidId;
};

/// @brief A roadmap the MCR searches run on: configurations as vertices, edges with lengths in
/// compressed sparse rows, and landmark distance bounds for A*.
class LabeledGraph {
 public:
  /// Landmarks of distanceLowerBound().
  static constexpr int kLandmarks = 8;

  /// An empty graph of configurations of `dimension` coordinates.
  /// @throws Error(InvalidArgument) if dimension < 1.
  explicit LabeledGraph(int dimension) : dimension_(dimension) {
    if (dimension < 1)
      throw Error(ErrorKind::InvalidArgument, "LabeledGraph",
                  "dimension must be >= 1, got " + std::to_string(dimension));
  }

  int dimension() const { return dimension_; }
  std::size_t vertexCount() const { return kinds_.size(); }
  std::size_t edgeCount() const { return edgeCost_.size(); }

  /// Adds an ordinary roadmap vertex at configuration q.
  /// @throws Error(InvalidArgument) if q has the wrong size; Error(NonFinite) if it has NaN/inf.
  VertexId addVertex(const Eigen::Ref<const Eigen::VectorXd>& q) {
    return push(q, VertexKind::Roadmap, kInvalidId, kInvalidId);
  }

  /// Adds the home vertex at configuration q.
  /// @throws Error(InvalidArgument) if a home vertex exists already or q has the wrong size.
  VertexId setHome(const Eigen::Ref<const Eigen::VectorXd>& q) {
    if (home_ != kInvalidId)
      throw Error(ErrorKind::InvalidArgument, "LabeledGraph::setHome",
                  "the home vertex exists already");
    home_ = push(q, VertexKind::Home, kInvalidId, kInvalidId);
    return home_;
  }

  /// The home vertex, kInvalidId if none was set.
  VertexId home() const { return home_; }

  /// Adds the grasp vertex q(pose, grasp) at qGrasp, its pre-grasp vertex at qPreGrasp and the
  /// approach edge between them. The caller joins the pre-grasp vertex to the roadmap.
  /// @throws Error(InvalidArgument) if pose or grasp is negative, the pair has vertices already,
  ///         or a configuration has the wrong size; Error(NonFinite) on NaN/inf.
  GraspVertices addGrasp(PoseId pose, GraspId grasp,
                         const Eigen::Ref<const Eigen::VectorXd>& qGrasp,
                         const Eigen::Ref<const Eigen::VectorXd>& qPreGrasp) {
    if (pose < 0 || grasp < 0)
      throw Error(ErrorKind::InvalidArgument, "LabeledGraph::addGrasp",
                  "negative pose or grasp id (" + std::to_string(pose) + ", " +
                      std::to_string(grasp) + ")");
    if (static_cast<std::size_t>(pose) >= graspsByPose_.size()) graspsByPose_.resize(pose + 1);
    std::vector<GraspVertices>& list = graspsByPose_[pose];
    std::size_t at = 0;
    while (at < list.size() && list[at].grasp < grasp) ++at;
    if (at < list.size() && list[at].grasp == grasp)
      throw Error(
          ErrorKind::InvalidArgument, "LabeledGraph::addGrasp",
          "pose " + std::to_string(pose) + " has grasp " + std::to_string(grasp) + " already");
    GraspVertices g;
    g.grasp = grasp;
    g.vertex = push(qGrasp, VertexKind::Grasp, pose, grasp);
    g.preGrasp = push(qPreGrasp, VertexKind::PreGrasp, pose, grasp);
    g.approach = addEdge(g.preGrasp, g.vertex);
    return *list.insert(list.begin() + static_cast<std::ptrdiff_t>(at), g);
  }

  /// Joins a and b by an undirected edge of cost |q_a - q_b|, or returns the edge that joins
  /// them already.
  /// @throws Error(InvalidArgument) if a or b is not a vertex or a == b.
  EdgeId addEdge(VertexId a, VertexId b) {
    checkVertex(a, "LabeledGraph::addEdge");
    checkVertex(b, "LabeledGraph::addEdge");
    if (a == b)
      throw Error(ErrorKind::InvalidArgument, "LabeledGraph::addEdge",
                  "self-loop at vertex " + std::to_string(a));
    const auto [it, inserted] = edgeIndex_.emplace(pairKey(a, b), static_cast<EdgeId>(edgeCount()));
    if (!inserted) return it->second;
    edgeEnds_.push_back(a);
    edgeEnds_.push_back(b);
    edgeCost_.push_back(distance(a, b));
    finalized_ = false;
    return it->second;
  }

  /// The edge joining a and b, kInvalidId if none.
  EdgeId findEdge(VertexId a, VertexId b) const {
    const auto it = edgeIndex_.find(pairKey(a, b));
    return it == edgeIndex_.end() ? kInvalidId : it->second;
  }

  /// Builds the adjacency arrays. Each vertex lists its edges in increasing EdgeId order.
  void finalize() {
    const std::size_t n = vertexCount();
    offsets_.assign(n + 1, 0);
    for (VertexId v : edgeEnds_) ++offsets_[static_cast<std::size_t>(v) + 1];
    for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
    adjacency_.resize(edgeEnds_.size());
    std::vector<std::size_t> fill(offsets_.begin(), offsets_.end() - 1);
    for (std::size_t e = 0; e < edgeCount(); ++e) {
      const VertexId a = edgeEnds_[2 * e], b = edgeEnds_[2 * e + 1];
      adjacency_[fill[a]++] = Neighbor{b, static_cast<EdgeId>(e)};
      adjacency_[fill[b]++] = Neighbor{a, static_cast<EdgeId>(e)};
    }
    finalized_ = true;
    landmarks_ = std::make_shared<Landmarks>();
    poseDistances_ = std::make_shared<PoseDistances>();
    poseDistances_->byPose.resize(graspsByPose_.size());
  }

  /// True iff finalize() ran after the last mutation.
  bool finalized() const { return finalized_; }

  /// The edges at v and the vertices across them. Requires finalized().
  Span<Neighbor> neighbors(VertexId v) const {
    return Span<Neighbor>(adjacency_.data() + offsets_[v], offsets_[v + 1] - offsets_[v]);
  }

  /// The index in the adjacency array of v's first Neighbor: v's i-th neighbour is slot
  /// adjacencyBegin(v) + i of the adjacencySlots() slots. Requires finalized().
  std::size_t adjacencyBegin(VertexId v) const { return offsets_[v]; }
  /// Number of adjacency slots, 2 * edgeCount() once finalized.
  std::size_t adjacencySlots() const { return adjacency_.size(); }

  VertexKind kind(VertexId v) const { return kinds_[v]; }
  /// The pose of a grasp or pre-grasp vertex, kInvalidId for others.
  PoseId vertexPose(VertexId v) const { return vertexPose_[v]; }
  /// The grasp of a grasp or pre-grasp vertex, kInvalidId for others.
  GraspId vertexGrasp(VertexId v) const { return vertexGrasp_[v]; }

  /// The configuration of v (a view into the graph's storage).
  Eigen::Map<const Eigen::VectorXd> configuration(VertexId v) const {
    return Eigen::Map<const Eigen::VectorXd>(configurationData(v), dimension_);
  }
  /// Pointer to the dimension() coordinates of v.
  const double* configurationData(VertexId v) const {
    return configurations_.data() +
           static_cast<std::size_t>(v) * static_cast<std::size_t>(dimension_);
  }

  /// Euclidean distance between the configurations of a and b.
  double distance(VertexId a, VertexId b) const {
    const double* p = configurationData(a);
    const double* q = configurationData(b);
    double s = 0.0;
    for (int i = 0; i < dimension_; ++i) s += (p[i] - q[i]) * (p[i] - q[i]);
    return std::sqrt(s);
  }

  /// A lower bound of the length of every path from a to b in this graph (see the file comment);
  /// infinite if there is none.
  /// @throws Error(InvalidArgument) if the graph is not finalized.
  double distanceLowerBound(VertexId a, VertexId b) const {
    const Landmarks& l = landmarks();
    double bound = distance(a, b);
    const double* da = l.distances.data() + static_cast<std::size_t>(a) * l.count;
    const double* db = l.distances.data() + static_cast<std::size_t>(b) * l.count;
    for (std::size_t i = 0; i < l.count; ++i) {
      if (da[i] == kUnreached && db[i] == kUnreached) continue;
      if (da[i] == kUnreached || db[i] == kUnreached) return kUnreached;  // different components
      bound = std::max(bound, std::abs(da[i] - db[i]));
    }
    return bound;
  }

  /// The shortest-path distance in this graph from every vertex to the nearest grasp vertex of
  /// `pose` (infinite where none is reached), by vertex; nullptr if the pose has no grasp vertex.
  /// Computed on the first request for the pose (see the file comment); valid until the next
  /// finalize().
  /// @throws Error(InvalidArgument) if the graph is not finalized.
  const std::vector<double>* distancesToPose(PoseId pose) const {
    PoseDistances& fields = poseDistances();
    if (graspsAt(pose).empty()) return nullptr;
    const auto at = static_cast<std::size_t>(pose);
    {
      const std::lock_guard<std::mutex> lock(fields.mutex);
      if (fields.byPose[at]) return fields.byPose[at].get();
    }
    // Computed without the lock: another thread may want another pose meanwhile; if two
    // compute the same pose, the first stored is kept (they are equal).
    std::vector<VertexId> sources;
    for (const GraspVertices& g : graspsAt(pose)) sources.push_back(g.vertex);
    auto field = std::make_unique<const std::vector<double>>(shortestDistances(sources));
    const std::lock_guard<std::mutex> lock(fields.mutex);
    if (!fields.byPose[at]) fields.byPose[at] = std::move(field);
    return fields.byPose[at].get();
  }

  /// Computes the landmark distances of distanceLowerBound() and every pose's
  /// distancesToPose() now (else their first calls do), so that an environment's build, not its
  /// first queries, pays for them.
  /// @throws Error(InvalidArgument) if the graph is not finalized.
  void prepareDistanceBounds() const {
    landmarks();
    for (PoseId p = 0; p < static_cast<PoseId>(graspsByPose_.size()); ++p) distancesToPose(p);
  }

  VertexId edgeSource(EdgeId e) const { return edgeEnds_[2 * static_cast<std::size_t>(e)]; }
  VertexId edgeTarget(EdgeId e) const { return edgeEnds_[2 * static_cast<std::size_t>(e) + 1]; }
  /// Length of edge e (configuration-space units).
  double edgeCost(EdgeId e) const { return edgeCost_[e]; }

  /// The grasps with vertices at `pose`, in increasing GraspId order (empty for unknown poses).
  Span<GraspVertices> graspsAt(PoseId pose) const {
    if (pose < 0 || static_cast<std::size_t>(pose) >= graspsByPose_.size()) return {};
    const std::vector<GraspVertices>& list = graspsByPose_[pose];
    return Span<GraspVertices>(list.data(), list.size());
  }

  /// The grasp vertex q(pose, grasp), kInvalidId if the pair has none.
  VertexId graspVertex(PoseId pose, GraspId grasp) const {
    for (const GraspVertices& g : graspsAt(pose))
      if (g.grasp == grasp) return g.vertex;
    return kInvalidId;
  }

 private:
  static constexpr double kUnreached = std::numeric_limits<double>::infinity();

  struct Landmarks {
    std::once_flag once;
    std::size_t count = 0;          ///< landmarks chosen
    std::vector<double> distances;  ///< vertex-major: count per vertex, one cache line
  };

  struct PoseDistances {
    std::mutex mutex;
    std::vector<std::unique_ptr<const std::vector<double>>> byPose;  ///< null: not computed yet
  };

  PoseDistances& poseDistances() const {
    if (!finalized_ || !poseDistances_)
      throw Error(ErrorKind::InvalidArgument, "LabeledGraph::distancesToPose",
                  "the graph is not finalized");
    return *poseDistances_;
  }

  const Landmarks& landmarks() const {
    if (!finalized_ || !landmarks_)
      throw Error(ErrorKind::InvalidArgument, "LabeledGraph::distanceLowerBound",
                  "the graph is not finalized");
    Landmarks& l = *landmarks_;
    std::call_once(l.once, [&] { chooseLandmarks(l); });
    return l;
  }

  void chooseLandmarks(Landmarks& l) const {
    const std::size_t n = vertexCount();
    if (n == 0) return;
    std::vector<std::vector<double>> perLandmark;
    std::vector<double> nearest(n, kUnreached);  // distance to the nearest chosen landmark
    VertexId next = home_ != kInvalidId ? home_ : 0;
    for (int i = 0; i < kLandmarks; ++i) {
      perLandmark.push_back(shortestDistances({next}));
      const std::vector<double>& d = perLandmark.back();
      double farthest = 0.0;
      for (std::size_t v = 0; v < n; ++v) {
        nearest[v] = std::min(nearest[v], d[v]);
        if (nearest[v] != kUnreached && nearest[v] > farthest) {
          farthest = nearest[v];
          next = static_cast<VertexId>(v);
        }
      }
      if (farthest == 0.0) break;  // every vertex reached is a landmark already
    }
    l.count = perLandmark.size();
    l.distances.resize(n * l.count);
    for (std::size_t v = 0; v < n; ++v)
      for (std::size_t i = 0; i < l.count; ++i) l.distances[v * l.count + i] = perLandmark[i][v];
  }

  /// Dijkstra from `sources` (each at distance 0) over the adjacency.
  std::vector<double> shortestDistances(const std::vector<VertexId>& sources) const {
    std::vector<double> d(vertexCount(), kUnreached);
    using Entry = std::pair<double, VertexId>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    for (VertexId source : sources) {
      d[static_cast<std::size_t>(source)] = 0.0;
      open.emplace(0.0, source);
    }
    while (!open.empty()) {
      const auto [g, v] = open.top();
      open.pop();
      if (g > d[static_cast<std::size_t>(v)]) continue;
      for (const Neighbor& n : neighbors(v)) {
        const double c = g + edgeCost_[static_cast<std::size_t>(n.edge)];
        if (c < d[static_cast<std::size_t>(n.vertex)]) {
          d[static_cast<std::size_t>(n.vertex)] = c;
          open.emplace(c, n.vertex);
        }
      }
    }
    return d;
  }

  VertexId push(const Eigen::Ref<const Eigen::VectorXd>& q, VertexKind kind, PoseId pose,
                GraspId grasp) {
    if (q.size() != dimension_)
      throw Error(ErrorKind::InvalidArgument, "LabeledGraph",
                  "configuration of size " + std::to_string(q.size()) + ", expected " +
                      std::to_string(dimension_));
    if (!q.allFinite())
      throw Error(ErrorKind::NonFinite, "LabeledGraph",
                  "configuration with NaN or infinite coordinates");
    configurations_.insert(configurations_.end(), q.data(), q.data() + dimension_);
    kinds_.push_back(kind);
    vertexPose_.push_back(pose);
    vertexGrasp_.push_back(grasp);
    finalized_ = false;
    return static_cast<VertexId>(kinds_.size() - 1);
  }

  void checkVertex(VertexId v, const char* where) const {
    if (v < 0 || static_cast<std::size_t>(v) >= vertexCount())
      throw Error(ErrorKind::InvalidArgument, where,
                  "vertex " + std::to_string(v) + " out of range [0, " +
                      std::to_string(vertexCount()) + ")");
  }

  static std::uint64_t pairKey(VertexId a, VertexId b) {
    const auto lo = static_cast<std::uint32_t>(a < b ? a : b);
    const auto hi = static_cast<std::uint32_t>(a < b ? b : a);
    return (static_cast<std::uint64_t>(lo) << 32) | hi;
  }

  int dimension_;
  std::vector<double> configurations_;
  std::vector<VertexKind> kinds_;
  std::vector<PoseId> vertexPose_;
  std::vector<GraspId> vertexGrasp_;
  VertexId home_ = kInvalidId;

  std::vector<VertexId> edgeEnds_;  ///< two per edge
  std::vector<double> edgeCost_;
  std::unordered_map<std::uint64_t, EdgeId> edgeIndex_;

  std::vector<std::size_t> offsets_;
  std::vector<Neighbor> adjacency_;
  bool finalized_ = true;
  std::shared_ptr<Landmarks> landmarks_ = std::make_shared<Landmarks>();
  std::shared_ptr<PoseDistances> poseDistances_ = std::make_shared<PoseDistances>();

  std::vector<std::vector<GraspVertices>> graspsByPose_;
};

}  // namespace rearrange::roadmap
