// Tests of ArmSpace and ArmSpace::load (arm/arm_space.hpp) on the
// shelf with 12 objects on the 3 x 4 grid: the MCR move of a back object is labelled with the
// objects in front of it; with those removed, a feasible move exists and a dense replay with the
// exact collision checker finds it collision-free; moveLabels() agrees with the search, from the
// cached edge labels and geometrically.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>

#include "rearrange/arm/arm_space.hpp"
#include "rearrange/core/error.hpp"
#include "support/arm_test_scene.hpp"
#include "support/error_of.hpp"
#include "support/space_conformance.hpp"

namespace rearrange {
namespace {

using rearrange::testing::kindOf;

/// The shelf with 12 objects on the grid (3 deep, 4 wide, 0.095 m apart, centred in the bin).
struct ShelfGrid {
  testing::ArmTestDir dir;
  std::unique_ptr<ArmSpace> space;
  std::vector<PoseId> grid;  ///< rows from the open front (0..3) to the back (8..11)

  ShelfGrid() {
    ArmSpaceOptions options;
    options.useCache = false;
    options.roadmap.vertices = 300;
    options.roadmap.neighbors = 10;
    options.poses = gridPoses();
    space = ArmSpace::load(dir.scene("shelf-deep", 0.08, 10), options);
    space->prepareLabels(ArmSpace::LabelPolicy::Everything);
    for (const auto& [type, X_WO] : options.poses)
      grid.push_back(space->posePool().findPose(type, X_WO));
  }

  /// The grid (in the data scene's bin: the test scene has the same).
  static std::vector<std::pair<TypeId, Eigen::Isometry3d>> gridPoses() {
    const world::Scene scene =
        world::Scene::load(std::string(REARRANGE_DATA_DIR) + "/scenes/shelf-deep.json");
    const world::SupportRegion& bin = scene.regions[0];
    std::vector<std::pair<TypeId, Eigen::Isometry3d>> poses;
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 4; ++col) {
        const Eigen::Vector2d xy =
            bin.toWorld(Eigen::Vector2d((row - 1) * 0.095, (col - 1.5) * 0.095));
        poses.emplace_back(0, world::makePlacement(xy.x(), xy.y(), bin.z));
      }
    return poses;
  }
  static ShelfGrid& get() {
    static ShelfGrid s;
    return s;
  }

  /// The query moving object `o` from its grid pose to `to`, with the other objects' poses soft.
  MoveQuery query(ObjectId o, PoseId to) const {
    MoveQuery q;
    q.object = o;
    q.from = grid[static_cast<std::size_t>(o)];
    q.to = to;
    for (ObjectId other = 0; other < 12; ++other)
      if (other != o) q.soft.push_back(grid[static_cast<std::size_t>(other)]);
    return q;
  }

