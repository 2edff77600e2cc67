#include "rearrange/world/problem.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "rearrange/core/error.hpp"

#include "support/error_of.hpp"
#include "support/temp_dir.hpp"

using namespace rearrange;
using namespace rearrange::world;
using rearrange::testing::contains;
using rearrange::testing::errorOf;
using rearrange::testing::TempDir;

namespace {

const std::string kData = REARRANGE_DATA_DIR;
const std::string kTabletop = kData + "/scenes/tabletop.json";

/// A problem on `scene` with the given objects array.
std::string problemText(const std::string& objects, const std::string& scene = kTabletop) {
  return R"({"scene": ")" + scene + R"(", "objects": )" + objects + "}";
}

/// Two cylinders on the tabletop; `a` and `b` replace the start/goal of the objects.
std::string twoObjects(const std::string& aStart = R"({"x": 0.6, "y": 0.1})",
                       const std::string& aGoal = R"({"x": 0.7, "y": 0.3})",
                       const std::string& bStart = R"({"x": 0.6, "y": 0.2})",
                       const std::string& bGoal = R"({"x": 0.6, "y": 0.4})") {
  return R"([{"name": "a", "type": "cylinder", "start": )" + aStart + R"(, "goal": )" + aGoal +
         R"(}, {"name": "b", "type": "cylinder", "start": )" + bStart + R"(, "goal": )" + bGoal +
         "}]";
}

/// Loads `text` as a problem file in `dir`; returns the Error, checking that it names the file.
Error problemError(const TempDir& dir, const std::string& text) {
  const std::string path = dir.write("problem.json", text);
  const Error e = errorOf([&] { Problem::load(path); });
  EXPECT_EQ(e.source(), path) << e.what();
  return e;
}

}  // namespace

TEST(Problem, LoadsWithDefaultHeightAndYaw) {
  TempDir dir;
  const Problem p = Problem::load(dir.write(
      "p.json", problemText(twoObjects(R"({"x": 0.6, "y": 0.1})",
                                       R"({"x": 0.7, "y": 0.3, "z": 0.8, "yaw": 0.5})"))));
  ASSERT_EQ(p.objects.size(), 2u);
  EXPECT_EQ(p.scene->name, "tabletop");
  EXPECT_EQ(p.objects[0].name, "a");
  EXPECT_EQ(p.objects[0].type, p.scene->findType("cylinder"));
  EXPECT_TRUE(p.objects[0].start.translation().isApprox(Eigen::Vector3d(0.6, 0.1, 0.8)));
  EXPECT_NEAR(placementYaw(p.objects[0].start), 0.0, 1e-12);
  EXPECT_NEAR(placementYaw(p.objects[0].goal), 0.5, 1e-12);
}

TEST(Problem, SceneIsRelativeToTheProblemFile) {
  TempDir dir;
  dir.write("s.json", R"({"robot": {"urdf": "r.urdf", "planning": "r.json"},
      "support_regions": [{"name": "t", "center": [0, 0], "size": [1, 1], "z": 0.5}],
      "object_types": [{"name": "c", "shape": {"type": "cylinder", "radius": 0.03, "height": 0.2}}]})");
  std::filesystem::create_directory(dir.file("problems"));
  const Problem p = Problem::load(dir.write(
      "problems/p.json",
      R"({"scene": "../s.json", "objects": [{"name": "o", "type": "c", "start": {"x": 0, "y": 0}, "goal": {"x": 0.1, "y": 0}}]})"));
  EXPECT_EQ(p.scene->source, dir.file("s.json"));
  EXPECT_NEAR(p.objects[0].start.translation().z(), 0.5, 1e-12);
}

TEST(Problem, ParseReadsTextAsTheFileItNames) {
  const std::string text = R"({"scene": "../scenes/tabletop.json", "objects": [{"name": "o",
      "type": "cylinder", "start": {"x": 0.6, "y": 0.1}, "goal": {"x": 0.7, "y": 0.1}}]})";
  const std::string source = kData + "/problems/not_a_file.json";
  const Problem p = Problem::parse(text, source);
  EXPECT_EQ(p.source, source);
  EXPECT_EQ(p.scene->source, kTabletop);
  ASSERT_EQ(p.objects.size(), 1u);
  const Error e = errorOf([&] { Problem::parse("{\"scene\": 1}", source); });
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_EQ(e.source(), source);
}

