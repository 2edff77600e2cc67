#pragma once
/// @file
/// ArrangementSampler: random valid arrangements for the task planners, and the validity test of
/// an arrangement.
///
/// Objects are placed one at a time in a random order. Each draw is, with probability
/// `endpointBias`, the start or the goal pose (equally likely) of a random object of the same
/// type, and otherwise uniform over the reachable pool poses of the object's type. A draw that
/// overlaps an object already placed is rejected; after `drawsPerObject` rejections the
/// arrangement is started again, at most `restarts` times. This is the sampler of the paper's
/// authors (start or goal poses with a small probability, rejection by pose overlap).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/instance.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/space/manipulation_space.hpp"

namespace rearrange {

/// True iff `arrangement` has one pose per object of `types`, each a pool pose of its object's
/// type, and no two of them overlap.
inline bool validArrangement(const ManipulationSpace& space, const std::vector<TypeId>& types,
                             const Arrangement& arrangement) {
  if (arrangement.size() != types.size()) return false;
  const auto n = static_cast<ObjectId>(arrangement.size());
  for (ObjectId o = 0; o < n; ++o) {
    const PoseId p = arrangement[o];
    if (p < 0 || static_cast<std::size_t>(p) >= space.poseCount()) return false;
    if (space.poseType(p) != types[o]) return false;
  }
  for (ObjectId a = 0; a < n; ++a)
    for (ObjectId b = a + 1; b < n; ++b)
      if (space.posesOverlap(arrangement[a], arrangement[b])) return false;
  return true;
}

/// Parameters of ArrangementSampler.
struct ArrangementSamplerOptions {
  double endpointBias = 0.1;  ///< probability that a draw is a start or goal pose
  int drawsPerObject = 50;    ///< draws for one object before the arrangement restarts
  int restarts = 20;          ///< arrangements begun before sample() gives up
};

/// @brief Draws valid arrangements from the pose pool, one object at a time, biased towards the
/// objects' start and goal poses.
class ArrangementSampler {
 public:
  /// Samples arrangements for the objects of `instance` (its start and goal give the biased
  /// poses). The space must outlive the sampler.
  /// @throws Error (InvalidArgument) for a bias outside [0, 1], non-positive counts, or start
  /// and goal sizes that differ from the number of objects.
  ArrangementSampler(const ManipulationSpace& space, const Instance& instance,
                     ArrangementSamplerOptions options = {})
      : space_(space), instance_(instance), options_(options) {
    if (!(options.endpointBias >= 0.0 && options.endpointBias <= 1.0))
      throw Error(ErrorKind::InvalidArgument, "endpointBias",
                  std::to_string(options.endpointBias) + " is not in [0, 1]");
    if (options.drawsPerObject < 1 || options.restarts < 1)
      throw Error(ErrorKind::InvalidArgument, "ArrangementSamplerOptions",
                  "drawsPerObject and restarts must be positive");
    if (instance.start.size() != instance.objectCount() ||
        instance.goal.size() != instance.objectCount())
      throw Error(ErrorKind::InvalidArgument, "instance",
                  "start and goal must have one pose per object");
    for (ObjectId o = 0; o < static_cast<ObjectId>(instance.objectCount()); ++o) {
      const TypeId t = instance.objectTypes[o];
      if (static_cast<std::size_t>(t) >= sameType_.size()) sameType_.resize(t + 1);
      sameType_[t].push_back(o);
    }
  }

  /// A valid arrangement, or nullopt if every restart ran out of draws.
  std::optional<Arrangement> sample(Rng& rng) const {
    const std::size_t k = instance_.objectCount();
    std::vector<ObjectId> order(k);
    for (std::size_t i = 0; i < k; ++i) order[i] = static_cast<ObjectId>(i);
    for (int attempt = 0; attempt < options_.restarts; ++attempt) {
      rng.shuffle(order);
      Arrangement a(std::vector<PoseId>(k, kInvalidId));
      std::vector<PoseId> placed;
      bool ok = true;
      for (ObjectId o : order) {
        const std::optional<PoseId> p = drawFor(o, placed, rng);
        if (!p) {
          ok = false;
          break;
        }
        a[o] = *p;
        placed.push_back(*p);
      }
      if (ok) return a;
    }
    return std::nullopt;
  }

 private:
  std::optional<PoseId> drawFor(ObjectId o, const std::vector<PoseId>& placed, Rng& rng) const {
    const TypeId type = instance_.objectTypes[o];
    const std::vector<PoseId>& pool = space_.reachablePoses(type);
    for (int draw = 0; draw < options_.drawsPerObject; ++draw) {
      PoseId p;
      if (rng.bernoulli(options_.endpointBias)) {
        const std::vector<ObjectId>& peers = sameType_[type];
        const ObjectId peer = peers[rng.index(peers.size())];
        p = rng.bernoulli(0.5) ? instance_.start[peer] : instance_.goal[peer];
      } else {
        if (pool.empty()) continue;
        p = pool[rng.index(pool.size())];
      }
      bool free = true;
      for (PoseId q : placed) free = free && !space_.posesOverlap(p, q);
      if (free) return p;
    }
    return std::nullopt;
  }

  const ManipulationSpace& space_;
  Instance instance_;
  ArrangementSamplerOptions options_;
  std::vector<std::vector<ObjectId>> sameType_;  ///< objects of each type
};

}  // namespace rearrange