  /// A reachable pose beside the grid (clear of it along y) that object `o` has an MCR move to.
  PoseId freePose(ObjectId o) const {
    const double centre = space->scene().regions[0].center.y();
    for (PoseId p : space->reachablePoses(0)) {
      if (std::abs(space->posePosition(p).y() - centre) < 1.5 * 0.095 + 0.06) continue;
      if (space->findMove(query(o, p).with(mcr::Strategy::Greedy), Termination::never()).found)
        return p;
    }
    return kInvalidId;
  }
};

/// Where `move`, replayed at 8 times the planner's states per segment with the exact checker,
/// first collides (self, static obstacles, the resting objects at `resting`, the moved object at
/// its pose in transit and held in transfer), or nullopt. Also checks that the segments join at
/// home and at the grasp configurations, which forward kinematics puts at X_WO X_OG.
std::optional<std::string> denseViolation(const ArmSpace& space, const Move& move,
                                          const std::vector<PoseId>& resting) {
  const collision::CollisionChecker& checker = space.collisionChecker();
  const world::PosePool& pool = space.posePool();
  const TypeId type = pool.type(move.from);
  const world::ObjectType& objectType = space.scene().type(type);
  const collision::PreparedShape shape(objectType.shape);
  const world::Grasp& grasp = space.graspSet(type).grasp(move.grasp);
  const collision::HeldObject held{shape, grasp.X_OG.inverse() * objectType.X_OS};

  if (move.transitIn.empty() || move.transfer.empty() || move.transitOut.empty())
    return "an empty segment";
  if (!move.transitIn.front().isApprox(space.home()) ||
      !move.transitOut.back().isApprox(space.home()))
    return "the move does not start and end at home";
  if (move.transitIn.back() != move.transfer.front() ||
      move.transfer.back() != move.transitOut.front())
    return "the segments do not join";
  for (const auto& [q, pose] :
       {std::pair<Eigen::VectorXd, PoseId>{move.transfer.front(), move.from},
        std::pair<Eigen::VectorXd, PoseId>{move.transfer.back(), move.to}}) {
    const Eigen::Isometry3d X_WG = pool.X_WO(pose) * grasp.X_OG;
    if ((space.planningGroup().tipPose(q).translation() - X_WG.translation()).norm() > 1e-5)
      return "a grasp configuration is not at X_WO X_OG";
  }

  auto replay = [&](const JointPath& path, const collision::HeldObject* h,
                    std::vector<PoseId> objects,
                    const std::string& name) -> std::optional<std::string> {
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const int n = 8 * space.motionSteps(path[i], path[i + 1]);
      for (int k = 0; k <= n; ++k) {
        const Eigen::VectorXd q = path[i] + (path[i + 1] - path[i]) * (static_cast<double>(k) / n);
        std::ostringstream at;
        at << name << " waypoint " << i << " step " << k << "/" << n;
        if (!checker.isValid(q, h)) return at.str() + ": self-collision or static obstacle";
        for (PoseId p : objects)
          if (checker.collidesWithObject(q, shape, pool.X_WO(p) * objectType.X_OS, h))
            return at.str() + ": hits the object at pose " + std::to_string(p);
      }
    }
    return std::nullopt;
  };
  std::vector<PoseId> atFrom = resting, atTo = resting;
  atFrom.push_back(move.from);
  atTo.push_back(move.to);
  if (auto v = replay(move.transitIn, nullptr, atFrom, "transit in")) return v;
  if (auto v = replay(move.transfer, &held, resting, "transfer")) return v;
  return replay(move.transitOut, nullptr, atTo, "transit out");
}

TEST(ArmSpace, BackObjectMcrMoveIsLabelledWithTheObjectsInFrontOfIt) {
  ShelfGrid& s = ShelfGrid::get();
  ArmSpace& space = *s.space;
  for (ObjectId back : {9, 10}) {
    SCOPED_TRACE("back object " + std::to_string(back));
    const PoseId target = s.freePose(back);
    ASSERT_NE(target, kInvalidId);
    const MoveQuery q = s.query(back, target);
    const MoveResult r = space.findMove(q.with(mcr::Strategy::Greedy), Termination::never());
    ASSERT_TRUE(r.found);
    ASSERT_FALSE(r.labels.empty()) << "the back object is boxed in";
    const bool frontHit = std::any_of(r.labels.begin(), r.labels.end(), [&](PoseId p) {
      return std::find(s.grid.begin(), s.grid.begin() + 4, p) != s.grid.begin() + 4;
    });
    EXPECT_TRUE(frontHit) << "a front object must be in the way";
    for (PoseId p : r.labels) EXPECT_NE(std::find(q.soft.begin(), q.soft.end(), p), q.soft.end());
    EXPECT_GT(r.length, 0.0);
    EXPECT_EQ(r.counters.queries, 1u);
    // Asked again (with the soft poses in another order), the space answers from its cache:
    // the same move, no search.
    MoveQuery reordered = q.with(mcr::Strategy::Greedy);
    std::reverse(reordered.soft.begin(), reordered.soft.end());
    const MoveResult again = space.findMove(reordered, Termination::never());
    EXPECT_EQ(again.counters.nodesExpanded, 0u);
    EXPECT_EQ(again.labels, r.labels);
    EXPECT_EQ(again.move.transfer, r.move.transfer);
    // The labels of the returned motion, forwards and backwards: read from the edges the
    // search labelled (nothing computed again), and the same when its waypoints are nudged off
    // the roadmap's vertices, so that every segment is checked geometrically.
    const std::uint64_t computed = space.labels().labelsComputed();
    EXPECT_EQ(space.moveLabels(r.move, q.soft), r.labels);
    EXPECT_EQ(space.moveLabels(space.reverse(r.move), q.soft), r.labels);
    EXPECT_EQ(space.labels().labelsComputed(), computed);
    Move nudged = r.move;
    for (JointPath* path : {&nudged.transitIn, &nudged.transfer, &nudged.transitOut})
      for (Eigen::VectorXd& waypoint : *path) waypoint.array() += 1e-12;
    EXPECT_EQ(space.moveLabels(nudged, q.soft), r.labels);
    // Exact MCR removes no more objects than greedy.
    const MoveResult exact = space.findMove(q.with(mcr::Strategy::Exact), Termination::never());
    ASSERT_TRUE(exact.found);
    EXPECT_LE(exact.labels.size(), r.labels.size());
  }
}

