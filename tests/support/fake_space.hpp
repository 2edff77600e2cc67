#pragma once
/// @file
/// FakeSpace: a ManipulationSpace whose moves and labels come from a table, so tests can build
/// exact situations (the paper's Fig. 2 and Fig. 3) without geometry. For each (object, a, b) the
/// table holds candidate paths, each with its label set (the poses it collides with) and a length;
/// a path from a to b is also a path from b to a with the same labels. Pairs without a table entry
/// are answered by an optional rule. A move's grasp is the index of its candidate path.

#include <Eigen/Core>
#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include "rearrange/core/instance.hpp"
#include "rearrange/space/manipulation_space.hpp"

namespace rearrange::testing {

class FakeSpace : public ManipulationSpace {
 public:
  struct Path {
    std::vector<PoseId> labels;
    double length = 1.0;
  };
  /// Candidate paths of `object` between poses a < b.
  using Rule = std::function<std::vector<Path>(ObjectId object, PoseId a, PoseId b)>;

  PoseId addPose(double x, double y, TypeId type = 0) {
    const PoseId id = static_cast<PoseId>(positions_.size());
    positions_.emplace_back(x, y);
    types_.push_back(type);
    if (byType_.size() <= static_cast<std::size_t>(type)) byType_.resize(type + 1);
    byType_[type].push_back(id);
    return id;
  }
  void setOverlap(PoseId a, PoseId b) { overlaps_.insert({std::min(a, b), std::max(a, b)}); }
  void addPath(ObjectId object, PoseId a, PoseId b, std::vector<PoseId> labels,
               double length = 1.0) {
    std::sort(labels.begin(), labels.end());
    table_[key(object, a, b)].push_back(Path{std::move(labels), length});
  }
  void setRule(Rule rule) { rule_ = std::move(rule); }

  std::size_t feasibleCalls() const { return feasibleCalls_; }
  std::size_t mcrCalls() const { return mcrCalls_; }
  /// The strategy of the last MCR (not feasible) query.
  mcr::Strategy lastMcrStrategy() const { return lastMcrStrategy_; }

  std::size_t poseCount() const override { return positions_.size(); }
  TypeId poseType(PoseId pose) const override { return types_.at(pose); }
  const std::vector<PoseId>& reachablePoses(TypeId type) const override { return byType_.at(type); }
  bool posesOverlap(PoseId a, PoseId b) const override {
    return a == b || overlaps_.count({std::min(a, b), std::max(a, b)}) > 0;
  }
  double poseDistance(PoseId a, PoseId b) const override {
    return (positions_.at(a) - positions_.at(b)).norm();
  }
  Eigen::Vector2d posePosition(PoseId pose) const override { return positions_.at(pose); }

  MoveResult findMove(const MoveQuery& q, const Termination&) override {
    if (q.strategy == mcr::Strategy::Feasible) {
      ++feasibleCalls_;
      return best(q, {}, [](std::size_t, double) { return 0; });
    }
    ++mcrCalls_;
    lastMcrStrategy_ = q.strategy;
    return best(q, q.soft, [](std::size_t hits, double) { return hits; });
  }
  std::vector<PoseId> moveLabels(const Move& move, const std::vector<PoseId>& poses) override {
    const std::vector<Path> ps = paths(move.object, move.from, move.to);
    if (move.grasp < 0 || static_cast<std::size_t>(move.grasp) >= ps.size()) return poses;
    return intersect(ps[move.grasp].labels, poses);
  }
  /// The table has no motions between waypoints: none is known clear.
  bool motionClear(const Move&, bool, const Eigen::VectorXd&, const Eigen::VectorXd&,
                   const std::vector<PoseId>&) override {
    return false;
  }

  /// Independent replay: every move starts where its object is, ends on a pose no other object
  /// overlaps, and its path's labels miss every other object; the end is instance.goal.
  bool checkPlan(const Instance& instance, const Plan& plan) {
    Arrangement a = instance.start;
    for (const Move& m : plan.moves) {
      if (m.object < 0 || m.object >= static_cast<ObjectId>(a.size()) || a[m.object] != m.from)
        return false;
      const std::vector<Path> ps = paths(m.object, m.from, m.to);
      if (m.grasp < 0 || static_cast<std::size_t>(m.grasp) >= ps.size()) return false;
      for (ObjectId o = 0; o < static_cast<ObjectId>(a.size()); ++o) {
        if (o == m.object) continue;
        if (posesOverlap(a[o], m.to)) return false;
        if (std::binary_search(ps[m.grasp].labels.begin(), ps[m.grasp].labels.end(), a[o]))
          return false;
      }
      a[m.object] = m.to;
    }
    return a == instance.goal;
  }

 private:
  using Key = std::tuple<ObjectId, PoseId, PoseId>;
  static Key key(ObjectId o, PoseId a, PoseId b) { return {o, std::min(a, b), std::max(a, b)}; }

  std::vector<Path> paths(ObjectId o, PoseId a, PoseId b) const {
    const auto it = table_.find(key(o, a, b));
    if (it != table_.end()) return it->second;
    if (rule_) return rule_(o, std::min(a, b), std::max(a, b));
    return {};
  }

  static std::vector<PoseId> intersect(const std::vector<PoseId>& sortedLabels,
                                       std::vector<PoseId> poses) {
    std::sort(poses.begin(), poses.end());
    poses.erase(std::unique(poses.begin(), poses.end()), poses.end());
    std::vector<PoseId> out;
    std::set_intersection(sortedLabels.begin(), sortedLabels.end(), poses.begin(), poses.end(),
                          std::back_inserter(out));
    return out;
  }

  // The candidate avoiding q.hard with the least cost(|labels ∩ counted|), then length.
  template <typename Cost>
  MoveResult best(const MoveQuery& q, const std::vector<PoseId>& counted, Cost cost) const {
    MoveResult out;
    const std::vector<Path> ps = paths(q.object, q.from, q.to);
    std::size_t bestCost = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (!intersect(ps[i].labels, q.hard).empty()) continue;
      std::vector<PoseId> hits = intersect(ps[i].labels, counted);
      const std::size_t c = cost(hits.size(), ps[i].length);
      if (out.found && (c > bestCost || (c == bestCost && ps[i].length >= out.length))) continue;
      out.found = true;
      bestCost = c;
      out.length = ps[i].length;
      out.labels = std::move(hits);
      out.move.object = q.object;
      out.move.from = q.from;
      out.move.to = q.to;
      out.move.grasp = out.move.placeGrasp = static_cast<GraspId>(i);
      out.move.transfer = {positions_[q.from], positions_[q.to]};
    }
    out.counters.queries = 1;
    out.counters.nodesExpanded = ps.size();
    return out;
  }

  std::vector<Eigen::Vector2d> positions_;
  std::vector<TypeId> types_;
  std::vector<std::vector<PoseId>> byType_;
  std::set<std::pair<PoseId, PoseId>> overlaps_;
  std::map<Key, std::vector<Path>> table_;
  Rule rule_;
  std::size_t feasibleCalls_ = 0;
  std::size_t mcrCalls_ = 0;
  mcr::Strategy lastMcrStrategy_ = mcr::Strategy::Feasible;
};

}  // namespace rearrange::testing
