#pragma once
/// @file
/// FMRS: the fast monotone rearrangement solver (constraint graph over MCR paths).
///
/// @par Short description
/// Alg. 2: for every object o not at its target, an MCR query from its current pose to its
/// target, with soft set the current and target poses of the other moving objects and the poses
/// of the objects that stay (those already at their target) as hard obstacles. The constraint
/// graph of these paths (ConstraintGraph, Definition 1) gives the order: if it is acyclic the MCR
/// moves are executed in topological order, with no search.
/// Otherwise Alg. 4 decouples: the strongly connected components are visited in the topological
/// order of the condensation; a single object moves along its MCR path if the moves before left
/// that free, else it gets a feasible query against the current poses of all others; a coupled
/// component is solved recursively by Alg. 2 and 4 on its objects alone, every other object held
/// where it currently is (fewer constraints than before, so other MCR paths and a different graph
/// may result). A component that is the whole problem of its call cannot be decoupled further:
/// standalone fmRS (partial false) leaves it where it is, as the paper does, so it fails on a
/// cycle. The result is complete iff every object reaches its target.
///
/// @par Progress rule (partial mode only; not in the paper)
/// The paper's partial fmRS also does nothing on such a component, so a Bi-RRT extension whose
/// whole problem is one cycle adds no node and the trees stall (on the shelf most extensions
/// did). In partial mode that component is therefore broken up, using the MCR paths Π of its
/// call (they are current: nothing in the call has moved):
///  1. every object whose target lies on no other object's Π and whose feasible move to its
///     target exists (against the current poses of all others) moves there, repeated while one
///     does;
///  2. else one object is parked: the candidates are the objects not parked before in this
///     call of extend, those of a minimum feedback vertex set of the component's constraint
///     graph first (parking them all leaves the rest in one order:
///     ConstraintGraph::minimumFeedbackVertexSet()), then those whose current pose lies on the
///     most other Π (leaving removes those constraint-graph edges), then by id; the first that has a feasible move to one of
///     the `parkingPoses` poses nearest it (then by id) among the reachable poses of its type
///     that overlap no current or target pose of any object and that no other Π touches, moves
///     there;
///  3. else as 1. for the objects whose target does lie on another Π (a placement that may block
///     others, better than no progress).
/// If anything moved, Alg. 2 and 4 (and this rule) continue on the component's objects not yet
/// at their target. Every object is parked at most once per extend and a placed object stays,
/// so this ends; every choice is deterministic.
/// One unit of work is counted per query (MCR or feasible). The MCR strategy (greedy or exact) is
/// an option, greedy by default.
///
/// @par External documentation
/// A. Krontiris, K. E. Bekris, "Efficiently Solving General Rearrangement Tasks: A Fast Extension
/// Primitive for an Incremental Sampling-Based Planner", ICRA 2016: Alg. 2 (fmRS) and Alg. 4
/// (partial fmRS); MCR after K. Hauser, "The Minimum Constraint Removal Problem with Robotics
/// Applications", WAFR 2012.

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/primitives/buffer_poses.hpp"
#include "rearrange/primitives/constraint_graph.hpp"
#include "rearrange/primitives/move_check.hpp"
#include "rearrange/primitives/primitive.hpp"

namespace rearrange {

/// @brief Settings of FMRS: the MCR strategy of its queries and the progress rule's budget.
struct FmrsOptions {
  /// How the MCR queries of Alg. 2 treat label sets: Greedy or Exact (mcr::Strategy).
  mcr::Strategy mcr = mcr::Strategy::Greedy;
  /// Partial mode's progress rule: the free poses tried (nearest first) for parking an object.
  std::size_t parkingPoses = 8;
};

/// What the last FMRS::extend found besides its moves.
struct FmrsReport {
  /// Coupled components (cycles) of the top-level constraint graph, in execution order, each
  /// sorted by object id. Empty if that graph was acyclic.
  std::vector<std::vector<ObjectId>> coupledComponents;
  /// Objects not at their target in the reached arrangement, ascending.
  std::vector<ObjectId> notPlaced;
  /// Objects the progress rule (partial mode) parked at an intermediate pose, in move order.
  std::vector<ObjectId> parked;
};

/// @brief The fast monotone rearrangement solver (Alg. 2 and 4): one MCR query per object not at
/// its target, the constraint graph of their paths, and its components executed in topological
/// order, coupled ones by recursion; in partial mode a single coupled component still makes
/// progress (the file comment). Standalone, a call with every object in one cycle fails, as the
/// paper defines it.
class FMRS : public Primitive {
 public:
  /// The space must outlive this primitive.
  explicit FMRS(ManipulationSpace& space, FmrsOptions options = {})
      : space_(space), options_(options) {}

  std::string name() const override { return "fmrs"; }