TEST(ArmSpace, FeasibleMoveWithTheBlockersRemovedIsCollisionFreeOnADenseReplay) {
  ShelfGrid& s = ShelfGrid::get();
  ArmSpace& space = *s.space;
  for (ObjectId back : {9, 10}) {
    SCOPED_TRACE("back object " + std::to_string(back));
    const PoseId target = s.freePose(back);
    ASSERT_NE(target, kInvalidId);
    const MoveQuery q = s.query(back, target);
    const MoveResult mcr = space.findMove(q.with(mcr::Strategy::Greedy), Termination::never());
    ASSERT_TRUE(mcr.found);

    // Everything in place: no feasible move.
    MoveQuery blocked = q;
    blocked.hard = q.soft;
    EXPECT_FALSE(space.findMove(blocked, Termination::never()).found);

    // The labelled objects taken away, the others are hard obstacles.
    MoveQuery feasible = q;
    feasible.soft.clear();
    for (PoseId p : q.soft)
      if (!std::binary_search(mcr.labels.begin(), mcr.labels.end(), p)) feasible.hard.push_back(p);
    const MoveResult r = space.findMove(feasible, Termination::never());
    ASSERT_TRUE(r.found);
    EXPECT_TRUE(r.labels.empty());
    EXPECT_EQ(r.move.object, back);
    EXPECT_EQ(r.move.from, q.from);
    EXPECT_EQ(r.move.to, target);
    EXPECT_TRUE(space.moveLabels(r.move, feasible.hard).empty());
    const std::optional<std::string> violation = denseViolation(space, r.move, feasible.hard);
    EXPECT_FALSE(violation) << *violation;
  }
}

TEST(ArmSpace, PoseGeometryComesFromThePool) {
  ShelfGrid& s = ShelfGrid::get();
  const ArmSpace& space = *s.space;
  const world::PosePool& pool = space.posePool();
  EXPECT_EQ(space.poseCount(), pool.size());
  EXPECT_TRUE(space.posesOverlap(s.grid[0], s.grid[0]));
  EXPECT_FALSE(space.posesOverlap(s.grid[0], s.grid[1]));
  EXPECT_NEAR(space.poseDistance(s.grid[0], s.grid[1]), 0.095, 1e-9);
  EXPECT_NEAR(space.poseDistance(s.grid[0], s.grid[4]), 0.095, 1e-9);
  EXPECT_TRUE(space.posePosition(s.grid[5]).isApprox(pool.X_WO(s.grid[5]).translation().head<2>()));
  EXPECT_EQ(space.poseType(s.grid[3]), 0);
  const std::vector<PoseId>& reachable = space.reachablePoses(0);
  for (PoseId p : s.grid)
    EXPECT_NE(std::find(reachable.begin(), reachable.end(), p), reachable.end());
  EXPECT_TRUE(std::is_sorted(reachable.begin(), reachable.end()));
  for (PoseId p : reachable) {
    ASSERT_FALSE(space.graph().graspsAt(p).empty());
    EXPECT_NE(space.graspConfiguration(p, space.graph().graspsAt(p)[0].grasp), nullptr);
  }
  EXPECT_DOUBLE_EQ(space.resolution(), space.armWorld().options().resolution);
  EXPECT_EQ(space.home().size(), 7);
  EXPECT_EQ(space.robotModel().name(), "motoman_sda10f");
}

