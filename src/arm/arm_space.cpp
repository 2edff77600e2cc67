#include "rearrange/arm/arm_space.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <utility>

#include "rearrange/core/error.hpp"
#include "rearrange/mcr/move_search.hpp"

namespace rearrange {

ArmSpace::ArmSpace(std::shared_ptr<const arm::ArmWorld> armWorld,
                   std::unique_ptr<arm::ArmRoadmap> roadmap, arm::ArmRoadmapOptions options,
                   std::optional<arm::RoadmapCache> cache)
    : armWorld_(std::move(armWorld)),
      roadmap_(std::move(roadmap)),
      options_(options) {
  if (!armWorld_ || !roadmap_)
    throw Error(ErrorKind::InvalidArgument, "ArmSpace", "needs an arm world and a roadmap");
  if (roadmap_->graph.home() == kInvalidId)
    throw Error(ErrorKind::InvalidArgument, "ArmSpace", "the roadmap has no home vertex");
  if (!roadmap_->graph.finalized()) roadmap_->graph.finalize();
  labels_ = std::make_unique<arm::ArmLabels>(armWorld_, roadmap_->graph, roadmap_->pool);
  setLabelCache(std::move(cache));
  updateReachable();
}

ArmSpace::~ArmSpace() = default;

void ArmSpace::updateReachable() {
  const roadmap::LabeledGraph& graph = roadmap_->graph;
  std::vector<char> seen(graph.vertexCount(), 0);
  std::deque<VertexId> open{graph.home()};
  seen[static_cast<std::size_t>(graph.home())] = 1;
  while (!open.empty()) {
    const VertexId v = open.front();
    open.pop_front();
    for (const roadmap::Neighbor& n : graph.neighbors(v))
      if (!seen[static_cast<std::size_t>(n.vertex)]) {
        seen[static_cast<std::size_t>(n.vertex)] = 1;
        // Grasp vertices are ends: a path never goes on through one.
        if (graph.kind(n.vertex) != roadmap::VertexKind::Grasp) open.push_back(n.vertex);
      }
  }
  const world::PosePool& pool = roadmap_->pool;
  reachable_.assign(armWorld_->typeCount(), {});
  poseReachable_.assign(pool.size(), 0);
  for (PoseId p = 0; p < static_cast<PoseId>(pool.size()); ++p) {
    for (const roadmap::GraspVertices& g : graph.graspsAt(p))
      if (seen[static_cast<std::size_t>(g.vertex)]) poseReachable_[static_cast<std::size_t>(p)] = 1;
    if (poseReachable_[static_cast<std::size_t>(p)])
      reachable_[static_cast<std::size_t>(pool.type(p))].push_back(p);
  }
}

void ArmSpace::checkPose(PoseId pose, const char* where) const {
  if (pose < 0 || static_cast<std::size_t>(pose) >= poseCount())
    throw Error(
        ErrorKind::InvalidArgument, where,
        "pose " + std::to_string(pose) + " out of range [0, " + std::to_string(poseCount()) + ")");
}

std::size_t ArmSpace::poseCount() const { return roadmap_->pool.size(); }

TypeId ArmSpace::poseType(PoseId pose) const {
  checkPose(pose, "ArmSpace::poseType");
  return roadmap_->pool.type(pose);
}

const std::vector<PoseId>& ArmSpace::reachablePoses(TypeId type) const {
  armWorld_->graspSet(type);  // validates the type
  return reachable_[static_cast<std::size_t>(type)];
}

bool ArmSpace::posesOverlap(PoseId a, PoseId b) const {
  checkPose(a, "ArmSpace::posesOverlap");
  checkPose(b, "ArmSpace::posesOverlap");
  return roadmap_->pool.overlap(a, b);
}

double ArmSpace::poseDistance(PoseId a, PoseId b) const {
  return (posePosition(a) - posePosition(b)).norm();
}

Eigen::Vector2d ArmSpace::posePosition(PoseId pose) const {
  checkPose(pose, "ArmSpace::posePosition");
  return roadmap_->pool.X_WO(pose).translation().head<2>();
}

const arm::GraspConfiguration* ArmSpace::graspConfiguration(PoseId pose, GraspId grasp) const {
  checkPose(pose, "ArmSpace::graspConfiguration");
  for (const arm::GraspConfiguration& g : roadmap_->grasps[static_cast<std::size_t>(pose)])
    if (g.grasp == grasp) return &g;
  return nullptr;
}

MoveResult ArmSpace::findMove(const MoveQuery& query, const Termination& termination) {
  const char* where = "ArmSpace move query";
  checkPose(query.from, where);
  checkPose(query.to, where);
  for (PoseId p : query.hard) checkPose(p, where);
  for (PoseId p : query.soft) checkPose(p, where);
  const world::PosePool& pool = roadmap_->pool;
  const TypeId type = pool.type(query.from);
  if (pool.type(query.to) != type)
    throw Error(ErrorKind::Mismatch, where,
                "pose " + std::to_string(query.from) + " is of type " + std::to_string(type) +
                    ", pose " + std::to_string(query.to) + " of type " +
                    std::to_string(pool.type(query.to)));
  return answers_.answer(query, [&] {
    return mcr::findMove(search_, roadmap_->graph, *labels_, query, type,
                         armWorld_->graspSet(type).graspClasses(), termination);
  });
}

std::vector<PoseId> ArmSpace::moveLabels(const Move& move, const std::vector<PoseId>& poses) {
  const char* where = "ArmSpace::moveLabels";
  checkPose(move.from, where);
  for (PoseId p : poses) checkPose(p, where);
  const TypeId type = roadmap_->pool.type(move.from);
  const world::GraspSet& grasps = armWorld_->graspSet(type);
  if (move.grasp < 0 || static_cast<std::size_t>(move.grasp) >= grasps.size())
    throw Error(ErrorKind::InvalidArgument, where,
                "grasp " + std::to_string(move.grasp) + " out of range");
  const auto end = static_cast<PoseId>(poseCount());
  std::vector<char> hit(poseCount(), 0);
  const roadmap::LabeledGraph& graph = roadmap_->graph;
  // `edgeMode` labels the roadmap's edges; `held` is the motion as the move holds the object
  // (the same set of poses: the grasps of a class hold it in the same space). Each waypoint's
  // vertex is looked up once, for both segments it ends.
  auto motion = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b, VertexId va, VertexId vb,
                    const roadmap::LabelMode& edgeMode, const roadmap::LabelMode& held) {
    const EdgeId edge = va == kInvalidId || vb == kInvalidId ? kInvalidId : graph.findEdge(va, vb);
    if (edge != kInvalidId) {
      const roadmap::EdgeLabels labels = labels_->labels(edge, edgeMode, Termination::never());
      if (!labels.blocked) {
        for (PoseId p : labels.poses) hit[static_cast<std::size_t>(p)] = 1;
        return;
      }
    }
    for (PoseId p : labels_->motionLabels(a, b, held, 0, end)) hit[static_cast<std::size_t>(p)] = 1;
  };
  auto sweep = [&](const JointPath& path, const roadmap::LabelMode& edgeMode,
                   const roadmap::LabelMode& held) {
    if (path.empty()) return;
    VertexId from = vertexAt(path[0]);
    if (path.size() == 1) motion(path[0], path[0], from, from, edgeMode, held);
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const VertexId to = vertexAt(path[i + 1]);
      motion(path[i], path[i + 1], from, to, edgeMode, held);
      from = to;
    }
  };
  const roadmap::LabelMode transit = roadmap::LabelMode::transit();
  sweep(move.transitIn, transit, transit);
  sweep(move.transfer, roadmap::LabelMode::transfer(type, grasps.graspClass(move.grasp)),
        roadmap::LabelMode::transfer(type, move.grasp));
  sweep(move.transitOut, transit, transit);
  std::vector<PoseId> out;
  for (PoseId p : poses)
    if (hit[static_cast<std::size_t>(p)]) out.push_back(p);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool ArmSpace::motionClear(const Move& move, bool holding, const Eigen::VectorXd& qa,
                           const Eigen::VectorXd& qb, const std::vector<PoseId>& poses) {
  const char* where = "ArmSpace::motionClear";
  checkPose(move.from, where);
  for (PoseId p : poses) checkPose(p, where);
  const auto dof = static_cast<Eigen::Index>(armWorld_->home().size());
  if (qa.size() != dof || qb.size() != dof)
    throw Error(ErrorKind::InvalidArgument, where,
                "configurations of " + std::to_string(qa.size()) + " and " +
                    std::to_string(qb.size()) + " values for " + std::to_string(dof) + " joints");
  if (!armWorld_->motionValid(qa, qb)) return false;
  const TypeId type = roadmap_->pool.type(move.from);
  roadmap::LabelMode mode = roadmap::LabelMode::transit();
  const collision::HeldObject* held = nullptr;
  if (holding) {
    if (move.grasp < 0 || static_cast<std::size_t>(move.grasp) >= armWorld_->graspSet(type).size())
      throw Error(ErrorKind::InvalidArgument, where,
                  "grasp " + std::to_string(move.grasp) + " out of range");
    held = &armWorld_->heldObject(type, move.grasp);
    std::vector<char> clear;
    armWorld_->heldMotionsClear(qa, qb, {held}, clear);
    if (!clear.front()) return false;
    mode = roadmap::LabelMode::transfer(type, move.grasp);
  }
  if (!poses.empty()) {
    const auto [lowest, highest] = std::minmax_element(poses.begin(), poses.end());
    const std::vector<PoseId> hit = labels_->motionLabels(qa, qb, mode, *lowest, *highest + 1);
    for (PoseId p : poses)
      if (std::binary_search(hit.begin(), hit.end(), p)) return false;
  }
  // Last, as it costs the most: the validator's replay of the links and the held object.
  return armWorld_->exactMotionValid(qa, qb, held);
}

