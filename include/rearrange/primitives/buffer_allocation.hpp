#pragma once
/// @file
/// BufferAllocation: the order first, buffers lazily (the method `buffer-alloc`).
///
/// @par Short description
/// One round, from the current arrangement: for every object not at its target fmRS's MCR
/// query (FMRS::mcrQuery: the objects that stay put hard, the current and target poses of the
/// other moving objects soft), its labels (an object on a pose overlapping the target counts as
/// touched), those of its first segment (reach) and last (retreat); bufferOrder() gives the
/// placement order of the least risk that sends the fewest objects to a buffer (or, with
/// BufferObjective::FewestAtOnce, the fewest at once). The order is then executed, buffers found
/// only when it needs them. Before an object o's turn, the objects its path touches where they
/// are now leave, and those on the reach of each (its MCR path of the round's first segment, if
/// it is still there), each once those on its own reach have gone: to its target if that lies on
/// no path still to come nor on o's and is reachable, else to a buffer (BufferPoses: a reachable
/// pose that overlaps nothing now and no target reached while it waits, off o's path, touching
/// the fewest paths still to come, nearest first; `bufferPoses` of them tried by feasible
/// queries), else to its target anyway if off o's path; if none is reachable, the objects on its
/// own way (its MCR path from where it is) leave first, once. Then o moves along its MCR path of
/// the round if it is still there and the path is free, else along a new MCR path from where it
/// is (the objects at their targets hard), those on it leaving first, else by a feasible query.
/// A move that cannot be made ends the round; a round that placed an object is followed by
/// another from the arrangement reached (new paths, a new order: the recovery when a buffer or a
/// move is missing). A round that placed nothing is followed by a rescue, at most one per object
/// of the call: the first object (by id) that reaches its target by an MCR path on which every
/// other object is soft, those on it (at their targets too) leaving first. So an object at its
/// target moves again only in a rescue, and the rounds end. With a move budget (extendWithin(),
/// the plan improvement's joins) the call gives up once the moves made and one per object away
/// from its target exceed it, and when a round's order does, each object it buffers moving
/// twice (a later round's other paths might need fewer buffers: the joins give those up for the
/// time saved). The result is complete iff every object reaches its target; in complete mode an incomplete result has no moves. Every choice is
/// deterministic; one unit of work is counted per query. Not in the ICRA 2016 paper: the later
/// literature's lazy buffer allocation, with the paper's MCR paths as the dependencies.
///
/// @par External documentation
/// K. Gao, D. Lau, B. Huang, K. E. Bekris, J. Yu, "Fast High-Quality Tabletop Rearrangement in
/// Bounded Workspace", ICRA 2022 (TRLB); R. Wang, K. Gao, J. Yu, K. E. Bekris, "Lazy
/// Rearrangement Planning in Confined Spaces", ICAPS 2022.

#include <string>
#include <utility>
#include <vector>

#include "rearrange/primitives/buffer_order.hpp"
#include "rearrange/primitives/buffer_poses.hpp"
#include "rearrange/primitives/fmrs.hpp"
#include "rearrange/primitives/move_check.hpp"
#include "rearrange/primitives/primitive.hpp"

namespace rearrange {

/// Settings of BufferAllocation.
struct BufferAllocationOptions {
  mcr::Strategy mcr = mcr::Strategy::Greedy;  ///< how its MCR queries treat label sets
  BufferObjective objective = BufferObjective::FewestMoves;  ///< what the order minimises
  std::size_t bufferPoses = 64;  ///< buffer poses tried (nearest first) per object to park
};

/// @brief Lazy buffer allocation over MCR dependencies (the file comment).
class BufferAllocation : public Primitive {
 public:
  /// The space must outlive this primitive.
  explicit BufferAllocation(ManipulationSpace& space, BufferAllocationOptions options = {})
      : space_(space), options_(options) {}

  std::string name() const override { return "buffer-alloc"; }

  /// @throws Error (InvalidArgument) if `from` and `to` differ in size.
  ExtendResult extendWithin(const Arrangement& from, const Arrangement& to, bool partial,
                            const Termination& termination, std::size_t maxMoves) override {
    requireSameSize(from, to, "BufferAllocation::extend");
    Run run(from, to, termination, maxMoves);
    std::size_t rescues = 0;
    for (std::vector<ObjectId> objects = from.differingObjects(to); !objects.empty();) {
      bool placed = round(run, objects);
      if (!placed && !run.stopped && !run.overBudget && rescues < from.size()) {
        ++rescues;
        placed = rescue(run, objects);
      }
      objects = run.current.differingObjects(to);
      if (!placed || run.stopped || run.overBudget) break;
    }
    return run.result(from, partial);
  }

