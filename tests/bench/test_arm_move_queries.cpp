// 200 whole-move MCR queries on the tabletop (small roadmap, benchmark instances with 8 and 16
// objects: each object not at its goal from its start to its goal, the others' starts and goals soft, as fmRS
// asks them), answered greedily and exactly, and 200 feasible ones (the others' starts hard, as
// mRS asks them). Each is answered twice: by ArmSpace, whose searches read the labels in the
// graph's adjacency order (roadmap::AdjacentLabels), and by the same search reading every edge's
// labels from the label source one by one. The answers (found, labels, length, grasps and
// waypoints) must be the same.
//
// The environment is built with a small roadmap and cached under the system temporary folder,
// like the other arm benchmark environment tests.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "rearrange/bench/arm_benchmark_environment.hpp"
#include "rearrange/mcr/move_search.hpp"
#include "rearrange/primitives/move_check.hpp"
#include "rearrange/roadmap/label_source.hpp"

namespace rearrange::bench {
namespace {

namespace fs = std::filesystem;

/// The labels of another source, read edge by edge: no adjacency view.
class EdgeByEdgeLabels final : public roadmap::LabelSource {
 public:
  explicit EdgeByEdgeLabels(roadmap::LabelSource& source) : source_(source) {}
  roadmap::EdgeLabels labels(EdgeId edge, const roadmap::LabelMode& mode,
                             const Termination& termination) override {
    return source_.labels(edge, mode, termination);
  }
  std::uint64_t labelsComputed() const override { return source_.labelsComputed(); }

 private:
  roadmap::LabelSource& source_;
};

ArmBenchmarkEnvironment& tabletop() {
  static std::unique_ptr<ArmBenchmarkEnvironment> env = [] {
    EnvironmentOptions o;
    o.dataDir = REARRANGE_DATA_DIR;
    o.cacheDir = (fs::temp_directory_path() / "rearrange_cli_test_cache").string();
    o.roadmapVertices = 300;
    o.quiet = true;
    return std::make_unique<ArmBenchmarkEnvironment>("tabletop", o);
  }();
  return *env;
}

/// fmRS's queries of instances with 8 and 16 objects (seeds 1, 2, ...), objects already at
/// their goal left out, until there are 200, and each one's feasible form (the other objects'
/// starts hard, as mRS asks it).
struct ArmQueries {
  std::vector<MoveQuery> mcr, feasible;
};
ArmQueries armQueries(ArmBenchmarkEnvironment& env) {
  ArmQueries queries;
  for (std::uint64_t seed = 1; queries.mcr.size() < 200; ++seed)
    for (int k : {8, 16}) {
      const Instance in = env.makeInstance(k, seed);
      for (ObjectId o = 0; o < static_cast<ObjectId>(in.objectCount()); ++o) {
        if (in.start[o] == in.goal[o] || queries.mcr.size() == 200) continue;
        MoveQuery q;
        q.object = o;
        q.from = in.start[o];
        q.to = in.goal[o];
        for (ObjectId j = 0; j < static_cast<ObjectId>(in.objectCount()); ++j)
          if (j != o) q.soft.insert(q.soft.end(), {in.start[j], in.goal[j]});
        queries.mcr.push_back(q);
        queries.feasible.push_back(feasibleQuery(in.start, o, in.goal[o]));
      }
    }
  return queries;
}

void expectSameAnswer(const MoveResult& a, const MoveResult& b, const std::string& what) {
  ASSERT_EQ(a.found, b.found) << what;
  EXPECT_EQ(a.counters.nodesExpanded, b.counters.nodesExpanded) << what;
  if (!a.found) return;
  EXPECT_EQ(a.labels, b.labels) << what;
  EXPECT_EQ(a.length, b.length) << what;
  EXPECT_EQ(a.move.grasp, b.move.grasp) << what;
  EXPECT_EQ(a.move.placeGrasp, b.move.placeGrasp) << what;
  for (const auto& [x, y] : {std::pair<const JointPath*, const JointPath*>{&a.move.transitIn,
                                                                          &b.move.transitIn},
                             {&a.move.transfer, &b.move.transfer},
                             {&a.move.transitOut, &b.move.transitOut}}) {
    ASSERT_EQ(x->size(), y->size()) << what;
    for (std::size_t i = 0; i < x->size(); ++i) EXPECT_EQ((*x)[i], (*y)[i]) << what;
  }
}

TEST(ArmMoveQueries, AdjacencyOrderedLabelsGiveTheAnswersOfEdgeByEdgeLabels) {
  ArmBenchmarkEnvironment& env = tabletop();
  ArmSpace& space = env.armSpace();
  const ArmQueries all = armQueries(env);
  const std::vector<MoveQuery>& queries = all.mcr;
  ASSERT_EQ(queries.size(), 200u);

  // The environment is precomputed, so its searches read the adjacency view in every mode, and
  // nothing is labelled during the queries (both ways read the same labels).
  const auto everyModeViewed = [&] {
    for (const roadmap::LabelMode& mode : space.labels().usedModes())
      if (!space.labels().adjacentLabels(space.graph(), mode)) return false;
    return true;
  };
  ASSERT_TRUE(everyModeViewed());
  const std::uint64_t computedBefore = space.labels().labelsComputed();

  EdgeByEdgeLabels edgeByEdge(space.labels());
  mcr::LayeredSearch search;
  int found = 0, withLabels = 0, greedyAboveExact = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const TypeId type = space.posePool().type(queries[i].from);
    const std::vector<GraspId>& classes = space.graspSet(type).graspClasses();
    MoveResult exact;
    for (const MoveQuery& q : {queries[i].with(mcr::Strategy::Exact),
                               queries[i].with(mcr::Strategy::Greedy), all.feasible[i]}) {
      const std::string what =
          "query " + std::to_string(i) + " " + mcr::strategyName(q.strategy);
      const MoveResult viewed = space.findMove(q, Termination::never());
      const MoveResult direct =
          mcr::findMove(search, space.graph(), edgeByEdge, q, type, classes);
      expectSameAnswer(viewed, direct, what);
      if (q.strategy == mcr::Strategy::Exact) exact = viewed;
      if (q.strategy == mcr::Strategy::Greedy) {
        found += viewed.found;
        withLabels += !viewed.labels.empty();
        ASSERT_EQ(exact.found, viewed.found) << what;
        EXPECT_LE(exact.labels.size(), viewed.labels.size()) << what;
        greedyAboveExact += exact.labels.size() < viewed.labels.size();
      }
    }
  }
  EXPECT_EQ(space.labels().labelsComputed(), computedBefore);
  EXPECT_TRUE(everyModeViewed());
  // The queries are not trivial: most have a move, many of them through other objects.
  EXPECT_GE(found, 150) << "of 200";
  EXPECT_GE(withLabels, 100) << "of " << found;
  RecordProperty("found", found);
  RecordProperty("withLabels", withLabels);
  RecordProperty("greedyAboveExact", greedyAboveExact);
}

// The pose distance bounds change the order in which states are expanded, not what an exact or
// feasible answer costs: the same labels and length, with fewer states expanded in all.
TEST(ArmMoveQueries, PoseDistanceBoundsKeepExactAndFeasibleAnswersAndExpandFewerStates) {
  ArmBenchmarkEnvironment& env = tabletop();
  ArmSpace& space = env.armSpace();
  const ArmQueries all = armQueries(env);
  const std::vector<MoveQuery>& queries = all.mcr;
  mcr::LayeredSearch withPoses, landmarksOnly;
  landmarksOnly.setPoseDistanceBounds(false);
  std::uint64_t expandedWith = 0, expandedWithout = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const TypeId type = space.posePool().type(queries[i].from);
    const std::vector<GraspId>& classes = space.graspSet(type).graspClasses();
    for (const MoveQuery& q : {queries[i].with(mcr::Strategy::Exact), all.feasible[i]}) {
      const std::string what =
          "query " + std::to_string(i) + " " + mcr::strategyName(q.strategy);
      const MoveResult a = mcr::findMove(withPoses, space.graph(), space.labels(), q, type, classes);
      const MoveResult b =
          mcr::findMove(landmarksOnly, space.graph(), space.labels(), q, type, classes);
      ASSERT_EQ(a.found, b.found) << what;
      expandedWith += a.counters.nodesExpanded;
      expandedWithout += b.counters.nodesExpanded;
      if (!a.found) continue;
      EXPECT_EQ(a.labels.size(), b.labels.size()) << what;
      EXPECT_NEAR(a.length, b.length, 1e-9 * b.length) << what;
    }
  }
  EXPECT_LT(expandedWith, expandedWithout);
  RecordProperty("expandedWithPoseBounds", static_cast<int>(expandedWith));
  RecordProperty("expandedLandmarksOnly", static_cast<int>(expandedWithout));
}

