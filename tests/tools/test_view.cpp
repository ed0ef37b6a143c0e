// rsc-view end to end: a plan of the shipped planar_cubicle scene (made with
// the built rsc-preprocess and rsc-plan) becomes an HTML replay and key frames.
// Headless Chromium opens the page, plays it from two times and screenshots
// it: the canvas must show the scene, the two pictures must differ, and the
// page must raise no JavaScript error (its error hook writes a count into the
// DOM; a page with a broken script shows the hook works).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rsc/model/scene.h"
#include "rsc/plan/plan.h"
#include "rsc/render/render.h"
#include "rsc/view/view.h"
#include "test_process.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using test::readFile;
using test::run;
using test::RunResult;
using test::shellQuote;

const std::string kPlanBin = test::program("rsc-plan");
const std::string kPreprocessBin = test::program("rsc-preprocess");
const std::string kViewBin = test::program("rsc-view");

void copyTree(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const auto& e : fs::directory_iterator(from)) {
    const std::string name = e.path().filename().string();
    if (!name.empty() && name[0] == '.') continue;
    if (e.is_directory())
      copyTree(e.path(), to / name);
    else
      fs::copy_file(e.path(), to / name);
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
    planScene("planar_cubicle");
  }
  // Copies shipped scene `name` into the scratch folder and plans it with
  // seed 1 (root/NAME/ and root/NAME_plan.json). Planning takes a while and
  // CTest runs each test in its own process, so the plan is kept in the
  // build tree and reused while the planner binaries and the scene files are
  // unchanged.
  static fs::path planScene(const std::string& name) {
    const fs::path dir = *root_ / name, out = *root_ / (name + "_plan.json");
    if (fs::exists(out)) return out;
    copyTree(test::scenesDir() / name, dir);
    // Robots shared by several scenes (../common/...).
    if (!fs::exists(*root_ / "common")) copyTree(test::scenesDir() / "common", *root_ / "common");
    const fs::path cached = fs::path(RSC_BINARY_DIR) / "tests" / ("view_" + name + "_seed1.json");
    const std::string stamp = inputStamp(name);
    if (fs::exists(cached) && readFile(cached.string() + ".stamp") == stamp) {
      fs::copy_file(cached, out);
      return out;
    }
    RunResult r = run(kPreprocessBin + " -q " + shellQuote(dir), *root_);
    if (r.code != 0) ADD_FAILURE() << "rsc-preprocess exited " << r.code << ":\n" << r.output;
    r = run(kPlanBin + " -q " + shellQuote(dir) + " --seed 1 -o " + shellQuote(out), *root_);
    if (r.code != 0) ADD_FAILURE() << "rsc-plan exited " << r.code << ":\n" << r.output;
    if (r.code == 0) {
      std::error_code ec;
      fs::copy_file(out, cached.string() + ".tmp", fs::copy_options::overwrite_existing, ec);
      if (!ec) fs::rename(cached.string() + ".tmp", cached, ec);
      if (!ec) std::ofstream(cached.string() + ".stamp") << stamp;
    }
    return out;
  }
  // Modification times and sizes of the planner binaries and the scene files.
  static std::string inputStamp(const std::string& name) {
    std::ostringstream out;
    std::vector<fs::path> files{kPlanBin, kPreprocessBin};
    for (const auto& e : fs::recursive_directory_iterator(test::scenesDir() / name)) {
      if (e.is_regular_file() && e.path().string().find("/.") == std::string::npos)
        files.push_back(e.path());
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
  static fs::path plan() { return *root_ / "planar_cubicle_plan.json"; }
  static fs::path scratch() { return *root_; }

  // Opens `page?query` in headless Chromium; returns the DOM and writes a
  // screenshot. A fresh profile per run; software WebGL (SwiftShader).
  // Opens the page in headless Chromium and returns its DOM after the page
  // has rendered. Virtual time runs slower than its budget on a loaded
  // machine (software WebGL), so a page that has not rendered yet is opened
  // again with a longer budget; a page that never renders still fails.
  static std::string openPage(const fs::path& page, const std::string& query,
                              const fs::path& shot) {
    static int n = 0;
    std::string dom;
    for (int budget_ms : {4000, 12000, 30000}) {
      const fs::path profile = *root_ / ("chromium_profile_" + std::to_string(n++));
      const std::string cmd = shellQuote(chromium()) +
                              " --headless --no-sandbox --disable-gpu --use-angle=swiftshader"
                              " --enable-unsafe-swiftshader --no-first-run --mute-audio"
                              " --user-data-dir=" +
                              shellQuote(profile) + " --window-size=" + std::to_string(kWinW) +
                              "," + std::to_string(kWinH) +
                              " --virtual-time-budget=" + std::to_string(budget_ms) +
                              " --screenshot=" + shellQuote(shot) + " --dump-dom " +
                              shellQuote("file://" + page.string() + "?" + query);
      const fs::path dom_file = *root_ / ("dom_" + std::to_string(n) + ".html");
      const int status = std::system(
          ("timeout 180 " + cmd + " > " + shellQuote(dom_file) + " 2>/dev/null").c_str());
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "chromium failed: " << cmd;
      dom = readFile(dom_file);
      if (dom.find("data-rsc-ready=\"1\"") != std::string::npos) break;
      std::printf("%s?%s: not rendered within a virtual-time budget of %d ms; trying again\n",
                  page.filename().c_str(), query.c_str(), budget_ms);
    }
    return dom;
  }

  static fs::path* root_;
};
fs::path* View::root_ = nullptr;

std::string attribute(const std::string& dom, const std::string& name) {
  const std::regex re(name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(dom, m, re) ? m[1].str() : std::string("(absent)");
}

int channelDiff(Rgb8 a, Rgb8 b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

TEST_F(View, WritesAPageAndOneFramePairPerStep) {
  ASSERT_TRUE(fs::exists(plan()));
  const fs::path html = scratch() / "plan.html", frames = scratch() / "frames";
  const RunResult r =
      run(kViewBin + " " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " +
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
  for (std::size_t at = lower.find("</script"); at != std::string::npos;
       at = lower.find("</script", at + 1))
    ++closings;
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
  RunResult r = run(kViewBin + " " + shellQuote(scene()) + " " +
                        shellQuote(scratch() / "no_plan.json") + " -o " + shellQuote(html),
                    scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no_plan.json"), std::string::npos) << r.output;

  const fs::path broken = scratch() / "broken.json";
  std::ofstream(broken) << "{\"steps\": [";
  r = run(
      kViewBin + " " + shellQuote(scene()) + " " + shellQuote(broken) + " -o " + shellQuote(html),
      scratch());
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
  r = run(
      kViewBin + " " + shellQuote(scene()) + " " + shellQuote(wrong) + " -o " + shellQuote(html),
      scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("wrong_object.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no_such_box"), std::string::npos) << r.output;

  r = run(kViewBin + " " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " +
              shellQuote(html) + " --size 12xbig",
          scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--size"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(html));
}

// Issue 23: a run that fails (frames into a place that cannot be made)
// leaves the earlier page and frames as they were, byte for byte.
TEST_F(View, AFailingRunKeepsTheEarlierOutputs) {
  const fs::path html = scratch() / "kept.html", frames = scratch() / "kept_frames";
  RunResult r = run(kViewBin + " -q " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " +
                        shellQuote(html) + " --frames " + shellQuote(frames) + " --size 64x48",
                    scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  // Marked, so that a page rewritten with the same bytes would show too.
  std::ofstream(html, std::ios::app) << "<!-- earlier -->\n";
  const std::string page = readFile(html), frame = readFile(frames / "step_01_start.png");
  ASSERT_FALSE(frame.empty());
  const fs::path blocker = scratch() / "a_file";
  std::ofstream(blocker) << "not a folder";
  // Into a folder under a file: the page is made first, the frames fail.
  r = run(kViewBin + " -q " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " +
              shellQuote(html) + " --frames " + shellQuote(blocker / "frames") + " --size 64x48",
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
  const std::string goal =
      "goal:\n  object: goal_box\n  pose: {xyz: [0.050, 0.750, 0.051], rpy: [0, 0, 1.5708]}\n";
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
    const RunResult r =
        run(kViewBin + " " + shellQuote(dir) + " " + shellQuote(plan()) + " -o " +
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
    for (int x = 0; x < frames[0].width; ++x)
      changed += channelDiff(frames[0].at(x, y), frames[1].at(x, y)) > 30;
  EXPECT_GT(changed, 50);
}

// HSV saturation of a pixel: shading scales all three channels alike, so it
// tells a vivid body from a muted one whatever the light.
double saturation(Rgb8 p) {
  const int mx = std::max({p.r, p.g, p.b}), mn = std::min({p.r, p.g, p.b});
  return mx == 0 ? 0.0 : static_cast<double>(mx - mn) / mx;
}

double median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// In every step frame rsc-view writes, the pixels of the step's object are
// vivid and every other movable's are muted: the median saturation of the
// object's pixels (which item each pixel shows comes from rendering the same
// frame with item ids; the PNG must be that very picture) is at least 0.6
// and at least 0.25 above each other movable's.
TEST_F(View, TheStepsObjectIsHighlightedAndTheOthersMuted) {
  ASSERT_TRUE(fs::exists(plan()));
  const fs::path html = scratch() / "highlight.html", frames = scratch() / "highlight_frames";
  const RunResult r =
      run(kViewBin + " " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " +
              shellQuote(html) + " --frames " + shellQuote(frames) + " --size 320x240",
          scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  const Scene s = loadScene(scene());
  const Plan p = readPlan(plan());
  const std::vector<StepFocus> foci = stepFoci(s, p, plan().string());
  ASSERT_EQ(foci.size(), p.steps.size());
  const std::vector<TriangleMesh> link_meshes = robotLinkMeshes(s.robot_model);
  FrameOptions fo;
  fo.width = 320;
  fo.height = 240;
  RenderOptions ro;
  ro.text_scale = 1;
  ro.item_ids = true;
  int checked = 0;
  for (std::size_t k = 0; k < p.steps.size(); ++k) {
    const StepFocus& f = foci[k];
    if (p.steps[k].op == PlanStep::Op::Manipulate) {
      EXPECT_EQ(f.object, s.movableIndex(p.steps[k].object));
    }
    if (f.object < 0) continue;
    for (const char* at : {"start", "end"}) {
      char name[64];
      std::snprintf(name, sizeof name, "step_%02zu_%s.png", k + 1, at);
      const Image png = readPng(frames / name);
      RenderReport report;
      const Camera cam = frameCamera(s, p, foci, static_cast<int>(k), fo);
      const RenderScene rs =
          planFrameScene(s, p, foci, static_cast<int>(k), std::string(at) == "end", link_meshes);
      const Image img = renderScene(rs, cam, ro, &report);
      ASSERT_EQ(img.rgb, png.rgb) << name << " is not the frame planFrameScene describes";
      // Pixels well inside a body (all four neighbours show it too), not under a label.
      std::vector<std::vector<double>> sat(s.movables.size());
      const int first = static_cast<int>(s.statics.size());
      for (int y = 1; y + 1 < img.height; ++y) {
        for (int x = 1; x + 1 < img.width; ++x) {
          const int item = report.item_at[static_cast<std::size_t>(y) * img.width + x];
          const int m = item - first;
          if (m < 0 || m >= static_cast<int>(s.movables.size())) continue;
          bool inner = true;
          for (const auto& [dx, dy] :
               {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
            inner &= report.item_at[static_cast<std::size_t>(y + dy) * img.width + x + dx] == item;
          }
          for (const PlacedLabel& l : report.labels) {
            inner &= !(x >= l.box.x0 - 1 && x <= l.box.x1 && y >= l.box.y0 - 1 && y <= l.box.y1);
          }
          if (inner) sat[m].push_back(saturation(png.at(x, y)));
        }
      }
      if (sat[f.object].size() < 10) continue;  // hidden (behind the robot or a wall) in this frame
      const double own = median(sat[f.object]);
      EXPECT_GE(own, 0.6) << name << ": " << s.movables[f.object].name << " is not vivid";
      for (std::size_t m = 0; m < s.movables.size(); ++m) {
        if (static_cast<int>(m) == f.object || sat[m].size() < 10) continue;
        EXPECT_LE(median(sat[m]), own - 0.25)
            << name << ": " << s.movables[m].name << " is as vivid as the step's object "
            << s.movables[f.object].name;
      }
      // Labels only for the step's object, its blockers and the goals.
      for (std::size_t i = 0; i < report.labels.size(); ++i) {
        const int m = report.label_source[i] - first;
        const bool wanted = m == f.object || std::count(f.blockers.begin(), f.blockers.end(), m) ||
                            std::count(f.goals.begin(), f.goals.end(), m);
        EXPECT_TRUE(wanted) << name << ": label " << report.labels[i].text;
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 4);
}

// The step camera puts the work area (the robot over the step's motion and
// the objects involved) in the picture: the bounding rectangle of its
// projected box covers at least 40 % of the frame, in every step of a plan of
// every shipped scene. The overview camera (the whole scene, as all frames
// used to be) is printed for comparison.
TEST_F(View, StepFramesFillThePictureWithTheWorkArea) {
  for (const std::string name :
       {"planar_cubicle", "planar_swap", "panda_table", "panda_rearrange", "tools", "workshop"}) {
    const fs::path plan_file = planScene(name);
    ASSERT_TRUE(fs::exists(plan_file)) << name;
    const Scene s = loadScene(*root_ / name);
    const Plan p = readPlan(plan_file);
    const std::vector<StepFocus> foci = stepFoci(s, p, plan_file.string());
    ASSERT_FALSE(foci.empty()) << name;
    auto coverage = [](const Camera& cam, const Eigen::AlignedBox3d& box) {
      double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
      for (int c = 0; c < 8; ++c) {
        Eigen::Vector2d px;
        if (!projectPoint(cam, box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)), &px))
          return 0.0;
        x0 = std::min(x0, px.x());
        y0 = std::min(y0, px.y());
        x1 = std::max(x1, px.x());
        y1 = std::max(y1, px.y());
      }
      const double w =
          std::clamp(x1, 0.0, double(cam.width)) - std::clamp(x0, 0.0, double(cam.width));
      const double h =
          std::clamp(y1, 0.0, double(cam.height)) - std::clamp(y0, 0.0, double(cam.height));
      return w * h / (double(cam.width) * cam.height);
    };
    FrameOptions step, overview;
    overview.view = FrameView::Overview;
    double lowest = 1, lowest_overview = 1;
    for (std::size_t k = 0; k < foci.size(); ++k) {
      ASSERT_FALSE(foci[k].work_area.isEmpty()) << name << " step " << k + 1;
      const double c =
          coverage(frameCamera(s, p, foci, static_cast<int>(k), step), foci[k].work_area);
      const double o =
          coverage(frameCamera(s, p, foci, static_cast<int>(k), overview), foci[k].work_area);
      EXPECT_GE(c, 0.40) << name << " step " << k + 1 << " (overview camera: " << o << ")";
      lowest = std::min(lowest, c);
      lowest_overview = std::min(lowest_overview, o);
    }
    std::printf(
        "%s: %zu steps, work area covers at least %.0f %% of the step frames (%.0f %% with the "
        "overview camera)\n",
        name.c_str(), foci.size(), 100 * lowest, 100 * lowest_overview);
  }
}

// --sheet writes DIR/sheet.png: one captioned tile per step's end frame,
// --sheet-width pixels wide; --sheet without --frames and a bad --view are
// usage errors that write nothing.
TEST_F(View, ContactSheetHasATilePerStep) {
  ASSERT_TRUE(fs::exists(plan()));
  const fs::path html = scratch() / "sheet.html", frames = scratch() / "sheet_frames";
  RunResult r = run(kViewBin + " " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " +
                        shellQuote(html) + " --frames " + shellQuote(frames) +
                        " --size 320x240 --sheet --sheet-width 700",
                    scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  const Image sheet = readPng(frames / "sheet.png");
  EXPECT_EQ(sheet.width, 700);
  const std::size_t steps = readPlan(plan()).steps.size();
  // Tiles in 3 columns for 5..9 steps, 4 beyond: rows * (tile + caption) fill the height.
  const int cols = steps <= 3 ? static_cast<int>(steps) : steps <= 4 ? 2 : steps <= 9 ? 3 : 4;
  const int tile_w = (700 - (cols + 1) * 8) / cols;
  const int tile_h = tile_w * 240 / 320;
  const int rows = (static_cast<int>(steps) + cols - 1) / cols;
  EXPECT_GT(sheet.height, rows * tile_h);
  // Each tile shows the scene (not the sheet's white) at its centre.
  int shown = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    const int x = 8 + static_cast<int>(k % cols) * (tile_w + 8) + tile_w / 2;
    const int y = sheet.height - 8 - (rows - static_cast<int>(k / cols)) * (tile_h + 12 + 8) + 12 +
                  tile_h / 2;
    shown += sheet.at(x, y) != Rgb8{255, 255, 255};
  }
  EXPECT_EQ(shown, static_cast<int>(steps));

  for (const std::string& bad :
       {std::string(" --sheet"),
        " --frames " + shellQuote(scratch() / "f2") + " --view sideways"}) {
    const fs::path out = scratch() / "bad_sheet.html";
    r = run(kViewBin + " " + shellQuote(scene()) + " " + shellQuote(plan()) + " -o " +
                shellQuote(out) + bad,
            scratch());
    EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << bad;
    EXPECT_FALSE(fs::exists(scratch() / "f2")) << bad;
  }
}

TEST_F(View, HeadlessChromiumPlaysThePageWithoutErrors) {
  if (!fs::exists(chromium())) {
    GTEST_SKIP()
        << chromium()
        << " is absent (tools/scripts/install-deps.sh installs Debian's chromium); skipping";
  }
  ASSERT_TRUE(fs::exists(plan()));
  const fs::path html = scratch() / "replay.html";
  const RunResult r = run(kViewBin + " -q " + shellQuote(scene()) + " " + shellQuote(plan()) +
                              " -o " + shellQuote(html),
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
  EXPECT_GT(scene_px, area / 5) << "canvas looks blank: " << scene_px << " of " << area
                                << " pixels";
  EXPECT_GT(colours, 50) << "canvas has too few colours to be a shaded scene";
  EXPECT_GT(changed, area / 200) << "the two times look the same: " << changed << " pixels changed";
}

TEST_F(View, TheErrorHookCatchesAScriptThatThrows) {
  if (!fs::exists(chromium())) GTEST_SKIP() << chromium() << " is absent; skipping";
  ASSERT_TRUE(fs::exists(plan()));
  const fs::path bad_js = scratch() / "throwing-viewer.js", html = scratch() / "throwing.html";
  std::ofstream(bad_js) << "document.body.dataset.rscReady = '1';\nnoSuchFunction();\n";
  const RunResult r = run(kViewBin + " -q " + shellQuote(scene()) + " " + shellQuote(plan()) +
                              " -o " + shellQuote(html) + " --viewer-js " + shellQuote(bad_js),
                          scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string dom = openPage(html, "t=0", scratch() / "shot_throwing.png");
  EXPECT_EQ(attribute(dom, "data-rsc-errors"), "1") << dom.substr(0, 2000);
  EXPECT_NE(dom.find("noSuchFunction"), std::string::npos);
}

}  // namespace
}  // namespace rsc
