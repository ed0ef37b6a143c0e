// rsc-view end to end: a plan of the shipped planar_cubicle scene (made with
// the built rsc-preprocess and rsc-plan) becomes an HTML replay and key frames.
// Headless Chromium opens the page, plays it from two times and screenshots
// it: the canvas must show the scene, the two pictures must differ, and the
// page must raise no JavaScript error (its error hook writes a count into the
// DOM; a page with a broken script shows the hook works).
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rsc/geometry/render.h"
#include "rsc/geometry/scene.h"
#include "test_process.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using test::shellQuote;
using test::readFile;
using test::run;
using test::RunResult;

const std::string kPlanBin = test::program("rsc-plan");
const std::string kPreprocessBin = test::program("rsc-preprocess");
const std::string kViewBin = test::program("rsc-view");

void copyTree(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const auto& e : fs::directory_iterator(from)) {
    const std::string name = e.path().filename().string();
    if (!name.empty() && name[0] == '.') continue;
    if (e.is_directory()) copyTree(e.path(), to / name);
    else fs::copy_file(e.path(), to / name);
  }
}

std::string chromium() {
  if (const char* env = std::getenv("RSC_CHROMIUM")) return env;
  return "/usr/bin/chromium";
}

// Window and page layout used for the screenshots: the 3D view is left of
// the 290-pixel step list and below the header.
constexpr int kWinW = 1000, kWinH = 700;
struct Region {
  int x0 = 10, y0 = 60, x1 = kWinW - 300, y1 = kWinH - 10;
};

class View : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(test::tempDir("view"));
    copyTree(test::scenesDir() / "planar_cubicle", scene());
    // Planning takes tens of seconds and CTest runs each test in its own
    // process, so the plan is kept in the build tree and reused while the
    // planner binaries and the scene files are unchanged.
    const fs::path cached = fs::path(RSC_BINARY_DIR) / "tests" / "view_planar_cubicle_seed1.json";
    const std::string stamp = inputStamp();
    if (fs::exists(cached) && readFile(cached.string() + ".stamp") == stamp) {
      fs::copy_file(cached, plan());
      return;
    }
    RunResult r = run(kPreprocessBin + " -q " + shellQuote(scene()), *root_);
    if (r.code != 0) ADD_FAILURE() << "rsc-preprocess exited " << r.code << ":\n" << r.output;
    r = run(kPlanBin + " -q " + shellQuote(scene()) + " --seed 1 -o " + shellQuote(plan()), *root_);
    if (r.code != 0) ADD_FAILURE() << "rsc-plan exited " << r.code << ":\n" << r.output;
    if (r.code == 0) {
      std::error_code ec;
      fs::copy_file(plan(), cached.string() + ".tmp", fs::copy_options::overwrite_existing, ec);
      if (!ec) fs::rename(cached.string() + ".tmp", cached, ec);
      if (!ec) std::ofstream(cached.string() + ".stamp") << stamp;
    }
  }
  // Modification times and sizes of the planner binaries and the scene files.
  static std::string inputStamp() {
    std::ostringstream out;
    std::vector<fs::path> files{kPlanBin, kPreprocessBin};
    for (const auto& e : fs::recursive_directory_iterator(test::scenesDir() / "planar_cubicle")) {
      if (e.is_regular_file() && e.path().string().find("/.") == std::string::npos) files.push_back(e.path());
    }
    std::sort(files.begin() + 2, files.end());
    for (const auto& f : files) {
      std::error_code ec;
      const auto t = fs::last_write_time(f, ec).time_since_epoch().count();
      const auto n = ec ? 0 : fs::file_size(f, ec);
      out << f.string() << ' ' << t << ' ' << n << '\n';
    }
    return out.str();
  }
  static void TearDownTestSuite() {
    const auto* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    if (suite && suite->Passed()) fs::remove_all(*root_);  // kept for inspection otherwise
    delete root_;
  }
  static fs::path scene() { return *root_ / "planar_cubicle"; }
  static fs::path plan() { return *root_ / "plan.json"; }
  static fs::path scratch() { return *root_; }

  // Opens `page?query` in headless Chromium; returns the DOM and writes a
  // screenshot. A fresh profile per run; software WebGL (SwiftShader).
  static std::string openPage(const fs::path& page, const std::string& query, const fs::path& shot) {
    static int n = 0;
    const fs::path profile = *root_ / ("chromium_profile_" + std::to_string(n++));
    const std::string cmd = shellQuote(chromium()) +
                            " --headless --no-sandbox --disable-gpu --use-angle=swiftshader"
                            " --enable-unsafe-swiftshader --no-first-run --mute-audio"
                            " --user-data-dir=" + shellQuote(profile) +
                            " --window-size=" + std::to_string(kWinW) + "," + std::to_string(kWinH) +
                            " --virtual-time-budget=4000 --screenshot=" + shellQuote(shot) +
                            " --dump-dom " + shellQuote("file://" + page.string() + "?" + query);
    const fs::path dom = *root_ / ("dom_" + std::to_string(n) + ".html");
    const int status = std::system(("timeout 120 " + cmd + " > " + shellQuote(dom) + " 2>/dev/null").c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "chromium failed: " << cmd;
    return readFile(dom);
  }

  static fs::path* root_;
};
fs::path* View::root_ = nullptr;

