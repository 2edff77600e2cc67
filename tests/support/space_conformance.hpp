#pragma once
/// @file
/// The contract of ManipulationSpace (space/manipulation_space.hpp) as one suite, run against
/// every space: the arm (tests/arm/test_arm_space.cpp), the planar space
/// and the fake one (tests/space/test_space_conformance.cpp).
/// A new space passes it before any primitive runs on it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "rearrange/space/manipulation_space.hpp"

namespace rearrange::testing {

/// One query of the suite: `object` (of `type`) from `from` to `to` past the objects at `hard`
/// (none overlapping from or to), counting `soft`.
struct ConformanceQuery {
  ObjectId object = 0;
  TypeId type = 0;
  PoseId from = kInvalidId;
  PoseId to = kInvalidId;
  std::vector<PoseId> hard;
  std::vector<PoseId> soft;
};

/// True iff `poses` is sorted ascending without repeats.
inline bool strictlyAscending(const std::vector<PoseId>& poses) {
  return std::adjacent_find(poses.begin(), poses.end(),
                            [](PoseId a, PoseId b) { return a >= b; }) == poses.end();
}

/// Pose geometry: ids in range and of their type in reachablePoses() (ascending), overlap
/// symmetric and reflexive, distance symmetric, zero on a pose and the planar distance of the
/// positions.
inline void expectPoseGeometry(const ManipulationSpace& space, const std::vector<TypeId>& types) {
  std::vector<PoseId> sample;
  for (TypeId type : types) {
    const std::vector<PoseId>& reachable = space.reachablePoses(type);
    EXPECT_FALSE(reachable.empty()) << "type " << type;
    EXPECT_TRUE(strictlyAscending(reachable)) << "reachablePoses(" << type << ")";
    for (PoseId p : reachable) {
      ASSERT_GE(p, 0);
      ASSERT_LT(static_cast<std::size_t>(p), space.poseCount());
      EXPECT_EQ(space.poseType(p), type) << "pose " << p;
    }
    // Every pose would make the pairs quadratic in the pool: a spread of them is enough.
    const std::size_t step = std::max<std::size_t>(1, reachable.size() / 12);
    for (std::size_t i = 0; i < reachable.size(); i += step) sample.push_back(reachable[i]);
  }
  for (PoseId a : sample) {
    EXPECT_TRUE(space.posesOverlap(a, a)) << "pose " << a;
    EXPECT_DOUBLE_EQ(space.poseDistance(a, a), 0.0) << "pose " << a;
    for (PoseId b : sample) {
      EXPECT_EQ(space.posesOverlap(a, b), space.posesOverlap(b, a)) << a << ", " << b;
      EXPECT_DOUBLE_EQ(space.poseDistance(a, b), space.poseDistance(b, a)) << a << ", " << b;
      EXPECT_NEAR(space.poseDistance(a, b), (space.posePosition(a) - space.posePosition(b)).norm(),
                  1e-9)
          << a << ", " << b;
    }
  }
}

/// The queries: a feasible move avoids the hard poses and is what it was asked for; moveLabels()
/// answers sorted subsets, the same for the reversed move; an MCR answer's labels are its move's
/// labels against the soft poses, and the exact one counts no more of them than the feasible move
/// or the greedy one (each also avoids the hard poses).
inline void expectMoveQueries(ManipulationSpace& space, const ConformanceQuery& c) {
  MoveQuery query;
  query.object = c.object;
  query.from = c.from;
  query.to = c.to;
  query.hard = c.hard;
  query.soft = c.soft;
  const MoveResult feasible = space.findMove(query, Termination::never());
  ASSERT_TRUE(feasible.found) << "the suite's query has a feasible move";
  EXPECT_EQ(feasible.move.object, c.object);
  EXPECT_EQ(feasible.move.from, c.from);
  EXPECT_EQ(feasible.move.to, c.to);
  EXPECT_TRUE(space.moveLabels(feasible.move, c.hard).empty()) << "a hard pose is touched";

  std::vector<PoseId> all = c.hard;
  all.insert(all.end(), c.soft.begin(), c.soft.end());
  const std::vector<PoseId> labels = space.moveLabels(feasible.move, all);
  EXPECT_TRUE(strictlyAscending(labels));
  for (PoseId p : labels) EXPECT_NE(std::find(all.begin(), all.end(), p), all.end()) << p;
  EXPECT_EQ(space.moveLabels(space.reverse(feasible.move), all), labels);

  std::size_t best = space.moveLabels(feasible.move, c.soft).size();
  for (mcr::Strategy strategy : {mcr::Strategy::Greedy, mcr::Strategy::Exact}) {
    const MoveResult r = space.findMove(query.with(strategy), Termination::never());
    const std::string name = mcr::strategyName(strategy);
    ASSERT_TRUE(r.found) << name << ": a feasible move exists, so does an MCR one";
    EXPECT_TRUE(space.moveLabels(r.move, c.hard).empty()) << name;
    EXPECT_TRUE(strictlyAscending(r.labels)) << name;
    EXPECT_EQ(r.labels, space.moveLabels(r.move, c.soft)) << name;
    if (strategy == mcr::Strategy::Greedy)
      best = std::min(best, r.labels.size());
    else
      EXPECT_LE(r.labels.size(), best) << "the exact MCR move counts the fewest soft poses";
  }
}

}  // namespace rearrange::testing
