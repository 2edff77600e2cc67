// `rearrange view` pages opened in a real browser: headless Chromium (Debian's
// chromium-headless-shell, which scripts/setup.sh installs; $REARRANGE_CHROMIUM overrides) loads
// each page from disk at a chosen frame (#frame=N), and the page reads its own WebGL canvas at
// the pixel where this side projects an object (#probe=x,y, viewer_page.hpp). The tests check
// that the page drew without a script error, that the canvas is not blank, and that the object's
// colour is where the C++ side says: at frame 0 (an object at its start), in the middle of a
// transfer (the held object, which follows the gripper) and at the end (at its goal). They also
// take screenshots of those frames (kept in $REARRANGE_SCREENSHOT_DIR if set). Without a
// Chromium the tests are skipped, not passed.

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "rearrange/core/file_io.hpp"
#include "rearrange/viz/viewer_page.hpp"
#include "support/cli_run.hpp"
#include "support/page_data.hpp"

namespace rearrange::testing {
namespace {

namespace fs = std::filesystem;
const std::string kData = REARRANGE_DATA_DIR;
const std::string kProblem = kData + "/problems/shelf_nonmonotone_swap.json";
constexpr int kWidth = 1366, kHeight = 768;

std::string findChromium() {
  if (const char* env = std::getenv("REARRANGE_CHROMIUM")) return env;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (const char* name : {"chromium-headless-shell", "chromium", "chromium-browser"}) {
    std::size_t begin = 0;
    while (begin <= dirs.size()) {
      const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
      const fs::path candidate = fs::path(dirs.substr(begin, end - begin)) / name;
      if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
      begin = end + 1;
    }
  }
  for (const char* p : {"/usr/lib/chromium/chromium-headless-shell", "/usr/lib/chromium/chromium"})
    if (::access(p, X_OK) == 0) return p;
  return "";
}

/// Runs a shell command and returns its stdout.
std::string capture(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 65536> buffer{};
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  ::pclose(pipe);
  return out;
}

std::string between(const std::string& text, const std::string& open, const std::string& close) {
  const std::size_t a = text.find(open);
  if (a == std::string::npos) return "";
  const std::size_t begin = text.find('>', a + open.size() - 1) + 1;
  const std::size_t end = text.find(close, begin);
  return end == std::string::npos ? "" : text.substr(begin, end - begin);
}

struct Hsv {
  double h, s, v;
};
Hsv hsv(double r, double g, double b) {
  r /= 255, g /= 255, b /= 255;
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
  double h = 0;
  if (d > 0) {
    if (mx == r)
      h = 60 * std::fmod((g - b) / d + 6, 6);
    else if (mx == g)
      h = 60 * ((b - r) / d + 2);
    else
      h = 60 * ((r - g) / d + 4);
  }
  return {h, mx > 0 ? d / mx : 0, mx};
}

/// True iff a pixel has the hue of colour "#rrggbb" (lighting changes brightness, not hue).
bool sameColour(const nlohmann::json& pixel, const std::string& hex) {
  const Hsv want =
      hsv(std::stoi(hex.substr(1, 2), nullptr, 16), std::stoi(hex.substr(3, 2), nullptr, 16),
          std::stoi(hex.substr(5, 2), nullptr, 16));
  const Hsv got = hsv(pixel[0], pixel[1], pixel[2]);
  const double dh = std::abs(std::remainder(got.h - want.h, 360.0));
  return dh < 20 && got.s > 0.35 && got.v > 0.15;
}

class ViewBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    chromium_ = new std::string(findChromium());
    dir_ = new std::string(
        (fs::temp_directory_path() / ("rearrange_view_test_" + std::to_string(::getpid())))
            .string());
    fs::create_directories(*dir_);
    if (chromium_->empty()) return;
    const std::string common = " --vertices 300 --cache-dir " + sharedCliCacheDir();
    const CliRun solve =
        runCli("solve " + kProblem + " --method birrt-fmrs --seed 1 --time-limit 60" + common +
               " --out " + file("swap.plan.json"));
    ASSERT_EQ(solve.exitCode, 0) << solve.out << solve.err;
    const CliRun plan =
        runCli("view " + kProblem + " " + file("swap.plan.json") + " --out " + file("plan.html"));
    ASSERT_EQ(plan.exitCode, 0) << plan.out << plan.err;
    data_ = new nlohmann::json(viz::pageData(readTextFile(file("plan.html"))));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
    delete chromium_;
    delete data_;
  }
  void SetUp() override {
    if (chromium_->empty())
      GTEST_SKIP()
          << "no headless Chromium (install chromium-headless-shell, see scripts/setup.sh, "
             "or set REARRANGE_CHROMIUM)";
    ASSERT_NE(data_, nullptr);
  }

