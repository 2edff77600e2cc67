#pragma once
/// @file
/// BiRRT: bidirectional rapidly-exploring random trees over arrangements, extended by a partial
/// rearrangement primitive.
///
/// @par Short description
/// First a direct partial call of the primitive from αI towards αF (solved if it reaches αF; its
/// reached arrangement joins the start tree otherwise). Then each iteration samples an
/// arrangement α_rand (ArrangementSampler), extends the start-tree node nearest to it
/// (arrangement distance) towards α_rand with the partial primitive, adds the reached
/// arrangement α_p to the start tree, then extends the goal-tree node nearest to α_p towards α_p
/// and adds what it reaches to the goal tree. The trees are connected when that extension reaches
/// α_p exactly (or, more generally, when an arrangement is in both trees). There is no step
/// size, the trees never swap roles, and an arrangement equal to an existing node reuses it. The
/// plan is the fewest-moves path through both trees, goal-tree edges run backwards with
/// Move::reversed(); it is then post-processed (plan_postprocess.hpp) unless disabled.
/// Probabilistically complete with any of the primitives (Theorem 1 of the reference).
/// One unit of work is counted per iteration, besides the primitives' own.
///
/// @par External documentation
/// A. Krontiris, K. E. Bekris, "Efficiently Solving General Rearrangement Tasks: A Fast Extension
/// Primitive for an Incremental Sampling-Based Planner", ICRA 2016: Alg. 3; after
/// J. J. Kuffner, S. M. LaValle, "RRT-Connect: An Efficient Approach to Single-Query Path
/// Planning", ICRA 2000.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/core/rng.hpp"
#include "rearrange/planners/arrangement_distance.hpp"
#include "rearrange/planners/arrangement_graph.hpp"
#include "rearrange/planners/arrangement_sampler.hpp"
#include "rearrange/planners/nearest_neighbors.hpp"
#include "rearrange/planners/planner_support.hpp"
#include "rearrange/planners/task_planner.hpp"
#include "rearrange/primitives/primitive.hpp"

namespace rearrange {

/// Parameters of BiRRT.
struct BiRRTOptions {
  ArrangementSamplerOptions sampler;
  bool postProcess = true;  ///< shorten the plan with postProcessPlan
};

/// @brief Bi-RRT over arrangements (the paper's Alg. 3), extending both trees with a partial
/// primitive (mRS, fmRS or pick-and-place).
class BiRRT : public TaskPlanner {
 public:
  /// The space and the primitive must outlive the planner. Every solve draws from an Rng seeded
  /// with `seed`, so a solve with a work-capped termination is reproducible.
  BiRRT(ManipulationSpace& space, Primitive& primitive, std::uint64_t seed,
        BiRRTOptions options = {})
      : space_(space),
        primitive_(primitive),
        seed_(seed),
        options_(options),
        startTree_{NearestNeighbors(distance()), {}},
        goalTree_{NearestNeighbors(distance()), {}} {}

  std::string name() const override { return "birrt-" + primitive_.name(); }

  /// @throws Error (Mismatch) if start or goal does not have one pose per object; Error
  /// (InvalidArgument) for bad sampler options.
  /// @throws std::logic_error if the plan's moves do not chain from start to goal (a primitive's
  /// bookkeeping bug; the motions themselves are for the plan validator to check).
  PlannerStatus solve(const Instance& instance, const Termination& termination) override {
    clear();
    if (const auto bad = checkEndpoints(space_, instance)) return *bad;
    const ArrangementSampler sampler(space_, instance, options_.sampler);
    Rng rng(seed_);
    const NodeId start = add(instance.start, startTree_);
    const NodeId goal = add(instance.goal, goalTree_);
    if (start == goal) return finish(instance, start, goal, termination);

    const ExtendResult first =
        timedExtend(primitive_, instance.start, instance.goal, true, termination, data_);
    extendTree(start, first, startTree_);
    while (!graph_.connected(start, goal)) {
      if (termination.shouldStop()) return PlannerStatus::Timeout;
      termination.count();
      ++data_.iterations;
      const std::optional<Arrangement> target = sampler.sample(rng);
      if (!target) continue;
      const NodeId nearStart = startTree_.nearest.nearest(*target);
      const NodeId reached = extendTree(
          nearStart,
          timedExtend(primitive_, graph_.arrangement(nearStart), *target, true, termination, data_),
          startTree_);
      if (graph_.connected(start, goal)) break;
      const Arrangement towards = graph_.arrangement(reached);
      const NodeId nearGoal = goalTree_.nearest.nearest(towards);
      extendTree(
          nearGoal,
          timedExtend(primitive_, graph_.arrangement(nearGoal), towards, true, termination, data_),
          goalTree_);
    }
    return finish(instance, start, goal, termination);
  }

  void clear() override {
    graph_.clear();
    for (Tree* t : {&startTree_, &goalTree_}) {
      t->nearest.clear();
      t->member.clear();
    }
    plan_ = Plan{};
    data_ = PlannerData{};
  }
  const Plan& plan() const override { return plan_; }
  PlannerData data() const override {
    PlannerData d = data_;
    d.startTreeSize = startTree_.nearest.size();
    d.goalTreeSize = goalTree_.nearest.size();
    return d;
  }

 private:
  using NodeId = ArrangementGraph::NodeId;

  struct Tree {
    NearestNeighbors nearest;  ///< the tree's nodes, for nearest-node queries
    std::vector<bool> member;  ///< membership of each graph node
  };

  NearestNeighbors::Distance distance() const {
    const ManipulationSpace* space = &space_;
    return [space](const Arrangement& a, const Arrangement& b) {
      return arrangementDistance(*space, a, b);
    };
  }

  // The node of `a`, added to `tree` if it is not in it yet.
  NodeId add(const Arrangement& a, Tree& tree) {
    const NodeId n = graph_.insert(a).first;
    if (tree.member.size() <= n) tree.member.resize(n + 1, false);
    if (!tree.member[n]) {
      tree.member[n] = true;
      tree.nearest.add(n, a);
    }
    return n;
  }

  // Adds the arrangement `r` reached from node `from` to `tree`, with its edge; returns its node.
  NodeId extendTree(NodeId from, const ExtendResult& r, Tree& tree) {
    const NodeId to = add(r.reached, tree);
    if (!r.moves.empty()) graph_.addEdge(from, to, r.moves);
    return to;
  }

  PlannerStatus finish(const Instance& instance, NodeId start, NodeId goal,
                       const Termination& termination) {
    plan_ = finishPlan(space_, instance, graph_.shortestMoves(start, goal), options_.postProcess,
                       termination, data_, "BiRRT");
    return PlannerStatus::ExactSolution;
  }

  ManipulationSpace& space_;
  Primitive& primitive_;
  std::uint64_t seed_;
  BiRRTOptions options_;
  ArrangementGraph graph_;
  Tree startTree_;
  Tree goalTree_;
  Plan plan_;
  PlannerData data_;
};

}  // namespace rearrange