VertexId ArmSpace::vertexAt(const Eigen::VectorXd& q) {
  const roadmap::LabeledGraph& graph = roadmap_->graph;
  auto hashOf = [](const Eigen::Ref<const Eigen::VectorXd>& c) {
    std::size_t h = static_cast<std::size_t>(c.size());
    for (Eigen::Index i = 0; i < c.size(); ++i)
      h ^= std::hash<double>{}(c[i]) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    return h;
  };
  for (; indexedVertices_ < graph.vertexCount(); ++indexedVertices_) {
    const auto v = static_cast<VertexId>(indexedVertices_);
    vertexByConfiguration_.emplace(hashOf(graph.configuration(v)), v);
  }
  const auto [first, last] = vertexByConfiguration_.equal_range(hashOf(q));
  for (auto it = first; it != last; ++it)
    if (graph.configuration(it->second) == q) return it->second;
  return kInvalidId;
}

PoseId ArmSpace::addPose(TypeId type, const Eigen::Isometry3d& X_WO) {
  const std::size_t before = poseCount();
  const PoseId id = arm::addRoadmapPose(*roadmap_, *armWorld_, options_, type, X_WO);
  if (poseCount() != before) {
    updateReachable();
    answers_.clear();
  }
  return id;
}

Instance ArmSpace::instance(const world::Problem& problem) {
  const std::string source = problem.source.empty() ? "problem" : problem.source;
  const world::Scene& mine = scene();
  if (!problem.scene || problem.scene->types.size() != mine.types.size())
    throw Error(ErrorKind::Mismatch, source,
                "the problem's scene has other object types than this environment");
  for (std::size_t t = 0; t < mine.types.size(); ++t)
    if (problem.scene->types[t].name != mine.types[t].name)
      throw Error(ErrorKind::Mismatch, source,
                  "object type " + std::to_string(t) + " is '" + problem.scene->types[t].name +
                      "' in the problem, '" + mine.types[t].name + "' here");
  Instance out;
  std::vector<PoseId> start, goal;
  for (std::size_t i = 0; i < problem.objects.size(); ++i) {
    const world::ProblemObject& o = problem.objects[i];
    // Named as the world layer names problem fields: objects[i].start ('name').
    auto add = [&](const Eigen::Isometry3d& X_WO, const char* which) {
      const std::string what =
          "objects[" + std::to_string(i) + "]." + which + " ('" + o.name + "')";
      PoseId id;
      try {
        id = addPose(o.type, X_WO);
      } catch (const Error& e) {
        throw Error(e.kind(), source, what + ": " + e.reason());
      }
      if (!poseReachable_[static_cast<std::size_t>(id)])
        throw Error(ErrorKind::Unreachable, source,
                    what + ": no grasp of this pose is joined to the roadmap's home");
      return id;
    };
    out.objectTypes.push_back(o.type);
    start.push_back(add(o.start, "start"));
    goal.push_back(add(o.goal, "goal"));
  }
  out.start = Arrangement(std::move(start));
  out.goal = Arrangement(std::move(goal));
  return out;
}