  /// @throws Error (InvalidArgument) if `from` and `to` differ in size.
  /// @throws std::logic_error if the space returns an infeasible move, or if an MCR move is blocked
  /// where the acyclic constraint graph says it is free (inconsistent labels in the space).
  ExtendResult extendWithin(const Arrangement& from, const Arrangement& to, bool partial,
                            const Termination& termination, std::size_t maxMoves) override {
    requireSameSize(from, to, "FMRS::extend");
    Run run(from, to, termination, partial, maxMoves);
    report_ = FmrsReport{};
    solve(run, from.differingObjects(to), true);
    ExtendResult out = run.result(from, partial);
    report_.notPlaced = out.reached.differingObjects(to);
    return out;
  }

  /// The report of the last extend call.
  const FmrsReport& lastReport() const { return report_; }

  /// Alg. 2's MCR query for `object` among the moving `objects` (ascending): from its current
  /// pose to its target, the objects not in `objects` (they stay put) hard, the current and
  /// target poses of the other moving objects soft; searched with `strategy`.
  static MoveQuery mcrQuery(ObjectId object, const std::vector<ObjectId>& objects,
                            const Arrangement& current, const Arrangement& target,
                            mcr::Strategy strategy = mcr::Strategy::Greedy) {
    const std::vector<bool> moving = membership(objects, current.size());
    MoveQuery query;
    query.strategy = strategy;
    query.object = object;
    query.from = current[object];
    query.to = target[object];
    for (ObjectId o = 0; o < static_cast<ObjectId>(current.size()); ++o)
      if (!moving[o]) query.hard.push_back(current[o]);
    for (ObjectId other : objects) {
      if (other == object) continue;
      query.soft.push_back(current[other]);
      query.soft.push_back(target[other]);
    }
    return query;
  }

  /// Definition 1 over the MCR moves `paths` of `objects` (paths[i] for objects[i]; one not
  /// found constrains nothing), `current` and `target` the arrangements they run between.
  static ConstraintGraph constraintGraph(const std::vector<ObjectId>& objects,
                                         const std::vector<MoveResult>& paths,
                                         const Arrangement& current, const Arrangement& target) {
    std::vector<std::vector<PoseId>> labels(objects.size());
    for (std::size_t i = 0; i < objects.size(); ++i)
      if (paths[i].found) labels[i] = paths[i].labels;
    return ConstraintGraph::fromLabels(objects, labels, current, target);
  }

 private:
  struct Run : ExtendRun {
    Run(const Arrangement& from, const Arrangement& to, const Termination& termination,
        bool partialMode, std::size_t maxMoves)
        : ExtendRun(from, to, termination, maxMoves),
          partial(partialMode),
          parked(from.size(), false) {}
    bool partial;
    std::vector<bool> parked;  ///< objects the progress rule has parked, by id
  };

  // Alg. 2 and Alg. 4 on `objects` (all away from their targets); every other object stays put.
  void solve(Run& run, const std::vector<ObjectId>& objects, bool top) {
    if (objects.empty()) return;
    const std::vector<bool> moving = membership(objects, run.current.size());

    // Alg. 2 lines 1-2: one MCR move per object.
    std::vector<MoveResult> paths(objects.size());
    bool allFound = true;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const ObjectId o = objects[i];
      if (!run.startQuery()) return;
      if (!targetClear(run, o, moving)) {
        allFound = false;
        continue;
      }
      paths[i] = space_.findMove(mcrQuery(o, objects, run.current, run.target, options_.mcr),
                                 run.termination);
      countQuery(run.counters, paths[i]);
      allFound = allFound && paths[i].found;
    }

    // Alg. 2 lines 3-12: constraint graph; an acyclic one is executed in topological order.
    const ConstraintGraph graph = constraintGraph(objects, paths, run.current, run.target);
    const std::vector<std::vector<ObjectId>> components = graph.components();
    if (top) {
      for (std::vector<ObjectId> c : components) {
        if (c.size() < 2) continue;
        std::sort(c.begin(), c.end());
        report_.coupledComponents.push_back(std::move(c));
      }
    }
    auto indexOf = [&](ObjectId o) {
      return static_cast<std::size_t>(std::find(objects.begin(), objects.end(), o) -
                                      objects.begin());
    };
    if (allFound && components.size() == objects.size()) {
      for (const std::vector<ObjectId>& c : components) {
        const std::size_t i = indexOf(c.front());
        requireFeasibleIn(space_, paths[i].move, run.current, "FMRS (acyclic constraint graph)");
        run.apply(std::move(paths[i].move));
      }
      return;
    }

    // Alg. 4: components in topological order of the condensation.
    for (const std::vector<ObjectId>& c : components) {
      if (c.size() == 1) {
        // Its MCR path, if what moved before left it free (checked on the cached labels),
        // saves the feasible query.
        MoveResult& path = paths[indexOf(c.front())];
        if (path.found && isFeasibleIn(space_, path.move, run.current)) {
          run.apply(std::move(path.move));
          continue;
        }
        if (!run.startQuery()) return;
        MoveResult r = feasibleMoveIn(space_, run.current, c.front(), run.target[c.front()],
                                      run.termination, run.counters);
        if (r.found) run.apply(std::move(r.move));
      } else if (c.size() < objects.size()) {
        solve(run, c, false);
        if (run.stopped) return;
      } else if (run.partial) {
        makeProgress(run, objects, paths);
      }
    }
  }