 private:
  struct Run : ExtendRun {
    using ExtendRun::ExtendRun;
    bool rescuing = false;  ///< objects at their targets may be moved away (rescue())
  };

  // One round (the file comment) on `objects` (ascending, all away from their targets); true
  // iff it placed at least one of them at its target.
  bool round(Run& run, const std::vector<ObjectId>& objects) {
    std::vector<MoveResult> paths(objects.size());
    std::vector<PathLabels> labels(objects.size());
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (!run.startQuery()) return false;
      paths[i] = space_.findMove(
          FMRS::mcrQuery(objects[i], objects, run.current, run.target, options_.mcr),
          run.termination);
      countQuery(run.counters, paths[i]);
      if (!paths[i].found) continue;
      // Labels are collisions along the move; an object on an overlapping pose of the target
      // (the pose pool's test) blocks it as well.
      paths[i].labels =
          withOccupants(paths[i].labels, run.current, objects[i], run.target[objects[i]]);
      labels[i].move = paths[i].labels;
      labels[i].reach = segmentLabels(paths[i].move, true, run);
      labels[i].retreat = segmentLabels(paths[i].move, false, run);
    }
    const BufferOrder order =
        bufferOrder(objects, labels, run.current, run.target, options_.objective);
    // Each object the order buffers moves twice: an order beyond the budget is not executed.
    if (!run.withinBudget(order.buffered.size())) return false;
    Step step{objects, paths, BufferPoses(space_, objects, run.current, paths),
              std::vector<bool>(objects.size(), true), order.order, 0};
    bool placed = false;
    for (; step.next < order.order.size(); ++step.next) {
      const ObjectId o = order.order[step.next];
      const std::size_t i = indexOf(objects, o);
      step.toCome[i] = false;
      if (!place(run, step, o, i)) return placed;
      placed = true;
    }
    return placed;
  }

  // When a round placed nothing: the first of `objects` (ascending) that reaches its target
  // by an MCR path on which every other object is soft, those on it (at their targets too)
  // parked first. True iff one did; the objects it moved off their targets go back in the
  // rounds after. At most as many rescues as objects, so the rounds still end.
  bool rescue(Run& run, const std::vector<ObjectId>& objects) {
    std::vector<MoveResult> none(objects.size());
    Step step{objects, none, BufferPoses(space_, objects, run.current, none),
              std::vector<bool>(objects.size(), false), objects, 0};
    run.rescuing = true;
    bool placed = false;
    for (std::size_t i = 0; i < objects.size() && !placed && !run.stopped; ++i) {
      step.next = i;
      placed = place(run, step, objects[i], i);
    }
    run.rescuing = false;
    return placed;
  }

  // What the moves of one round share: its objects, their MCR paths, the buffer poses, the
  // paths still to be executed, the order and the position of the object now placed.
  struct Step {
    const std::vector<ObjectId>& objects;
    std::vector<MoveResult>& paths;
    BufferPoses buffers;
    std::vector<bool> toCome;
    const std::vector<ObjectId>& order;
    std::size_t next;

    // The targets reached while `object` waits in a buffer: those of the order from the
    // object now placed up to `object`'s own turn (to the end if it has none).
    std::vector<PoseId> targetsWhileWaiting(ObjectId object, const Arrangement& target) const {
      std::vector<PoseId> out;
      for (std::size_t k = next; k < order.size() && order[k] != object; ++k)
        out.push_back(target[order[k]]);
      return out;
    }
  };

  // Moves `o` (objects[i]) to its target: along its MCR path of the round if it is still where
  // the path starts, else (or if that stays blocked) along a new MCR path from where it is;
  // the objects on the path are parked first; a feasible query last. False if none works.
  bool place(Run& run, Step& step, ObjectId o, std::size_t i) {
    if (run.current[o] == run.target[o]) return true;  // parked there on another's way
    if (step.paths[i].found && run.current[o] == step.paths[i].move.from &&
        clearAndMove(run, step, step.paths[i], step.buffers.touched(i)))
      return true;
    if (run.stopped || !run.startQuery()) return false;
    MoveResult fresh = space_.findMove(freshQuery(run, o), run.termination);
    countQuery(run.counters, fresh);
    if (fresh.found && clearAndMove(run, step, fresh, step.buffers.touchedBy(fresh.move)))
      return true;
    if (run.stopped || !run.startQuery()) return false;
    MoveResult r =
        feasibleMoveIn(space_, run.current, o, run.target[o], run.termination, run.counters);
    if (!r.found) return false;
    run.apply(std::move(r.move));
    return true;
  }