TEST(ArmSpace, BadQueriesAndPosesRaiseErrors) {
  ShelfGrid& s = ShelfGrid::get();
  ArmSpace& space = *s.space;
  MoveQuery q;
  q.from = s.grid[0];
  q.to = s.grid[0];
  EXPECT_EQ(kindOf([&] { space.findMove(q, Termination::never()); }), ErrorKind::InvalidArgument);
  q.to = static_cast<PoseId>(space.poseCount());
  EXPECT_EQ(kindOf([&] { space.findMove(q.with(mcr::Strategy::Greedy), Termination::never()); }),
            ErrorKind::InvalidArgument);
  EXPECT_EQ(kindOf([&] { space.poseType(-1); }), ErrorKind::InvalidArgument);
  EXPECT_EQ(kindOf([&] { space.reachablePoses(5); }), ErrorKind::InvalidArgument);
  Move bad;
  bad.from = s.grid[0];
  bad.grasp = 99;
  EXPECT_EQ(kindOf([&] { space.moveLabels(bad, {}); }), ErrorKind::InvalidArgument);
  bad.grasp = 3;
  bad.transitIn = {Eigen::VectorXd::Zero(3)};
  EXPECT_EQ(kindOf([&] { space.moveLabels(bad, {}); }), ErrorKind::InvalidArgument);
  EXPECT_EQ(kindOf([&] { space.addPose(0, world::makePlacement(0.71, 0.575, 0.80)); }),
            ErrorKind::Unreachable);
  EXPECT_EQ(kindOf([&] { space.addPose(0, world::makePlacement(0.71, 0.30, 0.95)); }),
            ErrorKind::OffSurface);
  EXPECT_EQ(kindOf([&] { ArmSpace::load(s.dir.file("missing.json")); }), ErrorKind::Io);
}

TEST(ArmSpace, LabelsOfTheEnvironmentsExtraPosesAreCachedWithIt) {
  testing::ArmTestDir dir;
  ArmSpaceOptions options;
  options.cacheDirectory = dir.file("cache");
  options.roadmap.vertices = 120;
  options.poses = ShelfGrid::gridPoses();
  const std::string scene = dir.scene("shelf-deep", 0.1, 2);
  const std::unique_ptr<ArmSpace> first = ArmSpace::load(scene, options);
  EXPECT_FALSE(first->info().fromCache);
  const ArmSpace::PreparedLabels prepared =
      first->prepareLabels(ArmSpace::LabelPolicy::Everything);
  const std::size_t entries = first->graph().edgeCount() * first->labels().usedModes().size();
  EXPECT_EQ(prepared.computed, entries);
  EXPECT_EQ(prepared.environmentSaved, entries);
  EXPECT_EQ(first->basePoseCount(), static_cast<PoseId>(first->poseCount()))
      << "the grid is cached too";

  const std::unique_ptr<ArmSpace> second = ArmSpace::load(scene, options);
  EXPECT_TRUE(second->info().fromCache);
  EXPECT_EQ(second->info().labelsLoaded, entries);
  EXPECT_TRUE(second->environmentLabelled());
  ASSERT_EQ(second->graph().edgeCount(), first->graph().edgeCount());
  for (EdgeId e = 0; e < static_cast<EdgeId>(first->graph().edgeCount()); e += 3) {
    const roadmap::EdgeLabels a =
        first->labels().labels(e, roadmap::LabelMode::transit(), Termination::never());
    const roadmap::EdgeLabels b =
        second->labels().labels(e, roadmap::LabelMode::transit(), Termination::never());
    EXPECT_EQ(std::vector<PoseId>(a.poses.begin(), a.poses.end()),
              std::vector<PoseId>(b.poses.begin(), b.poses.end()));
  }
  EXPECT_EQ(second->labels().labelsComputed(), 0u);

  // Other extra poses: the labels file of the grid does not apply.
  options.poses.pop_back();
  EXPECT_EQ(ArmSpace::load(scene, options)->info().labelsLoaded, 0u);
}

/// Two objects, each from a grid pose to another (its scene is set by the caller).
world::Problem twoObjectsOnTheGrid() {
  const std::vector<std::pair<TypeId, Eigen::Isometry3d>> grid = ShelfGrid::gridPoses();
  world::Problem problem;
  problem.objects.push_back({"a", 0, grid[1].second, grid[6].second});
  problem.objects.push_back({"b", 0, grid[9].second, grid[4].second});
  return problem;
}