void ArmSpace::setLabelCache(std::optional<arm::RoadmapCache> cache) {
  cache_ = std::move(cache);
  baseEdges_ = roadmap_->graph.edgeCount();
  basePoses_ = static_cast<PoseId>(roadmap_->pool.size());
  baseModes_ = labels_->usedModes();
}

std::size_t ArmSpace::saveLabels() const {
  if (!cache_) return 0;
  return cache_->saveLabels(*labels_, baseEdges_, basePoses_);
}

std::size_t ArmSpace::loadLabels() {
  if (!cache_) return 0;
  return cache_->loadLabels(*labels_, baseEdges_, basePoses_);
}

bool ArmSpace::environmentLabelled() const {
  for (const roadmap::LabelMode& mode : baseModes_)
    if (!labels_->covers(mode, baseEdges_, basePoses_)) return false;
  return true;
}

bool ArmSpace::posesAdded() const {
  return roadmap_->pool.size() != static_cast<std::size_t>(basePoses_) ||
         roadmap_->graph.edgeCount() != baseEdges_;
}

std::optional<arm::RoadmapCache> ArmSpace::addedPoseCache(const arm::ProgressLog& log) const {
  if (!cache_ || !posesAdded()) return std::nullopt;
  return arm::RoadmapCache(cache_->directory(),
                           arm::RoadmapCache::labelsKey(cache_->key(), roadmap_->pool, basePoses_),
                           log);
}