  static std::string file(const std::string& name) { return *dir_ + "/" + name; }

  static std::string browser(const std::string& flags, const std::string& url) {
    return "timeout 60 " + *chromium_ +
           " --headless --no-sandbox --disable-gpu-sandbox --use-angle=swiftshader"
           " --enable-unsafe-swiftshader --hide-scrollbars --window-size=" +
           std::to_string(kWidth) + "," + std::to_string(kHeight) + " " + flags + " '" + url +
           "' 2>/dev/null";
  }

  /// Opens `page` at `fragment` and returns its title and the probe's JSON; with a name, also
  /// takes a screenshot (one browser run for both) and checks it is a PNG of some size.
  static std::pair<std::string, nlohmann::json> open(const std::string& page,
                                                     const std::string& fragment,
                                                     const std::string& screenshot = "") {
    const char* keep = std::getenv("REARRANGE_SCREENSHOT_DIR");
    const std::string shot =
        screenshot.empty() ? "" : (keep ? std::string(keep) : *dir_) + "/" + screenshot;
    const std::string dom =
        capture("cd " + *dir_ + " && " +
                browser((shot.empty() ? "" : "--screenshot=" + shot + " ") + "--dump-dom",
                        "file://" + page + "#" + fragment));
    if (!shot.empty()) {
      EXPECT_TRUE(fs::exists(shot)) << shot;
      const std::string png = fs::exists(shot) ? readTextFile(shot) : "";
      EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << shot;
      EXPECT_GT(png.size(), 20000u) << "a nearly uniform screenshot: " << shot;
    }
    const std::string probe = between(dom, "<pre id=\"probe\"", "</pre>");
    return {between(dom, "<title", "</title>"), nlohmann::json::parse(probe, nullptr, false)};
  }

  static std::string probeAt(const Eigen::Vector2d& p) {
    return std::to_string(std::lround(p.x())) + "," + std::to_string(std::lround(p.y()));
  }

  /// Pixels of probe point `i` with the hue of `colour`.
  static int matching(const nlohmann::json& probe, std::size_t i, const std::string& colour) {
    int n = 0;
    for (const nlohmann::json& pixel : probe.at("points")[i].at("pixels"))
      n += sameColour(pixel, colour);
    return n;
  }

  /// The centre of object `o` (pose X_WO: the centre of its bottom face) on the screen.
  static Eigen::Vector2d onScreen(const Eigen::Isometry3d& X_WO, std::size_t o) {
    const nlohmann::json& cam = data_->at("camera");
    viz::Camera c;
    for (int k = 0; k < 3; ++k) {
      c.position[k] = cam.at("position")[k];
      c.target[k] = cam.at("target")[k];
      c.up[k] = cam.at("up")[k];
    }
    c.fovDegrees = cam.at("fov");
    const double h = data_->at("objects")[o].at("height");
    const auto p = c.project(X_WO * Eigen::Vector3d(0, 0, 0.5 * h), kWidth, kHeight);
    EXPECT_TRUE(p);
    return p ? *p : Eigen::Vector2d(-1, -1);
  }

  /// Opens the plan page at `frame` probing objects[i] at poses[i], and the background corner
  /// (4, 4): drawn without error, not blank, each object's colour where it is, none at the corner.
  static void expectObjectsDrawn(std::size_t frame, const std::vector<std::size_t>& objects,
                                 const std::vector<Eigen::Isometry3d>& poses,
                                 const std::string& screenshot) {
    std::string fragment = "frame=" + std::to_string(frame) + "&probe=";
    for (std::size_t i = 0; i < objects.size(); ++i)
      fragment += probeAt(onScreen(poses[i], objects[i])) + ";";
    fragment += "4,4";
    const auto [title, probe] = open(file("plan.html"), fragment, screenshot);
    ASSERT_EQ(title, "rearrange view: ready");
    ASSERT_TRUE(probe.is_object()) << "no probe in the page";
    EXPECT_EQ(probe.at("width"), kWidth);
    EXPECT_EQ(probe.at("height"), kHeight);
    EXPECT_GT(probe.at("non_background").get<double>(), 0.05) << "the canvas is blank";
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const std::string colour = data_->at("objects")[objects[i]].at("colour");
      EXPECT_GE(matching(probe, i, colour), 5)
          << "object " << objects[i] << " (" << colour << ") is not drawn at "
          << probe.at("points")[i].dump() << " in frame " << frame;
      // The background corner does not match: the check can fail.
      EXPECT_EQ(matching(probe, objects.size(), colour), 0);
    }
  }

  static std::string* chromium_;
  static std::string* dir_;
  static nlohmann::json* data_;
};
std::string* ViewBrowser::chromium_ = nullptr;
std::string* ViewBrowser::dir_ = nullptr;
nlohmann::json* ViewBrowser::data_ = nullptr;