std::string attribute(const std::string& dom, const std::string& name) {
  const std::regex re(name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(dom, m, re) ? m[1].str() : std::string("(absent)");
}

int channelDiff(Rgb8 a, Rgb8 b) { return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b); }

TEST_F(View, WritesAPageAndOneFramePairPerStep) {
  ASSERT_TRUE(fs::exists(plan()));
  const fs::path html = scratch() / "plan.html", frames = scratch() / "frames";
  const RunResult r = run(kViewBin + " " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " +
                              shellQuote(html) + " --frames " + shellQuote(frames) + " --size 320x240",
                          scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string page = readFile(html);
  EXPECT_LT(page.size(), 10u << 20);
  // Self-contained: nothing fetched at view time.
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_NE(page.find("id=\"rsc-data\""), std::string::npos);
  // Three scripts (error hook, data, viewer), none closed early by its content.
  std::string lower = page;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  int closings = 0;
  for (std::size_t at = lower.find("</script"); at != std::string::npos; at = lower.find("</script", at + 1)) ++closings;
  EXPECT_EQ(closings, 3);

  const nlohmann::json p = nlohmann::json::parse(readFile(plan()));
  const std::size_t steps = p.at("steps").size();
  ASSERT_GT(steps, 0u);
  for (std::size_t k = 1; k <= steps; ++k) {
    for (const char* at : {"start", "end"}) {
      char name[64];
      std::snprintf(name, sizeof name, "step_%02zu_%s.png", k, at);
      ASSERT_TRUE(fs::exists(frames / name)) << name;
      const Image img = readPng(frames / name);
      EXPECT_EQ(img.width, 320);
      EXPECT_EQ(img.height, 240);
    }
  }
  // A Manipulate step moves its object: the step's start and end frames differ.
  for (std::size_t k = 0; k < steps; ++k) {
    if (p["steps"][k]["op"] != "manipulate") continue;
    char a[64], b[64];
    std::snprintf(a, sizeof a, "step_%02zu_start.png", k + 1);
    std::snprintf(b, sizeof b, "step_%02zu_end.png", k + 1);
    const Image ia = readPng(frames / a), ib = readPng(frames / b);
    int changed = 0;
    for (int y = 0; y < ia.height; ++y)
      for (int x = 0; x < ia.width; ++x) changed += channelDiff(ia.at(x, y), ib.at(x, y)) > 30;
    EXPECT_GT(changed, 50) << a << " vs " << b;
  }
}

TEST_F(View, BadInputExitsWithTwoAndNamesTheFile) {
  const fs::path html = scratch() / "bad.html";
  RunResult r = run(kViewBin + " " + shellQuote(scene()) + " " + shellQuote(scratch() / "no_plan.json") +
                        " -o " + shellQuote(html),
                    scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no_plan.json"), std::string::npos) << r.output;

  const fs::path broken = scratch() / "broken.json";
  std::ofstream(broken) << "{\"steps\": [";
  r = run(kViewBin + " " + shellQuote(scene()) + " " + shellQuote(broken) + " -o " + shellQuote(html), scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("broken.json"), std::string::npos) << r.output;

  // A plan that names an object the scene does not have.
  nlohmann::json p = nlohmann::json::parse(readFile(plan()));
  for (auto& s : p["steps"]) {
    if (s["op"] == "manipulate") {
      s["object"] = "no_such_box";
      break;
    }
  }
  const fs::path wrong = scratch() / "wrong_object.json";
  std::ofstream(wrong) << p.dump();
  r = run(kViewBin + " " + shellQuote(scene()) + " " + shellQuote(wrong) + " -o " + shellQuote(html), scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("wrong_object.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no_such_box"), std::string::npos) << r.output;

  r = run(kViewBin + " " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " + shellQuote(html) +
              " --size 12xbig",
          scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--size"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(html));
}

// Issue 23: a run that fails (frames into a place that cannot be made)
// leaves the earlier page and frames as they were, byte for byte.
TEST_F(View, AFailingRunKeepsTheEarlierOutputs) {
  const fs::path html = scratch() / "kept.html", frames = scratch() / "kept_frames";
  RunResult r = run(kViewBin + " -q " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " + shellQuote(html) +
                        " --frames " + shellQuote(frames) + " --size 64x48",
                    scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  // Marked, so that a page rewritten with the same bytes would show too.
  std::ofstream(html, std::ios::app) << "<!-- earlier -->\n";
  const std::string page = readFile(html), frame = readFile(frames / "step_01_start.png");
  ASSERT_FALSE(frame.empty());
  const fs::path blocker = scratch() / "a_file";
  std::ofstream(blocker) << "not a folder";
  // Into a folder under a file: the page is made first, the frames fail.
  r = run(kViewBin + " -q " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " + shellQuote(html) +
              " --frames " + shellQuote(blocker / "frames") + " --size 64x48",
          scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("frames"), std::string::npos) << r.output;
  EXPECT_EQ(readFile(html), page) << "the earlier page is kept";
  EXPECT_EQ(readFile(frames / "step_01_start.png"), frame);
  for (const auto& e : fs::directory_iterator(scratch()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  for (const auto& e : fs::directory_iterator(frames))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// The page's data (the rsc-data script element).
nlohmann::json pageData(const std::string& page) {
  const std::string open = "id=\"rsc-data\">";
  const std::size_t a = page.find(open);
  if (a == std::string::npos) return nullptr;
  const std::size_t b = page.find("</script>", a);
  return nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
}

// A scene with two goals: the page lists both (data.goals, in goal order),
// the legend marks both objects "(goal)", and the frames outline the second
// goal pose too.
TEST_F(View, EveryGoalIsShown) {
  ASSERT_TRUE(fs::exists(plan()));
  const fs::path two = scratch() / "two_goals" / "planar_cubicle";
  copyTree(scene(), two);
  std::string yaml = readFile(two / "scene.yaml");
  const std::string goal = "goal:\n  object: goal_box\n  pose: {xyz: [0.050, 0.750, 0.051], rpy: [0, 0, 1.5708]}\n";
  const std::size_t at = yaml.find(goal);
  ASSERT_NE(at, std::string::npos) << "the cubicle's goal is no longer " << goal;
  yaml.replace(at, goal.size(),
               "goals:\n"
               "  - {object: goal_box, pose: {xyz: [0.050, 0.750, 0.051], rpy: [0, 0, 1.5708]}}\n"
               "  - {object: box5, pose: {xyz: [-0.600, -0.250, 0.051], rpy: [0, 0, 0]}}\n");
  std::ofstream(two / "scene.yaml", std::ios::binary) << yaml;

  std::vector<nlohmann::json> data;
  std::vector<Image> frames;
  for (const fs::path& dir : {scene(), two}) {
    const fs::path html = dir.parent_path() / "goals.html", out = dir.parent_path() / "goal_frames";
    const RunResult r = run(kViewBin + " " + shellQuote(dir) + " " + shellQuote(plan()) + " -o " +
                                shellQuote(html) + " --frames " + shellQuote(out) + " --size 320x240",
                            scratch());
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string page = readFile(html);
    EXPECT_NE(page.find("goal_box (goal)"), std::string::npos);
    EXPECT_EQ(page.find("box5 (goal)") != std::string::npos, dir == two);
    data.push_back(pageData(page));
    frames.push_back(readPng(out / "step_01_start.png"));
  }
  const Scene s = loadScene(two);
  ASSERT_EQ(data[0]["goals"].size(), 1u) << data[0]["goals"];
  ASSERT_EQ(data[1]["goals"].size(), 2u) << data[1]["goals"];
  EXPECT_EQ(data[1]["goals"][0]["object"], s.movableIndex("goal_box"));
  EXPECT_EQ(data[1]["goals"][1]["object"], s.movableIndex("box5"));
  EXPECT_TRUE(data[1]["goals"][1].contains("pose"));
  EXPECT_FALSE(data[1].contains("goal"));
  // box5 turns gold and its goal pose is outlined.
  int changed = 0;
  for (int y = 0; y < frames[0].height; ++y)
    for (int x = 0; x < frames[0].width; ++x) changed += channelDiff(frames[0].at(x, y), frames[1].at(x, y)) > 30;
  EXPECT_GT(changed, 50);
}

TEST_F(View, HeadlessChromiumPlaysThePageWithoutErrors) {
  if (!fs::exists(chromium())) {
    GTEST_SKIP() << chromium() << " is absent (tools/install-deps.sh installs Debian's chromium); skipping";
  }
  ASSERT_TRUE(fs::exists(plan()));
  const fs::path html = scratch() / "replay.html";
  const RunResult r = run(kViewBin + " -q " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " + shellQuote(html),
                          scratch());
  ASSERT_EQ(r.code, 0) << r.output;

  // Playing (play=1) from 10% and from 70% of the plan, swept volume on in the second.
  const fs::path shot1 = scratch() / "shot_early.png", shot2 = scratch() / "shot_late.png";
  const std::string dom1 = openPage(html, "p=0.1&play=1", shot1);
  const std::string dom2 = openPage(html, "p=0.7&play=1&sweep=1", shot2);
  for (const std::string* dom : {&dom1, &dom2}) {
    EXPECT_EQ(attribute(*dom, "data-rsc-errors"), "0") << "the page reported JavaScript errors:\n"
                                                       << dom->substr(0, 4000);
    EXPECT_EQ(attribute(*dom, "data-rsc-ready"), "1") << "the page never rendered";
  }
  const double duration = std::atof(attribute(dom1, "data-rsc-duration").c_str());
  EXPECT_GT(duration, 1.0);
  // Started at 10% and 70% of the plan (a loaded machine's headless run has
  // been seen to report a little less than the start: 2% of slack).
  EXPECT_GE(std::atof(attribute(dom1, "data-rsc-time").c_str()), 0.08 * duration);
  EXPECT_GE(std::atof(attribute(dom2, "data-rsc-time").c_str()), 0.68 * duration);

  // The page's forward kinematics (JavaScript, from the joint values) agrees
  // with RobotModel's at the configuration it shows.
  for (const std::string* dom : {&dom1, &dom2}) {
    std::vector<double> q, ee;
    for (auto [text, out] : {std::pair{attribute(*dom, "data-rsc-q"), &q},
                             std::pair{attribute(*dom, "data-rsc-ee"), &ee}}) {
      std::stringstream ss(text);
      for (std::string item; std::getline(ss, item, ',');) out->push_back(std::atof(item.c_str()));
    }
    const Scene sc = loadScene(scene());
    ASSERT_EQ(static_cast<int>(q.size()), sc.robot_model.dof());
    ASSERT_EQ(ee.size(), 3u);
    const Eigen::VectorXd qv = Eigen::Map<const Eigen::VectorXd>(q.data(), q.size());
    const Eigen::Vector3d p_WE = sc.robot_model.endEffectorPose(qv).translation();
    EXPECT_LT((p_WE - Eigen::Vector3d(ee[0], ee[1], ee[2])).norm(), 1e-5)
        << "C++ " << p_WE.transpose() << " vs page " << ee[0] << " " << ee[1] << " " << ee[2];
  }

  ASSERT_TRUE(fs::exists(shot1) && fs::exists(shot2));
  const Image a = readPng(shot1), b = readPng(shot2);
  ASSERT_EQ(a.width, kWinW);
  ASSERT_EQ(a.height, kWinH);
  ASSERT_EQ(b.width, a.width);
  ASSERT_EQ(b.height, a.height);
  // The canvas is not blank: most of the view is scene, not the plain
  // background colour the page clears to.
  const Rgb8 bg = toRgb8(colourFromHex("#eef0f4"));
  const Region v;
  int scene_px = 0, changed = 0, colours = 0;
  std::set<int> seen;
  for (int y = v.y0; y < v.y1; ++y) {
    for (int x = v.x0; x < v.x1; ++x) {
      const Rgb8 pa = a.at(x, y), pb = b.at(x, y);
      scene_px += channelDiff(pa, bg) > 24;
      changed += channelDiff(pa, pb) > 30;
      if (seen.insert((pa.r >> 3) << 10 | (pa.g >> 3) << 5 | (pa.b >> 3)).second) ++colours;
    }
  }
  const int area = (v.x1 - v.x0) * (v.y1 - v.y0);
  EXPECT_GT(scene_px, area / 5) << "canvas looks blank: " << scene_px << " of " << area << " pixels";
  EXPECT_GT(colours, 50) << "canvas has too few colours to be a shaded scene";
  EXPECT_GT(changed, area / 200) << "the two times look the same: " << changed << " pixels changed";
}

TEST_F(View, TheErrorHookCatchesAScriptThatThrows) {
  if (!fs::exists(chromium())) GTEST_SKIP() << chromium() << " is absent; skipping";
  ASSERT_TRUE(fs::exists(plan()));
  const fs::path bad_js = scratch() / "throwing-viewer.js", html = scratch() / "throwing.html";
  std::ofstream(bad_js) << "document.body.dataset.rscReady = '1';\nnoSuchFunction();\n";
  const RunResult r = run(kViewBin + " -q " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " +
                              shellQuote(html) + " --viewer-js " + shellQuote(bad_js),
                          scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string dom = openPage(html, "t=0", scratch() / "shot_throwing.png");
  EXPECT_EQ(attribute(dom, "data-rsc-errors"), "1") << dom.substr(0, 2000);
  EXPECT_NE(dom.find("noSuchFunction"), std::string::npos);
}

}  // namespace
}  // namespace rsc