// Searching the transit-in from the object's grasps back to home keeps what a feasible answer
// costs and whether a greedy one exists, and expands fewer states than searching it from home.
TEST(ArmMoveQueries, TransitInFromTheGraspsKeepsFeasibleAnswersAndExpandsFewerStates) {
  ArmBenchmarkEnvironment& env = tabletop();
  ArmSpace& space = env.armSpace();
  const ArmQueries all = armQueries(env);
  mcr::LayeredSearch fromTheGrasps, forwards;
  forwards.setStartLayerFromItsEnds(false);
  std::uint64_t expandedFromTheGrasps = 0, expandedForwards = 0;
  int greedyLabelsFromTheGrasps = 0, greedyLabelsForwards = 0;
  for (std::size_t i = 0; i < all.mcr.size(); ++i) {
    const TypeId type = space.posePool().type(all.mcr[i].from);
    const std::vector<GraspId>& classes = space.graspSet(type).graspClasses();
    for (const MoveQuery& q : {all.mcr[i].with(mcr::Strategy::Greedy), all.feasible[i]}) {
      const std::string what =
          "query " + std::to_string(i) + " " + mcr::strategyName(q.strategy);
      const MoveResult a =
          mcr::findMove(fromTheGrasps, space.graph(), space.labels(), q, type, classes);
      const MoveResult b = mcr::findMove(forwards, space.graph(), space.labels(), q, type, classes);
      ASSERT_EQ(a.found, b.found) << what;
      expandedFromTheGrasps += a.counters.nodesExpanded;
      expandedForwards += b.counters.nodesExpanded;
      if (!a.found) continue;
      ASSERT_TRUE(a.move.transitIn.front() == space.graph().configuration(space.graph().home()))
          << what;
      if (q.strategy == mcr::Strategy::Feasible) {
        EXPECT_NEAR(a.length, b.length, 1e-9 * b.length) << what;
      } else {
        greedyLabelsFromTheGrasps += static_cast<int>(a.labels.size());
        greedyLabelsForwards += static_cast<int>(b.labels.size());
      }
    }
  }
  EXPECT_LT(expandedFromTheGrasps, expandedForwards);
  RecordProperty("expandedFromTheGrasps", static_cast<int>(expandedFromTheGrasps));
  RecordProperty("expandedForwards", static_cast<int>(expandedForwards));
  RecordProperty("greedyLabelsFromTheGrasps", greedyLabelsFromTheGrasps);
  RecordProperty("greedyLabelsForwards", greedyLabelsForwards);
}

}  // namespace
}  // namespace rearrange::bench
