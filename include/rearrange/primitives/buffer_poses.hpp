#pragma once
/// @file
/// BufferPoses: where an object may wait while others pass, for the primitives that park
/// objects (FMRS's progress rule, BufferAllocation).
///
/// A buffer is a reachable pose of the object's type that overlaps no current or target pose
/// of any object (so it blocks no placement), best one that none of the MCR paths still to be
/// executed touches (so it blocks none of those moves), else one that few of them touch. Among
/// equals, the nearest to the object comes first: the shortest transfers.

#include <algorithm>
#include <tuple>
#include <utility>
#include <vector>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/space/manipulation_space.hpp"

namespace rearrange {

/// @brief The buffer poses of one call of a primitive (the file comment): the free poses,
/// computed once, and the ones each MCR path touches.
class BufferPoses {
 public:
  /// The reachable poses of the types of `objects` free in `current`, and those paths[j] (the
  /// MCR move of objects[j]; one not found touches nothing) touches.
  BufferPoses(ManipulationSpace& space, const std::vector<ObjectId>& objects,
              const Arrangement& current, const std::vector<MoveResult>& paths)
      : space_(space), touched_(objects.size()) {
    std::vector<TypeId> types;
    for (ObjectId o : objects) types.push_back(space_.poseType(current[o]));
    std::sort(types.begin(), types.end());
    types.erase(std::unique(types.begin(), types.end()), types.end());
    for (TypeId type : types)
      for (PoseId p : space_.reachablePoses(type))
        if (!overlapsAny(p, current.poses())) free_.push_back(p);
    for (std::size_t j = 0; j < objects.size() && !free_.empty(); ++j)
      if (paths[j].found) touched_[j] = space_.moveLabels(paths[j].move, free_);
  }

  /// The free poses paths[j] of the constructor touches (sorted).
  const std::vector<PoseId>& touched(std::size_t j) const { return touched_[j]; }

  /// The free poses `move` touches (sorted).
  std::vector<PoseId> touchedBy(const Move& move) { return space_.moveLabels(move, free_); }

  /// For an object at `at`: the free poses of its type that overlap nothing in `now` nor any
  /// of `targets` (the targets to be reached while it waits) and are not in `excluded`
  /// (sorted), those that the fewest paths j with preferAvoid[j] touch first, then the nearest
  /// to `at` (then by id); at most `limit`.
  std::vector<PoseId> nearest(PoseId at, const Arrangement& now,
                              const std::vector<PoseId>& targets,
                              const std::vector<PoseId>& excluded,
                              const std::vector<bool>& preferAvoid, std::size_t limit) const {
    std::vector<std::pair<std::size_t, PoseId>> ranked;  // (preferred paths touching, pose)
    for (PoseId p : free_) {
      if (space_.poseType(p) != space_.poseType(at) || overlapsAny(p, now.poses()) ||
          overlapsAny(p, targets) || std::binary_search(excluded.begin(), excluded.end(), p))
        continue;
      std::size_t touching = 0;
      for (std::size_t j = 0; j < touched_.size(); ++j)
        touching += preferAvoid[j] && std::binary_search(touched_[j].begin(), touched_[j].end(), p);
      ranked.emplace_back(touching, p);
    }
    std::sort(ranked.begin(), ranked.end(), [&](const auto& a, const auto& b) {
      return std::make_tuple(a.first, space_.poseDistance(at, a.second), a.second) <
             std::make_tuple(b.first, space_.poseDistance(at, b.second), b.second);
    });
    std::vector<PoseId> out;
    for (std::size_t k = 0; k < ranked.size() && k < limit; ++k) out.push_back(ranked[k].second);
    return out;
  }

 private:
  // True iff an object at `pose` would overlap one at some pose of `poses`.
  bool overlapsAny(PoseId pose, const std::vector<PoseId>& poses) const {
    for (PoseId other : poses)
      if (space_.posesOverlap(pose, other)) return true;
    return false;
  }

  ManipulationSpace& space_;
  std::vector<PoseId> free_;                  ///< overlapping no pose of the constructor's `current`
  std::vector<std::vector<PoseId>> touched_;  ///< per path, the free poses it touches (sorted)
};

}  // namespace rearrange
