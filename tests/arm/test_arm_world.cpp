// Tests of ArmWorld's motion checks (arm/arm_world.hpp): the interval culling and the sphere broad
// phase of motionValid(), and the culling of heldMotionsClear(), give exactly the answers of
// testing every checked state against everything.

#include <gtest/gtest.h>

#include <string>

#include "rearrange/arm/arm_world.hpp"
#include "rearrange/core/rng.hpp"

namespace rearrange::arm {
namespace {

const ArmWorld& tabletop() {
  static const std::shared_ptr<const ArmWorld> world =
      ArmWorld::load(std::string(REARRANGE_DATA_DIR) + "/scenes/tabletop.json");
  return *world;
}

/// The confined shelf: boards close around the arm, where spheres meet most often.
const ArmWorld& confinedShelf() {
  static const std::shared_ptr<const ArmWorld> world =
      ArmWorld::load(std::string(REARRANGE_DATA_DIR) + "/scenes/shelf-confined.json");
  return *world;
}

/// Motions as a roadmap has them: from a valid state, a short hop (most) or a long one.
struct Motion {
  Eigen::VectorXd a, b;
};
std::vector<Motion> motions(const ArmWorld& world, int count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Motion> out;
  while (static_cast<int>(out.size()) < count) {
    const Eigen::VectorXd a = world.group().sample(rng);
    if (!world.planningChecker().isValid(a)) continue;
    Eigen::VectorXd b = world.group().sample(rng);
    if (out.size() % 4 != 0) b = a + 0.25 * (b - a);
    if (world.group().withinLimits(b)) out.push_back({a, b});
  }
  return out;
}

Eigen::VectorXd stateAt(const Motion& m, int k, int n) {
  return m.a + (m.b - m.a) * (static_cast<double>(k) / n);
}

TEST(ArmWorld, MotionValidEqualsEveryStateCheckedAgainstEverything) {
  for (const ArmWorld* world : {&tabletop(), &confinedShelf()}) {
    int valid = 0, invalid = 0;
    for (const Motion& m : motions(*world, 400, 21)) {
      const int n = world->motionSteps(m.a, m.b);
      bool expected = true;
      for (int k = 0; k <= n && expected; ++k)
        expected = world->planningChecker().isValid(stateAt(m, k, n));
      ASSERT_EQ(world->motionValid(m.a, m.b), expected) << world->scene().source;
      (expected ? valid : invalid) += 1;
    }
    // Both answers are common, so the culled intervals and the tested ones are both exercised.
    EXPECT_GT(valid, 40) << world->scene().source;
    EXPECT_GT(invalid, 40) << world->scene().source;
  }
}

TEST(ArmWorld, HeldMotionsClearEqualsEveryStateCheckedAgainstEveryShape) {
  const ArmWorld& world = tabletop();
  // Two grasps of the first type, and the same objects without hold()'s left-out shapes.
  const collision::HeldObject* held[2] = {
      &world.heldObject(0, 0),
      &world.heldObject(0, static_cast<GraspId>(world.graspSet(0).size() - 1))};
  collision::HeldObject full[2] = {*held[0], *held[1]};
  for (collision::HeldObject& h : full) h.targets = nullptr;
  int clear = 0, blocked = 0;
  std::vector<char> got, hits;
  for (const Motion& m : motions(world, 600, 22)) {
    if (!world.motionValid(m.a, m.b)) continue;
    world.heldMotionsClear(m.a, m.b, {held[0], held[1]}, got);
    const int n = world.motionSteps(m.a, m.b);
    for (int h = 0; h < 2; ++h) {
      bool expected = true;
      for (int k = 0; k <= n && expected; ++k) {
        world.planningChecker().heldObjectsCollide(stateAt(m, k, n), {&full[h]}, hits);
        expected = !hits[0];
      }
      ASSERT_EQ(static_cast<bool>(got[static_cast<std::size_t>(h)]), expected) << "held " << h;
      (expected ? clear : blocked) += 1;
    }
  }
  EXPECT_GT(clear, 20);
  EXPECT_GT(blocked, 15);
}

}  // namespace
}  // namespace rearrange::arm
