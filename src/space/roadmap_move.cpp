#include "rearrange/space/roadmap_move.hpp"

namespace rearrange {

MoveResult searchRoadmapMove(mcr::LayeredSearch& search, const roadmap::LabeledGraph& graph,
                             roadmap::LabelSource& labels, const MoveQuery& query, TypeId heldType,
                             const std::vector<GraspId>& graspClass, mcr::Strategy strategy,
                             const Termination& termination) {
  mcr::MoveSearchQuery q;
  q.from = query.from;
  q.to = query.to;
  q.heldType = heldType;
  q.hard = query.hard;
  q.soft = query.soft;
  q.graspClass = graspClass;
  const mcr::MoveSearchResult r = mcr::findMove(search, graph, labels, q, strategy, termination);
  MoveResult out;
  out.found = r.found;
  out.counters = r.counters;
  if (!r.found) return out;
  out.labels = r.labels;
  out.length = r.length;
  out.move.object = query.object;
  out.move.from = query.from;
  out.move.to = query.to;
  out.move.grasp = r.grasp;
  out.move.placeGrasp = r.placeGrasp;
  auto waypoints = [&](const std::vector<VertexId>& vertices, JointPath& path) {
    path.reserve(vertices.size());
    for (VertexId v : vertices) path.emplace_back(graph.configuration(v));
  };
  waypoints(r.transitIn, out.move.transitIn);
  waypoints(r.transfer, out.move.transfer);
  waypoints(r.transitOut, out.move.transitOut);
  return out;
}

}  // namespace rearrange