TEST(ArmSpace, AProblemOfMorePosesThanItsEnvironmentIsLabelledByItsSearches) {
  // Before: a problem's own poses were labelled on every edge before its method started, whatever
  // their number: 500 objects spent 52 s there before a search of a 5 s limit.
  testing::ArmTestDir dir;
  ArmSpaceOptions options;
  options.cacheDirectory = dir.file("cache");
  options.roadmap.vertices = 120;
  const std::string scene = dir.scene("shelf-deep", 0.1, 2);
  const std::vector<std::pair<TypeId, Eigen::Isometry3d>> grid = ShelfGrid::gridPoses();
  // Poses of the grid shifted by a millimetre at a time: new poses, reachable as the grid's.
  const auto addShifted = [&](ArmSpace& space, std::size_t count) {
    std::size_t added = 0;
    for (int k = 1; added < count && k < 50; ++k)
      for (const auto& [type, X] : grid) {
        if (added == count) break;
        Eigen::Isometry3d shifted = X;
        shifted.translation().x() += 0.001 * k;
        try {
          space.addPose(type, shifted);
          ++added;
        } catch (const Error&) {  // one the arm cannot reach is no problem's pose
        }
      }
    return added;
  };
  const std::unique_ptr<ArmSpace> few = ArmSpace::load(scene, options);
  few->prepareLabels(ArmSpace::LabelPolicy::Everything);
  ASSERT_EQ(addShifted(*few, 2), 2u);
  EXPECT_EQ(few->prepareLabels(ArmSpace::LabelPolicy::Automatic).policy,
            ArmSpace::LabelPolicy::AddedPoses);
  const std::unique_ptr<ArmSpace> many = ArmSpace::load(scene, options);
  ASSERT_TRUE(many->environmentLabelled());
  const auto base = static_cast<std::size_t>(many->basePoseCount());
  ASSERT_EQ(addShifted(*many, base + 1), base + 1);
  EXPECT_EQ(many->prepareLabels(ArmSpace::LabelPolicy::Automatic).policy,
            ArmSpace::LabelPolicy::OnRequest);
}