  // The progress rule (file comment) on `objects`, one coupled component whose MCR paths are
  // `paths`; then Alg. 2 and 4 again on those of them not at their target.
  void makeProgress(Run& run, const std::vector<ObjectId>& objects,
                    const std::vector<MoveResult>& paths) {
    const std::size_t before = run.moves.size();
    place(run, objects, paths, false);
    if (run.moves.size() == before && !run.stopped) park(run, objects, paths);
    if (run.moves.size() == before && !run.stopped) place(run, objects, paths, true);
    if (run.moves.size() == before || run.stopped) return;
    std::vector<ObjectId> remaining;
    for (ObjectId o : objects)
      if (run.current[o] != run.target[o]) remaining.push_back(o);
    solve(run, remaining, false);
  }

  // Steps 1 and 3: feasible moves to the target of the objects whose target lies (`onPaths`) or
  // does not lie on another object's MCR path, repeated while one moves.
  void place(Run& run, const std::vector<ObjectId>& objects, const std::vector<MoveResult>& paths,
             bool onPaths) {
    for (bool moved = true; moved;) {
      moved = false;
      for (std::size_t i = 0; i < objects.size(); ++i) {
        const ObjectId o = objects[i];
        if (run.current[o] == run.target[o] || onOtherPath(run.target[o], i, paths) != onPaths)
          continue;
        if (!run.startQuery()) return;
        MoveResult r =
            feasibleMoveIn(space_, run.current, o, run.target[o], run.termination, run.counters);
        if (r.found) {
          run.apply(std::move(r.move));
          moved = true;
        }
      }
    }
  }

  // Step 2: parks one object (see the file comment); does nothing if none can be.
  void park(Run& run, const std::vector<ObjectId>& objects, const std::vector<MoveResult>& paths) {
    BufferPoses buffers(space_, objects, run.current, paths);
    std::vector<std::size_t> blocked(objects.size(), 0);  // other paths over each current pose
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      for (std::size_t j = 0; j < objects.size(); ++j)
        blocked[i] += j != i && onPath(run.current[objects[i]], paths[j]);
      if (!run.parked[objects[i]]) candidates.push_back(i);
    }
    // The objects whose parking leaves the rest in one order: a minimum feedback vertex set.
    const std::vector<ObjectId> breakers =
        constraintGraph(objects, paths, run.current, run.target)
            .minimumFeedbackVertexSet(kFeedbackChecks)
            .objects;
    const auto breaks = [&](std::size_t i) {
      return std::binary_search(breakers.begin(), breakers.end(), objects[i]);
    };
    std::stable_sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) {
      return std::make_pair(breaks(a), blocked[a]) > std::make_pair(breaks(b), blocked[b]);
    });
    for (std::size_t i : candidates) {
      const ObjectId o = objects[i];
      std::vector<PoseId> othersTouch;
      for (std::size_t j = 0; j < objects.size(); ++j)
        if (j != i) othersTouch.insert(othersTouch.end(), buffers.touched(j).begin(),
                                       buffers.touched(j).end());
      std::sort(othersTouch.begin(), othersTouch.end());
      for (PoseId pose : buffers.nearest(run.current[o], run.current, run.target.poses(),
                                         othersTouch,
                                         std::vector<bool>(objects.size(), false),
                                         options_.parkingPoses)) {
        if (!run.startQuery()) return;
        MoveResult r = feasibleMoveIn(space_, run.current, o, pose, run.termination, run.counters);
        if (!r.found) continue;
        run.apply(std::move(r.move));
        run.parked[o] = true;
        report_.parked.push_back(o);
        return;
      }
    }
  }

  // True iff `pose` is a label of the MCR path of some object other than objects[i].
  static bool onOtherPath(PoseId pose, std::size_t i, const std::vector<MoveResult>& paths) {
    for (std::size_t j = 0; j < paths.size(); ++j)
      if (j != i && onPath(pose, paths[j])) return true;
    return false;
  }

  // True iff `pose` is a label of `path` (labels are sorted).
  static bool onPath(PoseId pose, const MoveResult& path) {
    return path.found && std::binary_search(path.labels.begin(), path.labels.end(), pose);
  }

  // True iff the target of `o` overlaps none of the objects that stay put.
  bool targetClear(const Run& run, ObjectId o, const std::vector<bool>& moving) const {
    for (ObjectId other = 0; other < static_cast<ObjectId>(run.current.size()); ++other)
      if (!moving[other] && space_.posesOverlap(run.target[o], run.current[other])) return false;
    return true;
  }

  static std::vector<bool> membership(const std::vector<ObjectId>& objects, std::size_t n) {
    std::vector<bool> in(n, false);
    for (ObjectId o : objects) in[o] = true;
    return in;
  }

  // Subset checks of the feedback vertex set of a parking choice: exact for the cycles of up to
  // about 20 objects that parking meets, a bound on its cost beyond.
  static constexpr std::uint64_t kFeedbackChecks = 1u << 16;

  ManipulationSpace& space_;
  FmrsOptions options_;
  FmrsReport report_;
};

}  // namespace rearrange