  // o's MCR query from where it is: the objects at their targets hard (they stay; soft in a
  // rescue), the current poses of the others soft.
  MoveQuery freshQuery(const Run& run, ObjectId o) const {
    MoveQuery query;
    query.strategy = options_.mcr;
    query.object = o;
    query.from = run.current[o];
    query.to = run.target[o];
    for (ObjectId other = 0; other < static_cast<ObjectId>(run.current.size()); ++other) {
      if (other == o) continue;
      (run.current[other] == run.target[other] && !run.rescuing ? query.hard : query.soft)
          .push_back(run.current[other]);
    }
    return query;
  }

  // Parks every object (not at its target, but for a rescue) whose current pose `path`
  // touches, and those on the reach of each that must leave first (recursively; the mover
  // itself too if it stands in the way), off the buffer poses `path` touches (`pathTouches`),
  // each once those on its own reach have left; then executes `path` if it is feasible.
  bool clearAndMove(Run& run, Step& step, MoveResult& path,
                    const std::vector<PoseId>& pathTouches) {
    const auto movable = [&](ObjectId q) {
      return run.current[q] != run.target[q] || run.rescuing;
    };
    std::vector<ObjectId> toPark, stack;
    for (ObjectId q : objectsOn(path.move, true, run))
      if (movable(q)) stack.push_back(q);
    while (!stack.empty()) {
      const ObjectId q = stack.back();
      stack.pop_back();
      if (std::find(toPark.begin(), toPark.end(), q) != toPark.end()) continue;
      toPark.push_back(q);
      for (ObjectId r : reachBlockers(run, step, q))
        if (movable(r)) stack.push_back(r);
    }
    // Those whose reach is clear first.
    while (!toPark.empty()) {
      std::size_t next = 0;
      for (std::size_t k = 0; k < toPark.size(); ++k) {
        const std::vector<ObjectId> blockers = reachBlockers(run, step, toPark[k]);
        if (std::none_of(blockers.begin(), blockers.end(), [&](ObjectId r) {
              return std::find(toPark.begin(), toPark.end(), r) != toPark.end();
            })) {
          next = k;
          break;
        }
      }
      const ObjectId q = toPark[next];
      toPark.erase(toPark.begin() + static_cast<std::ptrdiff_t>(next));
      if (!park(run, step, q, path.move, pathTouches, 0)) return false;
    }
    if (!isFeasibleIn(space_, path.move, run.current)) return false;
    run.apply(std::move(path.move));
    return true;
  }

  // The objects whose current pose the reach of `object`'s MCR path of the round touches, if
  // it is still where that path starts (none else: a buffer is chosen in the open).
  std::vector<ObjectId> reachBlockers(const Run& run, const Step& step, ObjectId object) {
    const std::size_t i = indexOf(step.objects, object);
    if (i >= step.objects.size() || step.objects[i] != object || !step.paths[i].found ||
        run.current[object] != step.paths[i].move.from)
      return {};
    return objectsOn(segmentOf(step.paths[i].move, true), false, run);
  }

  // The objects other than move.object whose current pose `move` touches (and, with
  // `withTarget`, that its target overlaps), by id.
  std::vector<ObjectId> objectsOn(const Move& move, bool withTarget, const Run& run) {
    const std::vector<PoseId> hit =
        space_.moveLabels(move, sortedPoses(otherPoses(run.current, move.object)));
    std::vector<ObjectId> out;
    for (ObjectId q = 0; q < static_cast<ObjectId>(run.current.size()); ++q)
      if (q != move.object && (onLabels(hit, run.current[q]) ||
                               (withTarget && space_.posesOverlap(run.current[q], move.to))))
        out.push_back(q);
    return out;
  }

  // `move` with only its first segment (`reach`: the arm's way to the object) or only its last
  // (the arm's way back from the goal).
  static Move segmentOf(const Move& move, bool reach) {
    Move segment;
    segment.object = move.object;
    segment.from = move.from;
    segment.to = move.to;
    segment.grasp = move.grasp;
    segment.placeGrasp = move.placeGrasp;
    (reach ? segment.transitIn : segment.transitOut) = reach ? move.transitIn : move.transitOut;
    return segment;
  }