TEST(ArmSpace, AProblemsPosesAreLabelledOnceAndLoadedFromTheCacheNextTime) {
  testing::ArmTestDir dir;
  ArmSpaceOptions options;
  options.cacheDirectory = dir.file("cache");
  options.roadmap.vertices = 120;
  const std::string scene = dir.scene("shelf-deep", 0.1, 2);
  world::Problem problem = twoObjectsOnTheGrid();
  auto solveSetup = [&]() {
    std::unique_ptr<ArmSpace> space = ArmSpace::load(scene, options);
    space->prepareLabels(ArmSpace::LabelPolicy::Everything);
    problem.scene = space->armWorld().scenePtr();
    space->instance(problem);
    return space;
  };
  const std::unique_ptr<ArmSpace> first = solveSetup();
  ASSERT_GT(first->poseCount(), static_cast<std::size_t>(first->basePoseCount()));
  const ArmSpace::PreparedLabels computed = first->prepareLabels(ArmSpace::LabelPolicy::AddedPoses);
  EXPECT_EQ(computed.loaded, 0u);
  EXPECT_GT(computed.computed, 0u);

  const std::unique_ptr<ArmSpace> second = solveSetup();
  const ArmSpace::PreparedLabels loaded = second->prepareLabels(ArmSpace::LabelPolicy::AddedPoses);
  EXPECT_GT(loaded.loaded, 0u);
  EXPECT_EQ(loaded.computed, 0u) << "every entry came from the cache";
  ASSERT_EQ(second->graph().edgeCount(), first->graph().edgeCount());
  std::size_t addedHits = 0;
  for (const roadmap::LabelMode& mode : first->labels().usedModes())
    for (EdgeId e = 0; e < static_cast<EdgeId>(first->graph().edgeCount()); ++e) {
      const roadmap::EdgeLabels a = first->labels().labels(e, mode, Termination::never());
      const roadmap::EdgeLabels b = second->labels().labels(e, mode, Termination::never());
      ASSERT_EQ(a.blocked, b.blocked) << "edge " << e;
      const std::vector<PoseId> got(b.poses.begin(), b.poses.end());
      ASSERT_EQ(std::vector<PoseId>(a.poses.begin(), a.poses.end()), got) << "edge " << e;
      addedHits += static_cast<std::size_t>(std::count_if(
          got.begin(), got.end(), [&](PoseId p) { return p >= first->basePoseCount(); }));
    }
  EXPECT_GT(addedHits, 0u) << "the added poses are labels of some edges";
  EXPECT_EQ(second->labels().labelsComputed(), 0u);
  EXPECT_EQ(first->labels().labelsComputed(), 0u)
      << "prepareLabels(AddedPoses) labelled everything";

  // A damaged file is rejected and the labels computed again.
  std::vector<std::string> added;
  for (const auto& f : std::filesystem::directory_iterator(dir.file("cache")))
    if (f.path().extension() == ".added") added.push_back(f.path().string());
  ASSERT_EQ(added.size(), 1u);
  std::filesystem::resize_file(added[0], std::filesystem::file_size(added[0]) - 9);
  EXPECT_GT(solveSetup()->prepareLabels(ArmSpace::LabelPolicy::AddedPoses).computed, 0u);
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(ArmSpace, ANewScenesLabelsAndAProblemsPosesAreLabelledInOnePassAsInTwo) {
  testing::ArmTestDir dir;
  const std::string scene = dir.scene("shelf-deep", 0.1, 2);
  world::Problem problem = twoObjectsOnTheGrid();
  // Two passes (the environment precomputed on load, then the problem's poses) in one cache
  // directory, one pass in another.
  auto armWorld = [&](const std::string& cache, bool precompute) {
    ArmSpaceOptions options;
    options.cacheDirectory = dir.file(cache);
    options.roadmap.vertices = 120;
    std::unique_ptr<ArmSpace> space = ArmSpace::load(scene, options);
    if (precompute) space->prepareLabels(ArmSpace::LabelPolicy::Everything);
    problem.scene = space->armWorld().scenePtr();
    space->instance(problem);
    return space;
  };
  const std::unique_ptr<ArmSpace> twoPass = armWorld("two", true);
  EXPECT_GT(twoPass->prepareLabels(ArmSpace::LabelPolicy::AddedPoses).computed, 0u);

  const std::unique_ptr<ArmSpace> onePass = armWorld("one", false);
  ASSERT_GT(onePass->poseCount(), static_cast<std::size_t>(onePass->basePoseCount()));
  EXPECT_EQ(onePass->info().labelsLoaded, 0u);
  const ArmSpace::PreparedLabels one = onePass->prepareLabels(ArmSpace::LabelPolicy::Everything);
  const std::size_t modes = onePass->labels().usedModes().size();
  EXPECT_EQ(one.computed, onePass->graph().edgeCount() * modes) << "every edge in every mode";
  EXPECT_EQ(one.environmentSaved, onePass->baseEdgeCount() * modes);
  EXPECT_EQ(onePass->labels().labelsComputed(), 0u);
  ASSERT_EQ(onePass->graph().edgeCount(), twoPass->graph().edgeCount());
  for (const roadmap::LabelMode& mode : twoPass->labels().usedModes())
    for (EdgeId e = 0; e < static_cast<EdgeId>(twoPass->graph().edgeCount()); ++e) {
      const roadmap::EdgeLabels a = twoPass->labels().labels(e, mode, Termination::never());
      const roadmap::EdgeLabels b = onePass->labels().labels(e, mode, Termination::never());
      ASSERT_EQ(a.blocked, b.blocked) << "edge " << e;
      ASSERT_EQ(std::vector<PoseId>(a.poses.begin(), a.poses.end()),
                std::vector<PoseId>(b.poses.begin(), b.poses.end()))
          << "edge " << e;
    }
  EXPECT_EQ(onePass->labels().labelsComputed(), 0u);

  // The files one pass wrote are the two passes' files: the next solve loads both, computes
  // nothing and saves nothing.
  for (const char* extension : {".labels", ".added"}) {
    std::vector<std::string> files[2];
    for (int i = 0; i < 2; ++i)
      for (const auto& f : std::filesystem::directory_iterator(dir.file(i == 0 ? "two" : "one")))
        if (f.path().extension() == extension) files[i].push_back(f.path().string());
    ASSERT_EQ(files[0].size(), 1u) << extension;
    ASSERT_EQ(files[1].size(), 1u) << extension;
    EXPECT_EQ(fileBytes(files[0][0]), fileBytes(files[1][0])) << extension;
  }
  const std::unique_ptr<ArmSpace> next = armWorld("one", false);
  EXPECT_GT(next->info().labelsLoaded, 0u);
  const ArmSpace::PreparedLabels again = next->prepareLabels(ArmSpace::LabelPolicy::Everything);
  EXPECT_GT(again.loaded, 0u);
  EXPECT_EQ(again.computed, 0u);
  EXPECT_EQ(again.environmentSaved, 0u);
}

/// For every (edge, mode) `from` has cached for every pose, `to` has the same cached.
void expectCachedIn(ArmSpace& from, ArmSpace& to, const char* what) {
  ASSERT_EQ(from.graph().edgeCount(), to.graph().edgeCount());
  const auto poses = static_cast<PoseId>(from.poseCount());
  std::size_t compared = 0;
  for (const roadmap::LabelMode& mode : from.labels().usedModes())
    for (EdgeId e = 0; e < static_cast<EdgeId>(from.graph().edgeCount()); ++e) {
      PoseId covered = -1, toCovered = -1;
      const roadmap::EdgeLabels a = from.labels().cached(e, mode, covered);
      if (covered < poses && !(covered >= 0 && a.blocked)) continue;
      const roadmap::EdgeLabels b = to.labels().cached(e, mode, toCovered);
      ASSERT_TRUE(toCovered >= poses || (toCovered >= 0 && b.blocked)) << what << ": edge " << e;
      ASSERT_EQ(a.blocked, b.blocked) << what << ": edge " << e;
      ASSERT_EQ(std::vector<PoseId>(a.poses.begin(), a.poses.end()),
                std::vector<PoseId>(b.poses.begin(), b.poses.end()))
          << what << ": edge " << e;
      ++compared;
    }
  EXPECT_GT(compared, 0u) << what;
}

TEST(ArmSpace, LabelsTheSearchesComputeAreKeptAndABoundLabelsTheRestAtOnce) {
  testing::ArmTestDir dir;
  const std::string scene = dir.scene("shelf-deep", 0.1, 2);
  world::Problem problem = twoObjectsOnTheGrid();
  Instance instance;
  auto armWorld = [&](const std::string& cache) {
    ArmSpaceOptions options;
    options.cacheDirectory = dir.file(cache);
    options.roadmap.vertices = 120;
    std::unique_ptr<ArmSpace> space = ArmSpace::load(scene, options);
    problem.scene = space->armWorld().scenePtr();
    instance = space->instance(problem);
    EXPECT_EQ(space->prepareLabels(ArmSpace::LabelPolicy::Automatic).policy,
              ArmSpace::LabelPolicy::OnRequest);
    space->setLazyLabelLimit(0);  // edge by edge: the bound is tested below
    return space;
  };
  // Object o to its goal, the other's poses soft.
  auto query = [&](ObjectId o) {
    MoveQuery q;
    q.object = o;
    q.from = instance.start[o];
    q.to = instance.goal[o];
    q.soft = {instance.start[1 - o], instance.goal[1 - o]};
    q.strategy = mcr::Strategy::Greedy;
    return q;
  };

  const std::unique_ptr<ArmSpace> first = armWorld("lazy");
  EXPECT_FALSE(first->environmentLabelled());
  const MoveResult firstMove = first->findMove(query(0), Termination::never());
  ASSERT_TRUE(firstMove.found);
  const std::uint64_t computed = first->labels().labelsComputed();
  EXPECT_GT(computed, 0u);
  EXPECT_FALSE(first->environmentLabelled()) << "the query labelled every edge";
  const std::size_t saved = first->saveComputedLabels();
  EXPECT_GT(saved, 0u);

  // The next run loads what the first computed, the added poses' labels on the base edges too,
  // and its query computes nothing.
  const std::unique_ptr<ArmSpace> second = armWorld("lazy");
  EXPECT_EQ(second->info().labelsLoaded, saved);
  expectCachedIn(*first, *second, "reloaded");
  const MoveResult again = second->findMove(query(0), Termination::never());
  EXPECT_EQ(second->labels().labelsComputed(), 0u);
  EXPECT_EQ(again.labels, firstMove.labels);
  EXPECT_DOUBLE_EQ(again.length, firstMove.length);

  // Two runs that loaded the same file and labelled different edges: the file keeps both.
  const std::unique_ptr<ArmSpace> one = armWorld("merged");
  const std::unique_ptr<ArmSpace> other = armWorld("merged");
  ASSERT_TRUE(one->findMove(query(0), Termination::never()).found);
  ASSERT_TRUE(other->findMove(query(1), Termination::never()).found);
  one->saveComputedLabels();
  other->saveComputedLabels();
  const std::unique_ptr<ArmSpace> both = armWorld("merged");
  expectCachedIn(*one, *both, "the first run's labels");
  expectCachedIn(*other, *both, "the second run's labels");

  // With a bound of one label computed on request, the query's second request brings every
  // other label in one pass.
  const std::unique_ptr<ArmSpace> bounded = armWorld("bounded");
  bounded->setLazyLabelLimit(1);
  const MoveResult boundedMove = bounded->findMove(query(0), Termination::never());
  EXPECT_TRUE(bounded->environmentLabelled());
  EXPECT_EQ(bounded->labels().labelsComputed(), 1u) << "the rest was labelled in bulk";
  EXPECT_EQ(boundedMove.labels, firstMove.labels);
  EXPECT_DOUBLE_EQ(boundedMove.length, firstMove.length);

  // A query told to stop ends that pass too: the rest stays to be labelled on request.
  const std::unique_ptr<ArmSpace> cut = armWorld("cut");
  ASSERT_TRUE(cut->findMove(query(0), Termination::never()).found);
  const std::uint64_t before = cut->labels().labelsComputed();
  cut->setLazyLabelLimit(1);
  cut->findMove(query(1), Termination::afterWork(0));
  EXPECT_GT(cut->labels().labelsComputed(), before) << "the query asked for a label";
  EXPECT_FALSE(cut->environmentLabelled());
}

TEST(ArmSpace, MeetsTheManipulationSpaceContract) {
  ShelfGrid& s = ShelfGrid::get();
  testing::expectPoseGeometry(*s.space, {0});
  // Along the open front row, past the back row, the row behind counted.
  testing::ConformanceQuery c;
  c.from = s.grid[0];
  c.to = s.grid[3];
  c.hard = {s.grid[8], s.grid[10]};
  c.soft = {s.grid[4], s.grid[5], s.grid[6], s.grid[7]};
  testing::expectMoveQueries(*s.space, c);
}

TEST(ArmSpace, InstanceOfAProblemAddsItsPoses) {
  ShelfGrid& s = ShelfGrid::get();
  ArmSpace& space = *s.space;
  world::Problem problem;
  problem.scene = space.armWorld().scenePtr();
  problem.objects.push_back(
      {"a", 0, world::makePlacement(0.62, 0.20, 0.80), world::makePlacement(0.70, 0.40, 0.80)});
  problem.objects.push_back(
      {"b", 0, space.posePool().X_WO(s.grid[5]), world::makePlacement(0.62, 0.30, 0.80)});
  const Instance instance = space.instance(problem);
  ASSERT_EQ(instance.objectCount(), 2u);
  EXPECT_EQ(instance.start[1], s.grid[5]) << "a pose of the pool is found, not added again";
  for (ObjectId o = 0; o < 2; ++o)
    for (PoseId p : {instance.start[o], instance.goal[o]}) {
      const auto& reachable = space.reachablePoses(0);
      EXPECT_NE(std::find(reachable.begin(), reachable.end(), p), reachable.end());
    }
  problem.objects[0].goal = world::makePlacement(0.71, 0.575, 0.80);
  EXPECT_EQ(kindOf([&] { space.instance(problem); }), ErrorKind::Unreachable);
}

}  // namespace
}  // namespace rearrange