ArmSpace::PreparedLabels ArmSpace::prepareLabels(LabelPolicy policy, const arm::ProgressLog& log) {
  const auto started = std::chrono::steady_clock::now();
  // Labelling the added poses costs what labelling the environment's did, times their share:
  // beyond as many as the environment has, the searches label what they reach, within their
  // time limit (a problem of 500 objects spent 52 s labelling before a 5 s search).
  const bool fewAdded = roadmap_->pool.size() <= 2 * static_cast<std::size_t>(basePoses_);
  if (policy == LabelPolicy::Automatic)
    policy = environmentLabelled() && fewAdded ? LabelPolicy::AddedPoses : LabelPolicy::OnRequest;
  const PreparedLabels out = labelPoses(policy, log);
  if (policy == LabelPolicy::OnRequest)
    setLazyLabelLimit(std::max<std::size_t>(1, roadmap_->graph.edgeCount() / kLazyLabelShare), log);
  info_.seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return out;
}

ArmSpace::PreparedLabels ArmSpace::labelPoses(LabelPolicy policy, const arm::ProgressLog& log) {
  PreparedLabels out;
  out.policy = policy;
  const std::size_t edges = roadmap_->graph.edgeCount();
  const auto poses = static_cast<PoseId>(roadmap_->pool.size());
  // Whether the environment's labels are all known, as far as this pass is concerned.
  const bool environmentDone = policy != LabelPolicy::Everything || environmentLabelled();
  if (!posesAdded() && environmentDone) return out;
  const std::optional<arm::RoadmapCache> added = addedPoseCache(log);
  if (added) out.loaded = added->loadAddedLabels(*labels_, baseEdges_, basePoses_, edges, poses);
  if (policy == LabelPolicy::OnRequest) return out;
  // The base edges' cached labels are extended to the added poses; the edges the added poses
  // brought are labelled whole (the searches around those poses use them). Base edges never
  // labelled stay lazy, as the environment is, unless the environment is labelled too: then
  // each edge is walked once for the environment's poses and the added ones together.
  const bool everything = policy == LabelPolicy::Everything;
  out.computed = labels_->precompute(true, options_.threads, everything ? log : nullptr,
                                     everything ? 0 : baseEdges_);
  if (!environmentDone) out.environmentSaved = saveLabels();
  if (added && out.computed > 0)
    added->saveAddedLabels(*labels_, baseEdges_, basePoses_, edges, poses);
  return out;
}

std::size_t ArmSpace::saveComputedLabels(const arm::ProgressLog& log) {
  if (!cache_) return 0;
  // Another solve of this scene may have saved labels since this one loaded the files: written
  // whole, they keep those only if they are read back first.
  constexpr auto merge = arm::RoadmapCache::Merge::MissingOnly;
  const std::size_t edges = roadmap_->graph.edgeCount();
  const auto poses = static_cast<PoseId>(roadmap_->pool.size());
  const std::optional<arm::RoadmapCache> added = addedPoseCache(log);
  cache_->loadLabels(*labels_, baseEdges_, basePoses_, merge);
  if (added) added->loadAddedLabels(*labels_, baseEdges_, basePoses_, edges, poses, merge);
  const std::size_t saved = saveLabels();
  if (added) added->saveAddedLabels(*labels_, baseEdges_, basePoses_, edges, poses);
  return saved;
}

}  // namespace rearrange