TEST(Problem, SaveRoundTripsAndKeepsTheFingerprint) {
  TempDir dir;
  const Problem p = Problem::load(dir.write("p.json", problemText(twoObjects())));
  std::filesystem::create_directory(dir.file("out"));
  p.save(dir.file("out/copy.json"));
  const Problem q = Problem::load(dir.file("out/copy.json"));
  EXPECT_EQ(q.scene->source, p.scene->source);
  ASSERT_EQ(q.objects.size(), p.objects.size());
  for (std::size_t i = 0; i < p.objects.size(); ++i) {
    EXPECT_EQ(q.objects[i].name, p.objects[i].name);
    EXPECT_TRUE(q.objects[i].start.isApprox(p.objects[i].start, 1e-15));
    EXPECT_TRUE(q.objects[i].goal.isApprox(p.objects[i].goal, 1e-15));
  }
  EXPECT_EQ(q.fingerprint(), p.fingerprint());
  EXPECT_EQ(p.fingerprint().size(), 16u);
  Problem moved = p;
  moved.objects[1].goal = makePlacement(0.6, 0.41, 0.8);
  EXPECT_NE(moved.fingerprint(), p.fingerprint());
  Problem renamed = p;
  renamed.objects[0].name = "z";
  EXPECT_NE(renamed.fingerprint(), p.fingerprint());
}

TEST(Problem, ToInstanceAddsProblemPosesToThePool) {
  TempDir dir;
  const Problem p = Problem::load(dir.write(
      "p.json", problemText(twoObjects(R"({"x": 0.61, "y": 0.11})", R"({"x": 0.625, "y": 0.2})",
                                       R"({"x": 0.625, "y": 0.2})", R"({"x": 0.61, "y": 0.11})"))));
  PosePool pool = PosePool::generate(p.scene);
  const std::size_t before = pool.size();
  const Instance instance = p.toInstance(pool);
  ASSERT_EQ(instance.objectCount(), 2u);
  EXPECT_EQ(instance.objectTypes[0], p.objects[0].type);
  // Object a's goal is b's start and the other way round: the same pose ids.
  EXPECT_EQ(instance.start[0], instance.goal[1]);
  EXPECT_EQ(instance.goal[0], instance.start[1]);
  for (ObjectId o = 0; o < 2; ++o) {
    EXPECT_TRUE(
        pool.X_WO(instance.start[o]).isApprox(p.objects[static_cast<std::size_t>(o)].start));
    EXPECT_EQ(pool.type(instance.start[o]), p.objects[static_cast<std::size_t>(o)].type);
  }
  // (0.625, 0.2) is on the scene's 0.05 grid; (0.61, 0.11) is not and was added.
  EXPECT_LT(instance.start[1], static_cast<PoseId>(before));
  EXPECT_EQ(pool.size(), before + 1);
  // Converting again adds nothing and gives the same ids.
  const Instance again = p.toInstance(pool);
  EXPECT_EQ(again.start, instance.start);
  EXPECT_EQ(pool.size(), before + 1);
}

TEST(Problem, ToInstanceRefusesAPoolOfAnotherScene) {
  TempDir dir;
  const Problem p = Problem::load(dir.write("p.json", problemText(twoObjects())));
  PosePool shelfPool(std::make_shared<const Scene>(Scene::load(kData + "/scenes/shelf-deep.json")));
  EXPECT_EQ(errorOf([&] { p.toInstance(shelfPool); }).kind(), ErrorKind::Mismatch);
  // A pool of the same scene file loaded separately is accepted.
  PosePool samePool(std::make_shared<const Scene>(Scene::load(kTabletop)));
  EXPECT_NO_THROW(p.toInstance(samePool));
}

