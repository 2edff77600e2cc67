// The ManipulationSpace contract (tests/support/space_conformance.hpp) on the planar space and on
// the fake one; the arm's run is in tests/arm/test_arm_space.cpp.

#include <gtest/gtest.h>

#include "rearrange/space/planar_scenes.hpp"
#include "rearrange/space/planar_space.hpp"
#include "support/fake_space.hpp"
#include "support/space_conformance.hpp"

namespace rearrange {
namespace {

TEST(SpaceConformance, PlanarSpace) {
  const PlanarProblem p = planarOpenField(4, 3);
  PlanarSpace space(p.scene);
  testing::expectPoseGeometry(space, {0});
  // Object 0 to its goal past the others at their starts, their goals soft.
  testing::ConformanceQuery c;
  c.from = p.instance.start[0];
  c.to = p.instance.goal[0];
  for (ObjectId o = 1; o < static_cast<ObjectId>(p.instance.objectCount()); ++o) {
    if (!space.posesOverlap(p.instance.start[o], c.to)) c.hard.push_back(p.instance.start[o]);
    if (!space.posesOverlap(p.instance.goal[o], c.from)) c.soft.push_back(p.instance.goal[o]);
  }
  testing::expectMoveQueries(space, c);
}

TEST(SpaceConformance, FakeSpace) {
  testing::FakeSpace space;
  for (int i = 0; i < 4; ++i) space.addPose(i, 0.0);
  space.setOverlap(1, 2);
  // From 0 to 3: the shortest path touches 1, the next 2, the longest nothing.
  space.addPath(0, 0, 3, {1}, 1.0);
  space.addPath(0, 0, 3, {2}, 2.0);
  space.addPath(0, 0, 3, {}, 5.0);
  testing::expectPoseGeometry(space, {0});
  testing::ConformanceQuery c;
  c.from = 0;
  c.to = 3;
  c.hard = {1};
  c.soft = {2};
  testing::expectMoveQueries(space, c);
}

}  // namespace
}  // namespace rearrange
