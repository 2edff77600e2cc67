// Tests of the checker's sphere broad phase (CollisionChecker::sphereMayCollide(), areValid()):
// on the SDA10F in every shipped scene it never calls a state clear that the exact test finds in
// collision, and areValid() answers as isValid() does.

#include <gtest/gtest.h>

#include "rearrange/collision/collision_checker.hpp"
#include "rearrange/robot/robot_setup.hpp"
#include "rearrange/world/scene.hpp"
#include "support/sda10f_setup.hpp"

namespace rearrange::collision {
namespace {

const robot::RobotSetup& setup() { return testing::sda10fSetup(); }

/// Random configurations within the limits, and states on the border of contact: bisected
/// between a valid and an invalid one, where a broad phase that misses contact would show it.
std::vector<robot::GroupConfiguration> probeStates(const CollisionChecker& checker,
                                                   std::uint64_t seed) {
  Rng rng(seed);
  std::vector<robot::GroupConfiguration> qs, valid, invalid;
  const auto free = [&](const robot::GroupConfiguration& q) {
    return checker.isValidAmong(q, checker.allContacts());
  };
  while (qs.size() < 1500) {
    qs.push_back(checker.group().sample(rng));
    (free(qs.back()) ? valid : invalid).push_back(qs.back());
  }
  for (int i = 0; i < 300 && !valid.empty() && !invalid.empty(); ++i) {
    robot::GroupConfiguration a = valid[rng.index(valid.size())];
    robot::GroupConfiguration b = invalid[rng.index(invalid.size())];
    for (int k = 0; k < 30; ++k) {
      const robot::GroupConfiguration mid = 0.5 * (a + b);
      (free(mid) ? a : b) = mid;
    }
    qs.push_back(a);
    qs.push_back(b);
  }
  return qs;
}

TEST(SphereBroadPhase, NeverMissesAnExactContactInTheShippedScenes) {
  for (const char* name :
       {"tabletop", "tabletop-large", "shelf", "shelf-confined", "shelf-deep", "beer"}) {
    const world::Scene scene =
        world::Scene::load(std::string(REARRANGE_DATA_DIR) + "/scenes/" + name + ".json");
    std::vector<geometry::PlacedShape> obstacles;
    for (const world::StaticObstacle& o : scene.obstacles)
      obstacles.push_back({o.shape, o.X_WS, o.name});
    const CollisionChecker checker(setup().group, obstacles,
                                   AllowedCollisions(setup().allowedCollisions));
    const std::vector<robot::GroupConfiguration> qs = probeStates(checker, 7);
    std::vector<char> mayCollide(qs.size()), valid(qs.size());
    checker.sphereMayCollide(qs.data(), qs.size(), checker.allContacts(), mayCollide.data());
    checker.areValid(qs.data(), qs.size(), valid.data());
    std::size_t contacts = 0, cleared = 0;
    for (std::size_t i = 0; i < qs.size(); ++i) {
      const bool exactFree = checker.isValidAmong(qs[i], checker.allContacts());
      contacts += !exactFree;
      cleared += !mayCollide[i];
      ASSERT_TRUE(exactFree || mayCollide[i]) << name << ": state " << i << " missed";
      ASSERT_EQ(static_cast<bool>(valid[i]), checker.isValid(qs[i])) << name << ": state " << i;
    }
    // Many contacts to miss, and a broad phase that clears a fair share of the free states.
    EXPECT_GT(contacts, qs.size() / 4) << name;
    EXPECT_GT(cleared, (qs.size() - contacts) / 3) << name;
  }
}

TEST(SphereBroadPhase, RestrictedContactsClearWhatTheyLeaveOut) {
  const CollisionChecker checker(setup().group, {}, AllowedCollisions(setup().allowedCollisions));
  Rng rng(3);
  std::vector<robot::GroupConfiguration> qs;
  for (int i = 0; i < 64; ++i) qs.push_back(checker.group().sample(rng));
  std::vector<char> mayCollide(qs.size(), 1);
  checker.sphereMayCollide(qs.data(), qs.size(), CollisionChecker::Contacts(), mayCollide.data());
  for (char m : mayCollide) EXPECT_EQ(m, 0);  // nothing to test, nothing to meet
}

}  // namespace
}  // namespace rearrange::collision