TEST(Problem, ValidatesProblemsBuiltInCode) {
  Problem p;
  p.scene = std::make_shared<const Scene>(Scene::load(kTabletop));
  p.objects.push_back({"a", 0, makePlacement(0.6, 0.1, 0.8), makePlacement(0.7, 0.1, 0.8)});
  EXPECT_NO_THROW(p.validate());
  p.objects.push_back({"b", 0, makePlacement(0.62, 0.1, 0.8), makePlacement(0.6, 0.3, 0.8)});
  const Error e = errorOf([&] { p.validate(); });
  EXPECT_EQ(e.kind(), ErrorKind::Overlap);
  EXPECT_EQ(e.source(), "problem");
}

// ---- Load-time errors: one per kind, naming the file and the JSON path.

TEST(ProblemErrors, MissingProblemOrSceneFileIsIo) {
  TempDir dir;
  EXPECT_EQ(errorOf([&] { Problem::load(dir.file("none.json")); }).kind(), ErrorKind::Io);
  const std::string path =
      dir.write("p.json", problemText(twoObjects(), dir.file("nosuchscene.json")));
  const Error e = errorOf([&] { Problem::load(path); });
  EXPECT_EQ(e.kind(), ErrorKind::Io);
  EXPECT_EQ(e.source(), dir.file("nosuchscene.json"));
}

TEST(ProblemErrors, MalformedJsonIsParse) {
  TempDir dir;
  const Error e = problemError(dir, "{\"scene\": \"x.json\",\n \"objects\": [}");
  EXPECT_EQ(e.kind(), ErrorKind::Parse);
  EXPECT_TRUE(contains(e.reason(), "line 2")) << e.reason();
  EXPECT_EQ(problemError(dir, "").kind(), ErrorKind::Parse);
}

TEST(ProblemErrors, MissingFieldIsSchemaWithPath) {
  TempDir dir;
  const Error e = problemError(
      dir, problemText(R"([{"name": "a", "type": "cylinder", "start": {"x": 0.6, "y": 0.1}}])"));
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.reason(), "objects[0]")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "'goal'")) << e.reason();
}

TEST(ProblemErrors, StringWhereANumberBelongsIsSchema) {
  TempDir dir;
  const Error e = problemError(dir, problemText(twoObjects(R"({"x": "0.6", "y": 0.1})")));
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.reason(), "objects[0].start.x")) << e.reason();
}

TEST(ProblemErrors, UnknownFieldAndEmptyObjectListAreSchema) {
  TempDir dir;
  const Error unknown =
      problemError(dir, problemText(twoObjects(R"({"x": 0.6, "y": 0.1, "roll": 0})")));
  EXPECT_EQ(unknown.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(unknown.reason(), "'roll'")) << unknown.reason();
  EXPECT_EQ(problemError(dir, problemText("[]")).kind(), ErrorKind::Schema);
}

TEST(ProblemErrors, DuplicateNamesAreSchema) {
  TempDir dir;
  std::string objects = twoObjects();
  objects.replace(objects.find("\"b\""), 3, "\"a\"");
  const Error e = problemError(dir, problemText(objects));
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.reason(), "objects[1].name")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "duplicate")) << e.reason();
}

TEST(ProblemErrors, InfiniteNumberIsNonFinite) {
  TempDir dir;
  EXPECT_EQ(problemError(dir, problemText(twoObjects(R"({"x": 1e400, "y": 0.1})"))).kind(),
            ErrorKind::NonFinite);
}

TEST(ProblemErrors, AbsurdlyLargeNumberIsSchema) {
  TempDir dir;
  const Error e = problemError(dir, problemText(twoObjects(R"({"x": 0.6, "y": 1e30})")));
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.reason(), "objects[0].start.y")) << e.reason();
}

TEST(ProblemErrors, UnknownObjectTypeIsUnknownName) {
  TempDir dir;
  std::string objects = twoObjects();
  objects.replace(objects.rfind("cylinder"), 8, "cup");
  const Error e = problemError(dir, problemText(objects));
  EXPECT_EQ(e.kind(), ErrorKind::UnknownName);
  EXPECT_TRUE(contains(e.reason(), "objects[1].type")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "'cup'")) << e.reason();
}

