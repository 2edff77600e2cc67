#include "rearrange/world/plan_io.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/core/rng.hpp"
#include "world/json_reader.hpp"

#include "support/error_of.hpp"
#include "support/temp_dir.hpp"

using namespace rearrange;
using namespace rearrange::world;
using rearrange::testing::contains;
using rearrange::testing::errorOf;
using rearrange::testing::TempDir;

namespace {

const std::string kData = REARRANGE_DATA_DIR;

JointPath randomPath(Rng& rng, int waypoints) {
  JointPath path;
  for (int i = 0; i < waypoints; ++i) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = rng.uniform(-3.0, 3.0);
    path.push_back(q);
  }
  return path;
}

/// A problem on the tabletop, its pool and instance, and a plan of arbitrary moves over it.
struct Fixture {
  TempDir dir;
  Problem problem;
  PosePool pool;
  Instance instance;
  Plan plan;

  Fixture()
      : problem(Problem::load(dir.write("grid_2.json", R"({"scene": ")" + kData +
                                                           R"(/scenes/tabletop.json", "objects": [
          {"name": "a", "type": "cylinder", "start": {"x": 0.61, "y": 0.1}, "goal": {"x": 0.7, "y": 0.3}},
          {"name": "b", "type": "cylinder", "start": {"x": 0.6, "y": 0.2}, "goal": {"x": 0.6, "y": 0.4, "yaw": 1.0}}]})"))),
        pool(PosePool::generate(problem.scene)),
        instance(problem.toInstance(pool)) {
    Rng rng(3);
    for (ObjectId o : {1, 0, 1}) {
      Move m;
      m.object = o;
      m.from = o == 1 && !plan.moves.empty() ? 17 : instance.start[o];
      m.to = o == 1 && !plan.moves.empty() ? instance.goal[o] : 17;
      m.grasp = static_cast<GraspId>(rng.index(12));
      m.placeGrasp = static_cast<GraspId>(rng.index(12));
      m.transitIn = randomPath(rng, 3);
      m.transfer = randomPath(rng, 5);
      m.transitOut = randomPath(rng, 2);
      plan.moves.push_back(m);
    }
  }

  /// Writes the plan, edits its JSON with `edit`, and writes it back.
  std::string editedPlan(const std::function<void(nlohmann::json&)>& edit) {
    const std::string path = dir.file("plan.json");
    writePlan(path, plan, problem, pool);
    nlohmann::json j = readJsonFile(path);
    edit(j);
    writeFileAtomically(path, j.dump());
    return path;
  }
};

}  // namespace

TEST(PlanIo, RoundTripsExactly) {
  Fixture f;
  const std::string path = f.dir.file("plan.json");
  writePlan(path, f.plan, f.problem, f.pool);
  const PlanFile read = readPlan(path);
  EXPECT_EQ(read.source, path);
  EXPECT_EQ(read.problemFile, "grid_2.json");
  EXPECT_EQ(read.problemFingerprint, f.problem.fingerprint());
  ASSERT_EQ(read.plan.moves.size(), f.plan.moves.size());
  ASSERT_EQ(read.records.size(), f.plan.moves.size());
  for (std::size_t i = 0; i < f.plan.moves.size(); ++i) {
    const Move& a = f.plan.moves[i];
    const Move& b = read.plan.moves[i];
    EXPECT_EQ(b.object, a.object);
    EXPECT_EQ(b.from, a.from);
    EXPECT_EQ(b.to, a.to);
    EXPECT_EQ(b.grasp, a.grasp);
    EXPECT_EQ(b.placeGrasp, a.placeGrasp);
    EXPECT_EQ(b.transitIn, a.transitIn);  // bit-exact doubles
    EXPECT_EQ(b.transfer, a.transfer);
    EXPECT_EQ(b.transitOut, a.transitOut);
    EXPECT_EQ(read.records[i].objectName,
              f.problem.objects[static_cast<std::size_t>(a.object)].name);
    EXPECT_TRUE(read.records[i].X_WFrom.isApprox(f.pool.X_WO(a.from), 1e-12));
    EXPECT_TRUE(read.records[i].X_WTo.isApprox(f.pool.X_WO(a.to), 1e-12));
  }
  EXPECT_NO_THROW(checkPlanMatches(read, f.problem, f.pool));
  // An empty plan round-trips too.
  writePlan(path, Plan{}, f.problem, f.pool);
  EXPECT_TRUE(readPlan(path).plan.moves.empty());
}

TEST(PlanIo, APlanFileReadAndWrittenBackIsTheSameFile) {
  Fixture f;
  const std::string path = f.dir.file("plan.json"), again = f.dir.file("again.json");
  writePlan(path, f.plan, f.problem, f.pool);
  writePlan(again, readPlan(path));
  EXPECT_EQ(readTextFile(again), readTextFile(path));
  // makePlanFile() is what writePlan() of a plan records.
  const PlanFile made = makePlanFile(f.plan, f.problem, f.pool);
  EXPECT_TRUE(made.source.empty());
  writePlan(again, made);
  EXPECT_EQ(readTextFile(again), readTextFile(path));
  PlanFile truncated = made;
  truncated.records.pop_back();
  EXPECT_EQ(errorOf([&] { writePlan(again, truncated); }).kind(), ErrorKind::InvalidArgument);
}

