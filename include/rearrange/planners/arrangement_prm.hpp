#pragma once
/// @file
/// ArrangementPRM: a probabilistic roadmap over arrangements whose edges are complete
/// rearrangement primitive calls.
///
/// @par Short description
/// αI and αF are the first nodes. Each iteration samples a new arrangement (ArrangementSampler;
/// one equal to a node is skipped), adds it, and tries to connect it to its k nearest nodes
/// (arrangement distance), nearest first, with the complete primitive; a neighbour already in
/// the new node's component is skipped. Components are tracked by union-find; once αI and αF
/// share one, the plan is the fewest-moves path between them, post-processed unless disabled.
/// Adding αF tries αI directly. One unit of work is counted per iteration, besides the
/// primitives' own.
///
/// @par External documentation
/// A. Krontiris, K. E. Bekris, "Efficiently Solving General Rearrangement Tasks: A Fast Extension
/// Primitive for an Incremental Sampling-Based Planner", ICRA 2016: the PRM(mRS) and PRM(fmRS)
/// methods of Sec. V; after A. Krontiris, R. Shome, A. Dobson, A. Kimmel, K. E. Bekris,
/// "Rearranging Similar Objects with a Manipulator using Pebble Graphs", Humanoids 2014, and
/// L. E. Kavraki, P. Svestka, J.-C. Latombe, M. H. Overmars, "Probabilistic Roadmaps for Path
/// Planning in High-Dimensional Configuration Spaces", IEEE T-RA 1996.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/core/error.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/planners/arrangement_distance.hpp"
#include "rearrange/planners/arrangement_graph.hpp"
#include "rearrange/planners/arrangement_sampler.hpp"
#include "rearrange/planners/nearest_neighbors.hpp"
#include "rearrange/planners/planner_support.hpp"
#include "rearrange/planners/task_planner.hpp"
#include "rearrange/primitives/primitive.hpp"

namespace rearrange {

/// Parameters of ArrangementPRM.
struct ArrangementPRMOptions {
  std::size_t neighbors = 5;  ///< k: connection attempts per new node
  ArrangementSamplerOptions sampler;
  bool postProcess = true;  ///< shorten the plan with postProcessPlan
};

/// @brief PRM over arrangements: samples arrangements and joins each to its nearest ones with the
/// complete primitive until the start and the goal share a component.
class ArrangementPRM : public TaskPlanner {
 public:
  /// The space and the primitive must outlive the planner. Every solve draws from an Rng seeded
  /// with `seed`, so a solve with a work-capped termination is reproducible.
  /// @throws Error (InvalidArgument) if options.neighbors is 0.
  ArrangementPRM(ManipulationSpace& space, Primitive& primitive, std::uint64_t seed,
                 ArrangementPRMOptions options = {})
      : space_(space),
        primitive_(primitive),
        seed_(seed),
        options_(options),
        nearest_(distance(space)) {
    if (options.neighbors == 0)
      throw Error(ErrorKind::InvalidArgument, "neighbors", "must be at least 1");
  }

  std::string name() const override { return "prm-" + primitive_.name(); }

  /// @throws Error (Mismatch) if start or goal does not have one pose per object; Error
  /// (InvalidArgument) for bad sampler options.
  /// @throws std::logic_error if the plan's moves do not chain from start to goal (a primitive's
  /// bookkeeping bug; the motions themselves are for the plan validator to check).
  PlannerStatus solve(const Instance& instance, const Termination& termination) override {
    clear();
    if (const auto bad = checkEndpoints(space_, instance)) return *bad;
    const ArrangementSampler sampler(space_, instance, options_.sampler);
    Rng rng(seed_);
    if (instance.start == instance.goal) return PlannerStatus::ExactSolution;
    const NodeId start = addAndConnect(instance.start, termination);
    const NodeId goal = addAndConnect(instance.goal, termination);
    while (!graph_.connected(start, goal)) {
      if (termination.shouldStop()) return PlannerStatus::Timeout;
      termination.count();
      ++data_.iterations;
      const std::optional<Arrangement> sample = sampler.sample(rng);
      if (!sample || graph_.find(*sample)) continue;
      addAndConnect(*sample, termination);
    }
    plan_ = finishPlan(space_, instance, graph_.shortestMoves(start, goal), options_.postProcess,
                       termination, data_, "ArrangementPRM");
    return PlannerStatus::ExactSolution;
  }

  void clear() override {
    graph_.clear();
    nearest_.clear();
    plan_ = Plan{};
    data_ = PlannerData{};
  }
  const Plan& plan() const override { return plan_; }
  PlannerData data() const override {
    PlannerData d = data_;
    d.startTreeSize = graph_.size();
    return d;
  }

 private:
  using NodeId = ArrangementGraph::NodeId;

  static NearestNeighbors::Distance distance(const ManipulationSpace& space) {
    const ManipulationSpace* s = &space;
    return
        [s](const Arrangement& a, const Arrangement& b) { return arrangementDistance(*s, a, b); };
  }

  // Adds `a` as a node and tries to connect it to its nearest nodes; returns its node.
  NodeId addAndConnect(const Arrangement& a, const Termination& termination) {
    const NodeId n = graph_.insert(a).first;
    for (std::size_t m : nearest_.nearestK(a, options_.neighbors)) {
      if (graph_.connected(n, m)) continue;
      if (termination.shouldStop()) break;
      const ExtendResult r =
          timedExtend(primitive_, a, graph_.arrangement(m), false, termination, data_);
      if (r.complete) graph_.addEdge(n, m, r.moves);
    }
    nearest_.add(n, a);
    return n;
  }

  ManipulationSpace& space_;
  Primitive& primitive_;
  std::uint64_t seed_;
  ArrangementPRMOptions options_;
  ArrangementGraph graph_;
  NearestNeighbors nearest_;
  Plan plan_;
  PlannerData data_;
};

}  // namespace rearrange