TEST(ProblemErrors, PoseOffEverySurfaceIsOffSurface) {
  TempDir dir;
  // Beyond the table, with z inferred and with z given; above the table.
  for (const std::string& start :
       {std::string(R"({"x": 1.5, "y": 0.0})"), std::string(R"({"x": 1.5, "y": 0.0, "z": 0.8})"),
        std::string(R"({"x": 0.6, "y": 0.0, "z": 0.9})"),
        std::string(R"({"x": 0.80, "y": 0.0})")}) {
    const Error e = problemError(dir, problemText(twoObjects(start)));
    EXPECT_EQ(e.kind(), ErrorKind::OffSurface) << start;
    EXPECT_TRUE(contains(e.reason(), "objects[0].start")) << e.reason();
  }
}

TEST(ProblemErrors, StartObjectsOverlappingIsOverlap) {
  TempDir dir;
  const Error e =
      problemError(dir, problemText(twoObjects(R"({"x": 0.6, "y": 0.1})", R"({"x": 0.7, "y": 0.3})",
                                               R"({"x": 0.6, "y": 0.15})")));
  EXPECT_EQ(e.kind(), ErrorKind::Overlap);
  EXPECT_TRUE(contains(e.reason(), "objects[0].start and objects[1].start")) << e.reason();
}

TEST(ProblemErrors, GoalObjectsOverlappingIsOverlap) {
  TempDir dir;
  const Error e = problemError(
      dir, problemText(twoObjects(R"({"x": 0.6, "y": 0.1})", R"({"x": 0.6, "y": 0.38})")));
  EXPECT_EQ(e.kind(), ErrorKind::Overlap);
  EXPECT_TRUE(contains(e.reason(), "objects[0].goal and objects[1].goal")) << e.reason();
}

TEST(ProblemErrors, ObjectTouchingAStaticObstacleIsOverlap) {
  TempDir dir;
  // The bowl stands at (0.70, 0.68) on the table.
  const Error e = problemError(
      dir, problemText(twoObjects(R"({"x": 0.6, "y": 0.1})", R"({"x": 0.70, "y": 0.68})")));
  EXPECT_EQ(e.kind(), ErrorKind::Overlap);
  EXPECT_TRUE(contains(e.reason(), "objects[0].goal")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "'bowl'")) << e.reason();
}

TEST(ProblemErrors, AnObjectInsideAClosedMeshObstacleIsOverlapAnOpenMeshIsASurface) {
  // Before: an object entirely inside a closed mesh obstacle touched none of its triangles, and
  // the problem (and an empty plan of it) passed.
  TempDir dir;
  // A crate 0.2 x 0.2 x 0.41 m around (0.6, 0.1) on the table, reaching 1 cm into it.
  std::string crate;
  for (int i = 0; i < 8; ++i)
    crate += "v " + std::to_string(i & 1 ? 0.1 : -0.1) + " " + std::to_string(i & 2 ? 0.1 : -0.1) +
             " " + std::to_string(i & 4 ? 0.2 : -0.21) + "\n";
  const std::string sides =
      "f 1 2 4\nf 1 4 3\nf 1 5 6\nf 1 6 2\nf 2 6 8\nf 2 8 4\nf 4 8 7\nf 4 7 3\nf 3 7 5\n"
      "f 3 5 1\n";
  dir.write("crate.obj", crate + sides + "f 5 7 8\nf 5 8 6\n");
  dir.write("open_crate.obj", crate + sides);  // no lid
  for (const std::string mesh : {"crate.obj", "open_crate.obj"}) {
    const std::string scene = dir.write("scene_" + mesh + ".json",
                                        R"({"robot": {"urdf": "r.urdf", "planning": "r.json"},
            "static_obstacles": [{"name": "crate", "shape": {"type": "mesh", "file": ")" +
                                            mesh +
                                            R"("}, "pose": {"xyz": [0.6, 0.1, 1.0]}}],
            "support_regions": [{"name": "table", "center": [0.575, 0.4], "size": [0.43, 0.78], "z": 0.8}],
            "object_types": [{"name": "cylinder", "shape": {"type": "cylinder", "radius": 0.03, "height": 0.2}}]})");
    const std::string objects =
        R"([{"name": "a", "type": "cylinder", "start": {"x": 0.6, "y": 0.1}, "goal": {"x": 0.6, "y": 0.1}}])";
    if (mesh == "crate.obj") {
      const Error e = problemError(dir, problemText(objects, scene));
      EXPECT_EQ(e.kind(), ErrorKind::Overlap);
      EXPECT_TRUE(contains(e.reason(), "objects[0].start")) << e.reason();
      EXPECT_TRUE(contains(e.reason(), "'crate'")) << e.reason();
    } else {
      EXPECT_NO_THROW(Problem::load(dir.write("problem.json", problemText(objects, scene))));
    }
  }
}