  // The labels of `move`'s first or last segment (segmentOf()) among the current and target
  // poses of the other objects, sorted: its reach and retreat for bufferOrder().
  std::vector<PoseId> segmentLabels(const Move& move, bool reach, const Run& run) {
    std::vector<PoseId> poses = otherPoses(run.current, move.object);
    const std::vector<PoseId> targets = otherPoses(run.target, move.object);
    poses.insert(poses.end(), targets.begin(), targets.end());
    return space_.moveLabels(segmentOf(move, reach), sortedPoses(std::move(poses)));
  }

  static std::vector<PoseId> sortedPoses(std::vector<PoseId> poses) {
    std::sort(poses.begin(), poses.end());
    poses.erase(std::unique(poses.begin(), poses.end()), poses.end());
    return poses;
  }

  static bool onLabels(const std::vector<PoseId>& labels, PoseId pose) {
    return std::binary_search(labels.begin(), labels.end(), pose);
  }

  // Makes `object` leave its pose for the move `mover`, off the buffer poses `excluded` (sorted,
  // those `mover` touches): to its target if that lies on no path still to come nor on `mover`
  // and is reachable (a move saved), else to a buffer touching the fewest paths still to come,
  // nearest first, else to its target anyway if off `mover`. If none of those is reachable, the
  // objects on its way (its MCR path from where it is) are parked first, once.
  bool park(Run& run, Step& step, ObjectId object, const Move& mover,
            const std::vector<PoseId>& excluded, int depth) {
    std::vector<bool> later = step.toCome;
    const std::size_t self = indexOf(step.objects, object);
    if (self < later.size() && step.objects[self] == object) later[self] = false;
    const bool targetOnLaterPath = onPath(run.target[object], step, later);
    const bool targetOffMover = run.current[object] != run.target[object] &&
                                space_.moveLabels(mover, {run.target[object]}).empty();
    if (!targetOnLaterPath && targetOffMover && moveTo(run, object, run.target[object]))
      return true;
    const std::vector<PoseId> poses =
        step.buffers.nearest(run.current[object], run.current,
                             step.targetsWhileWaiting(object, run.target), excluded, later,
                             options_.bufferPoses);
    for (int attempt = 0; attempt < 2; ++attempt) {
      for (PoseId pose : poses)
        if (moveTo(run, object, pose)) return true;
      if (targetOnLaterPath && targetOffMover && moveTo(run, object, run.target[object]))
        return true;
      if (attempt == 1 || depth >= 1 || run.current[object] == run.target[object] || run.stopped ||
          !run.startQuery())
        return false;
      MoveResult way = space_.findMove(freshQuery(run, object), run.termination);
      countQuery(run.counters, way);
      if (way.found)
        way.labels = withOccupants(way.labels, run.current, object, run.target[object]);
      if (!way.found) return false;
      for (ObjectId q = 0; q < static_cast<ObjectId>(run.current.size()); ++q) {
        if (q == object || run.current[q] == run.target[q] ||
            !std::binary_search(way.labels.begin(), way.labels.end(), run.current[q]))
          continue;
        if (!park(run, step, q, mover, excluded, depth + 1)) return false;
      }
    }
    return false;
  }

  // `labels` (sorted) and the poses in `at` of the objects other than `object` that overlap
  // `target`, sorted.
  std::vector<PoseId> withOccupants(std::vector<PoseId> labels, const Arrangement& at,
                                    ObjectId object, PoseId target) const {
    for (ObjectId q = 0; q < static_cast<ObjectId>(at.size()); ++q)
      if (q != object && space_.posesOverlap(at[q], target)) labels.push_back(at[q]);
    std::sort(labels.begin(), labels.end());
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    return labels;
  }

  // A feasible move of `object` to `pose` in the current arrangement, executed if found.
  bool moveTo(Run& run, ObjectId object, PoseId pose) {
    if (run.stopped || !run.startQuery()) return false;
    MoveResult r = feasibleMoveIn(space_, run.current, object, pose, run.termination, run.counters);
    if (!r.found) return false;
    run.apply(std::move(r.move));
    return true;
  }

  // True iff `pose` is a label of a path j of the round with which[j].
  static bool onPath(PoseId pose, const Step& step, const std::vector<bool>& which) {
    for (std::size_t j = 0; j < step.paths.size(); ++j)
      if (which[j] && step.paths[j].found &&
          std::binary_search(step.paths[j].labels.begin(), step.paths[j].labels.end(), pose))
        return true;
    return false;
  }

  static std::size_t indexOf(const std::vector<ObjectId>& objects, ObjectId o) {
    return static_cast<std::size_t>(std::lower_bound(objects.begin(), objects.end(), o) -
                                    objects.begin());
  }

  ManipulationSpace& space_;
  BufferAllocationOptions options_;
};

}  // namespace rearrange