// One test for the plan page (each browser run takes seconds: one suite set-up serves all four).
TEST_F(ViewBrowser, PlanPageAtTheStartInATransferAndAtTheEnd) {
  // Frame 0: the first move's object at its start.
  const std::size_t moved = data_->at("moves")[0].at("object");
  expectObjectsDrawn(0, {moved}, {poseAt(data_->at("objects")[moved].at("start"))},
                     "plan_frame_0.png");

  // The middle frame of the first move's transfer: the held object follows the gripper.
  const nlohmann::json& frames = data_->at("frames");
  std::size_t first = 0, last = 0;
  bool any = false;
  for (std::size_t f = 0; f < frames.at("count").get<std::size_t>(); ++f)
    if (frames.at("move")[f] == 0 && frames.at("held")[f].get<int>() >= 0) {
      if (!any) first = f;
      any = true;
      last = f;
    }
  ASSERT_TRUE(any) << "no frame holds an object";
  const std::size_t mid = (first + last) / 2;
  const std::size_t o = frames.at("held")[mid];
  const Eigen::Isometry3d held = poseAt(frames.at("held_poses"), 7 * mid);
  // Held, it is away from its start and its goal: its colour can be there only if the page draws
  // it where the gripper is.
  EXPECT_GT((held.translation() - poseAt(data_->at("objects")[o].at("start")).translation()).norm(),
            0.02);
  EXPECT_GT((held.translation() - poseAt(data_->at("objects")[o].at("goal")).translation()).norm(),
            0.02);
  expectObjectsDrawn(mid, {o}, {held}, "plan_mid_transfer.png");

  // The last frame: every object at its goal, in its own colour.
  const std::size_t end = frames.at("count").get<std::size_t>() - 1;
  std::vector<std::size_t> objects;
  std::vector<Eigen::Isometry3d> goals;
  for (std::size_t i = 0; i < data_->at("objects").size(); ++i) {
    objects.push_back(i);
    goals.push_back(poseAt(data_->at("objects")[i].at("goal")));
  }
  expectObjectsDrawn(end, objects, goals, "plan_end.png");

  // A frame the plan does not have makes the page fail visibly: a script error would be seen.
  const auto [title, probe] = open(file("plan.html"), "frame=99999999");
  EXPECT_EQ(title.rfind("rearrange view: error:", 0), 0u) << title;
}

TEST_F(ViewBrowser, SceneAndExplainPagesDrawWithoutAScriptError) {
  const std::string common = " --vertices 300 --cache-dir " + sharedCliCacheDir();
  const CliRun scene =
      runCli("view " + kData + "/scenes/shelf.json --out " + file("scene.html") + common);
  ASSERT_EQ(scene.exitCode, 0) << scene.out << scene.err;
  const nlohmann::json sceneData = viz::pageData(readTextFile(file("scene.html")));
  EXPECT_EQ(sceneData.at("mode"), "scene");
  std::size_t reachable = 0;
  for (const nlohmann::json& p : sceneData.at("pool")) reachable += p.at("reachable").get<bool>();
  EXPECT_GT(reachable, 0u);
  EXPECT_LT(reachable, sceneData.at("pool").size());  // the shelf has poses no grasp reaches
  const CliRun explain =
      runCli("view " + kProblem + " --explain --out " + file("explain.html") + common);
  ASSERT_EQ(explain.exitCode, 0) << explain.out << explain.err;
  const nlohmann::json explainData = viz::pageData(readTextFile(file("explain.html")));
  ASSERT_EQ(explainData.at("explain").at("objects").size(), 2u);
  EXPECT_EQ(explainData.at("explain").at("cycles").size(), 1u);  // the swap is a cycle
  for (const nlohmann::json& e : explainData.at("explain").at("objects")) {
    EXPECT_TRUE(e.at("found").get<bool>());
    EXPECT_GT(e.at("tcp_path").size(), 6u);
    EXPECT_FALSE(e.at("touches").empty());
  }
  for (const std::string page : {"scene.html", "explain.html"}) {
    const auto [title, probe] =
        open(file(page), "probe=683,384", page.substr(0, page.size() - 5) + ".png");
    EXPECT_EQ(title, "rearrange view: ready") << page;
    ASSERT_TRUE(probe.is_object()) << page;
    EXPECT_GT(probe.at("non_background").get<double>(), 0.05) << page;
  }
}

}  // namespace
}  // namespace rearrange::testing