TEST(PlanIo, MismatchedProblemOrPoolIsDetected) {
  Fixture f;
  const std::string path = f.dir.file("plan.json");
  writePlan(path, f.plan, f.problem, f.pool);
  const PlanFile read = readPlan(path);

  Problem other = f.problem;
  other.objects[1].goal = makePlacement(0.6, 0.45, 0.8);
  const Error fingerprint = errorOf([&] { checkPlanMatches(read, other, f.pool); });
  EXPECT_EQ(fingerprint.kind(), ErrorKind::Mismatch);
  EXPECT_EQ(fingerprint.source(), path);

  // A pool whose pose 17 lies elsewhere (another seed, another grid).
  Scene shifted = *f.problem.scene;
  shifted.posePool.gridSpacing = 0.06;
  const PosePool otherPool = PosePool::generate(std::make_shared<const Scene>(shifted));
  const Error pose = errorOf([&] { checkPlanMatches(read, f.problem, otherPool); });
  EXPECT_EQ(pose.kind(), ErrorKind::Mismatch);
  EXPECT_TRUE(contains(pose.reason(), "moves[0]")) << pose.reason();
}

TEST(PlanIo, WriterRejectsMovesOutsideTheProblem) {
  Fixture f;
  f.plan.moves[1].object = 5;
  EXPECT_EQ(errorOf([&] { writePlan(f.dir.file("p.json"), f.plan, f.problem, f.pool); }).kind(),
            ErrorKind::InvalidArgument);
  f.plan.moves[1].object = 0;
  f.plan.moves[2].transfer[1] = Eigen::VectorXd::Zero(6);
  const Error e = errorOf([&] { writePlan(f.dir.file("p.json"), f.plan, f.problem, f.pool); });
  EXPECT_TRUE(contains(e.reason(), "moves[2]")) << e.reason();
  EXPECT_FALSE(std::filesystem::exists(f.dir.file("p.json")));
}

TEST(PlanIo, ParsePlanReadsTextAsTheFileItNames) {
  Fixture f;
  const std::string path = f.dir.file("plan.json");
  writePlan(path, f.plan, f.problem, f.pool);
  const PlanFile read = parsePlan(readTextFile(path), "elsewhere.json");
  EXPECT_EQ(read.source, "elsewhere.json");
  EXPECT_EQ(read.plan.moves.size(), f.plan.moves.size());
  EXPECT_NO_THROW(checkPlanMatches(read, f.problem, f.pool));
  const Error e = errorOf([&] { parsePlan("[", "elsewhere.json"); });
  EXPECT_EQ(e.kind(), ErrorKind::Parse);
  EXPECT_EQ(e.source(), "elsewhere.json");
}

TEST(PlanIo, MalformedFileIsParse) {
  Fixture f;
  const std::string path = f.dir.write("plan.json", R"({"format": "rearrange-plan", "moves": [)");
  const Error e = errorOf([&] { readPlan(path); });
  EXPECT_EQ(e.kind(), ErrorKind::Parse);
  EXPECT_EQ(e.source(), path);
}

TEST(PlanIo, SchemaErrorsNameTheMove) {
  Fixture f;
  struct Case {
    const char* expected;
    std::function<void(nlohmann::json&)> edit;
  };
  const std::vector<Case> cases = {
      {"moves[1]", [](nlohmann::json& j) { j["moves"][1].erase("grasp"); }},
      {"moves[2].from.pose", [](nlohmann::json& j) { j["moves"][2]["from"]["pose"] = "17"; }},
      {"moves[0].transfer[3]", [](nlohmann::json& j) { j["moves"][0]["transfer"][3].erase(0); }},
      {"moves[2].transit_in[0]",
       [](nlohmann::json& j) { j["moves"][2]["transit_in"][0] = {1, 2, 3, 4, 5, 6}; }},
      {"moves[1].object", [](nlohmann::json& j) { j["moves"][1]["object"] = -1; }},
      {"moves[0].to.yaw", [](nlohmann::json& j) { j["moves"][0]["to"]["yaw"] = true; }},
      {"moves[1]", [](nlohmann::json& j) { j["moves"][1]["speed"] = 1; }},
      {"format", [](nlohmann::json& j) { j["format"] = "other"; }},
      {"problem", [](nlohmann::json& j) { j["problem"].erase("fingerprint"); }},
      {"moves", [](nlohmann::json& j) { j["moves"] = 3; }},
  };
  for (const Case& c : cases) {
    const std::string path = f.editedPlan(c.edit);
    const Error e = errorOf([&] { readPlan(path); });
    EXPECT_EQ(e.kind(), ErrorKind::Schema) << c.expected;
    EXPECT_EQ(e.source(), path);
    EXPECT_TRUE(contains(e.reason(), c.expected)) << e.reason();
  }
}