TEST(ProblemErrors, StackedSurfacesNeedZ) {
  TempDir dir;
  const std::string beer = kData + "/scenes/beer.json";
  const std::string ambiguous =
      R"([{"name": "b", "type": "beer", "start": {"x": 0.68, "y": 0.2}, "goal": {"x": 0.6, "y": 0.84}}])";
  const Error e = problemError(dir, problemText(ambiguous, beer));
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.reason(), "objects[0].start")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "give z")) << e.reason();
  const std::string given =
      R"([{"name": "b", "type": "beer", "start": {"x": 0.68, "y": 0.2, "z": 0.87}, "goal": {"x": 0.6, "y": 0.84}}])";
  const Problem p = Problem::load(dir.write("ok.json", problemText(given, beer)));
  EXPECT_NEAR(p.objects[0].goal.translation().z(), 0.75, 1e-12);
}

TEST(ProblemErrors, UnreachablePoseIsUnreachableNamingTheObject) {
  TempDir dir;
  const Problem p = Problem::load(dir.write("p.json", problemText(twoObjects())));
  EXPECT_NO_THROW(p.checkReachable([](TypeId, const Eigen::Isometry3d&) { return true; }));
  const Error e = errorOf([&] {
    p.checkReachable(
        [](TypeId, const Eigen::Isometry3d& X_WO) { return X_WO.translation().y() < 0.35; });
  });
  EXPECT_EQ(e.kind(), ErrorKind::Unreachable);
  EXPECT_EQ(e.source(), dir.file("p.json"));
  EXPECT_TRUE(contains(e.reason(), "objects[1].goal")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "'b'")) << e.reason();
}

TEST(Problem, MoreObjectsThanTheBoundAreRefusedBeforeTheirChecks) {
  // Before: 100 000 objects at one pose ran the obstacle checks of every one (over 60 s) before
  // the overlap of the first two was found.
  TempDir dir;
  std::string objects = "[";
  for (std::size_t i = 0; i <= Problem::kMaxObjects; ++i)
    objects += (i ? ", " : "") + std::string(R"({"name": "o)") + std::to_string(i) +
               R"(", "type": "cylinder", "start": {"x": 0.6, "y": 0.1}, "goal": {"x": 0.7, "y": 0.3}})";
  const Error e = problemError(dir, problemText(objects + "]"));
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_NE(std::string(e.what()).find("the problem has 1001 objects, more than the 1000"),
            std::string::npos)
      << e.what();
}

TEST(Problem, AnErrorOfItsSceneSaysItWasReadAsTheProblemsScene) {
  // Before: a problem naming itself as its scene was told only "unknown field 'objects'", as if
  // it had been given as a scene.
  TempDir dir;
  const std::string path = dir.file("self.json");
  const std::string text = R"({"scene": "self.json", "objects": )" + twoObjects() + "}";
  dir.write("self.json", text);
  const Error e = errorOf([&] { Problem::load(path); });
  EXPECT_EQ(e.source(), path);
  EXPECT_NE(std::string(e.what()).find("unknown field 'objects'"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("(the scene of problem " + path + ")"), std::string::npos)
      << e.what();
}
