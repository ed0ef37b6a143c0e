// The command lines (DESIGN.md "Exit codes"): rsc-preprocess, rsc-plan and
// rsc-validate run as separate processes on copies of the shipped scenes in a
// temporary directory, so that no cache lands in the source tree.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "test_process.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::readFile;
using test::run;
using test::RunResult;
using test::shellQuote;

const std::string kPlan = test::program("rsc-plan");
const std::string kPreprocess = test::program("rsc-preprocess");
const std::string kValidate = test::program("rsc-validate");

// Copies a folder, leaving out hidden entries (a cache from an earlier run).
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

class Cli : public ::testing::Test {
 protected:
  // root/scenes/planar_cubicle and root/tests/data/rsc/{direct,walled,swap}: the toy
  // scenes reach the cubicle's meshes through ../../../../scenes/planar_cubicle,
  // which resolves inside root too.
  static void SetUpTestSuite() {
    root_ = new fs::path(test::tempDir("cli"));
    copyTree(test::scenesDir() / "planar_cubicle", cubicle());
    for (const char* s : {"direct", "walled", "swap"})
      copyTree(test::dataDir() / "rsc" / s, toy(s));
    for (const fs::path& scene : {cubicle(), toy("direct")}) {
      const RunResult r = run(kPreprocess + " -q " + shellQuote(scene), *root_);
      if (r.code != 0)
        ADD_FAILURE() << "rsc-preprocess " << scene << " exited " << r.code << ":\n" << r.output;
    }
  }
  static void TearDownTestSuite() {
    const auto* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    if (suite && suite->Passed()) fs::remove_all(*root_);  // kept for inspection otherwise
    delete root_;
  }

  static fs::path cubicle() { return *root_ / "scenes" / "planar_cubicle"; }
  static fs::path toy(const std::string& name) { return *root_ / "tests" / "data" / "rsc" / name; }
  static fs::path scratch() { return *root_; }
  // A fresh copy of the cubicle scene, without a cache.
  static fs::path freshCubicle(const std::string& name) {
    const fs::path dir = *root_ / name / "planar_cubicle";
    copyTree(test::scenesDir() / "planar_cubicle", dir);
    return dir;
  }

  static fs::path* root_;
};
fs::path* Cli::root_ = nullptr;

TEST_F(Cli, BadArgumentsExitWithTwo) {
  const std::string scene = shellQuote(cubicle());
  struct Case {
    std::string command;
    std::string says;  // part of the message
  };
  const Case cases[] = {
      {kPlan, "SCENE_DIR"},
      {kPlan + " " + scene + " --no-such-flag", "--no-such-flag"},
      {kPlan + " " + scene + " --seed abc", "--seed"},
      {kPlan + " " + scene + " --time-limit -1", "--time-limit"},
      {kPlan + " " + shellQuote(scratch() / "no_such_scene"), "no_such_scene"},
      {kPreprocess + " --no-such-flag " + scene, "--no-such-flag"},
      {kPreprocess + " " + scene + " --seed x1", "--seed"},
      {kPreprocess + " " + shellQuote(scratch() / "no_such_scene"), "no_such_scene"},
      {kValidate + " " + scene, "PLAN"},
      {kValidate + " --no-such-flag " + scene + " plan.json", "--no-such-flag"},
      {kValidate + " " + scene + " " + shellQuote(scratch() / "no_such_plan.json"),
       "no_such_plan.json"},
  };
  for (const Case& c : cases) {
    const RunResult r = run(c.command, scratch());
    EXPECT_EQ(r.code, 2) << c.command << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, c.says)) << c.command << "\n" << r.output;
  }
  // --help is not an error.
  for (const std::string& exe : {kPlan, kPreprocess, kValidate}) {
    const RunResult r = run(exe + " --help", scratch());
    EXPECT_EQ(r.code, 0) << exe << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "Exit codes")) << r.output;
  }
}

TEST_F(Cli, PlanWithoutACacheNamesItAndSaysToPreprocess) {
  const fs::path scene = freshCubicle("nocache");
  const fs::path plan = scratch() / "nocache.json";
  const RunResult r = run(kPlan + " " + shellQuote(scene) + " -o " + shellQuote(plan), scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, (scene / ".rsc-cache" / "artifacts.rsccache").string()))
      << r.output;
  EXPECT_TRUE(contains(r.output, "run rsc-preprocess")) << r.output;
  EXPECT_FALSE(fs::exists(plan));
}

TEST_F(Cli, StaleCacheIsRefusedAndRebuiltOnRequest) {
  const fs::path scene = freshCubicle("stale");
  RunResult r = run(kPreprocess + " -q " + shellQuote(scene), scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  // One digit of a blocker's pose: the cache was made for another scene.
  std::string yaml = readFile(scene / "scene.yaml");
  const std::string box5 = "pose: {xyz: [-0.600, -0.500, 0.051]";
  const std::size_t at = yaml.find(box5);
  ASSERT_NE(at, std::string::npos) << "box5 is no longer at " << box5;
  yaml[at + box5.find("-0.500") + 4] = '1';  // y -0.510
  std::ofstream(scene / "scene.yaml", std::ios::binary) << yaml;

  const fs::path plan = scratch() / "stale.json";
  r = run(kPlan + " " + shellQuote(scene) + " -q -o " + shellQuote(plan), scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "stale")) << r.output;
  EXPECT_FALSE(fs::exists(plan));

  r = run(kPlan + " " + shellQuote(scene) + " -q --rebuild-cache -o " + shellQuote(plan),
          scratch());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(plan));
  // The rebuilt cache is current: no flag needed any more.
  r = run(kPlan + " " + shellQuote(scene) + " -q", scratch());
  EXPECT_EQ(r.code, 0) << r.output;
}

// Preprocessing reads neither the goals nor the planner's settings: editing
// them (or a comment) keeps the cache, for rsc-preprocess (nothing to do) and
// rsc-plan (no rebuild, no "stale").
TEST_F(Cli, EditingTheGoalOrPlannerSettingsKeepsTheCache) {
  const fs::path scene = freshCubicle("goal_edit");
  RunResult r = run(kPreprocess + " -q " + shellQuote(scene), scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path cache = scene / ".rsc-cache" / "artifacts.rsccache";
  const std::string built = readFile(cache);
  ASSERT_FALSE(built.empty());

  std::string yaml = readFile(scene / "scene.yaml");
  const std::string goal = "pose: {xyz: [0.050, 0.750, 0.051], rpy: [0, 0, 1.5708]}";
  const std::size_t at = yaml.find(goal);
  ASSERT_NE(at, std::string::npos) << "the goal is no longer at " << goal;
  yaml.replace(at, goal.size(), "pose: {xyz: [0.050, 0.755, 0.051], rpy: [0, 0, 1.5708]}");
  yaml = "# goal moved by 5 mm\n" + yaml + "planner:\n  x-note: 1\n";
  std::ofstream(scene / "scene.yaml", std::ios::binary) << yaml;

  r = run(kPreprocess + " " + shellQuote(scene), scratch());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "is up to date")) << r.output;
  EXPECT_EQ(readFile(cache), built) << "rsc-preprocess rebuilt the cache:\n" << r.output;
  const fs::path plan = scratch() / "goal_edit.json";
  r = run(kPlan + " " + shellQuote(scene) + " -q -o " + shellQuote(plan), scratch());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(contains(r.output, "stale")) << r.output;
  EXPECT_EQ(readFile(cache), built) << "rsc-plan rewrote the cache";
  ASSERT_TRUE(fs::exists(plan));
  r = run(kValidate + " " + shellQuote(scene) + " " + shellQuote(plan), scratch());
  EXPECT_EQ(r.code, 0) << r.output;
}

// Start-up from the cache (issues 26/27 point 6): with a current cache,
// rsc-plan takes every mesh and every run-time hull from it, parsing no mesh
// file and running no Qhull. A mesh file whose bytes change (here only the
// 80-byte header of a binary STL, so the geometry is the same) is no longer
// served: the cache is reported stale as before, and after a rebuild that
// one file is parsed while the others still come from the old cache.
TEST_F(Cli, FreshCacheStartParsesNoMeshAndRunsNoQhull) {
  const fs::path scene = freshCubicle("startup");
  RunResult r = run(kPreprocess + " -q " + shellQuote(scene), scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  r = run(kPlan + " " + shellQuote(scene) + " --seed 1", scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "start-up: 0 mesh file(s) parsed, 0 run-time hull(s) computed"))
      << r.output;

  const fs::path stl = scene / "meshes" / "cubicle.stl";
  std::string bytes = readFile(stl);
  ASSERT_GT(bytes.size(), 84u);
  ASSERT_NE(bytes.compare(0, 5, "solid"), 0) << "expected a binary STL";
  bytes[0] = bytes[0] == 'X' ? 'Y' : 'X';
  std::ofstream(stl, std::ios::binary) << bytes;
  r = run(kPlan + " " + shellQuote(scene) + " --seed 1 -q", scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "stale cache")) << r.output;
  r = run(kPlan + " " + shellQuote(scene) + " --seed 1 --rebuild-cache", scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "start-up: 1 mesh file(s) parsed")) << r.output;
  r = run(kPlan + " " + shellQuote(scene) + " --seed 1", scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "start-up: 0 mesh file(s) parsed, 0 run-time hull(s) computed"))
      << r.output;
}

// A scene with large meshes (the UR5's scanned hand): with a fresh cache no
// triangle tree is partitioned at start; every one is rebuilt from its
// cached layout.
TEST_F(Cli, FreshCacheStartBuildsNoLargeTriangleTree) {
  const fs::path scene = scratch() / "ur5_shelf";
  fs::copy(test::scenesDir() / "ur5_shelf", scene, fs::copy_options::recursive);
  fs::remove_all(scene / ".rsc-cache");
  RunResult r = run(kPreprocess + " -q " + shellQuote(scene), scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  r = run(kPlan + " " + shellQuote(scene) + " --seed 1", scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output,
                       "start-up: 0 mesh file(s) parsed, 0 run-time hull(s) computed, 0 large "
                       "triangle tree(s) built"))
      << r.output;
}

TEST_F(Cli, PreprocessReportListsRegionsObjectsAndTimings) {
  const fs::path report = scratch() / "report.json";
  const RunResult r = run(
      kPreprocess + " -q " + shellQuote(cubicle()) + " --report " + shellQuote(report), scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = json::parse(readFile(report));

  ASSERT_TRUE(j.at("regions").is_array());
  ASSERT_FALSE(j["regions"].empty());
  bool table = false;
  for (const auto& reg : j["regions"]) {
    ASSERT_TRUE(reg.at("height").is_number()) << reg;
    ASSERT_TRUE(reg.at("area").is_number()) << reg;
    EXPECT_GT(reg["area"].get<double>(), 0.0) << reg;
    ASSERT_TRUE(reg.at("headroom").is_number() || reg["headroom"].is_null()) << reg;
    const std::string owner = reg.at("owner").get<std::string>();
    EXPECT_TRUE(owner == "table" || owner == "cubicle") << owner;
    if (owner == "table" && std::abs(reg["height"].get<double>()) < 1e-6) {
      table = true;
      // The 2.4 m x 2.4 m top less what the cubicle covers.
      EXPECT_GT(reg["area"].get<double>(), 5.5) << reg;
      EXPECT_LT(reg["area"].get<double>(), 5.76) << reg;
    }
  }
  EXPECT_TRUE(table) << "no region for the table top at z = 0";

  ASSERT_TRUE(j.at("objects").is_array());
  const std::vector<std::string> names = {"goal_box", "box1", "box2", "box3", "box4", "box5"};
  ASSERT_EQ(j["objects"].size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    const auto& o = j["objects"][i];
    EXPECT_EQ(o.at("name").get<std::string>(), names[i]);
    const int placements = o.at("placements").get<int>();
    const int kept = o.at("grasp_pairs_kept").get<int>(),
              blocked = o.at("grasp_pairs_blocked").get<int>();
    EXPECT_GT(placements, 0) << o;
    EXPECT_GE(kept, 0) << o;
    EXPECT_GE(blocked, 0) << o;
    // Four grasps per box, at every placement (and at the start pose).
    EXPECT_GE(kept + blocked, 4 * placements) << o;
    EXPECT_LE(kept + blocked, 4 * (placements + 1)) << o;
    EXPECT_GT(kept, blocked) << o;
  }

  // The links' sphere models (issue 26): count and volumes per link.
  ASSERT_TRUE(j.at("link_spheres").is_array());
  EXPECT_FALSE(j["link_spheres"].empty());
  for (const auto& l : j["link_spheres"]) {
    EXPECT_GT(l.at("spheres").get<int>(), 0) << l;
    EXPECT_GT(l.at("union_volume").get<double>(), 0.5 * l.at("hull_volume").get<double>()) << l;
    EXPECT_GE(l.at("sphere_volume_sum").get<double>(), l.at("union_volume").get<double>() * 0.95)
        << l;
  }

  ASSERT_TRUE(j.at("timings").is_object());
  EXPECT_FALSE(j["timings"].empty());
  for (const auto& [stage, seconds] : j["timings"].items()) {
    EXPECT_TRUE(seconds.is_number()) << stage;
    EXPECT_GE(seconds.get<double>(), 0.0) << stage;
  }
}

json withoutTimings(json plan) {
  for (auto it = plan["stats"].begin(); it != plan["stats"].end();) {
    if (it.key().rfind("t_", 0) == 0)
      it = plan["stats"].erase(it);
    else
      ++it;
  }
  return plan;
}

TEST_F(Cli, SameSeedGivesTheSamePlanFile) {
  const fs::path scene = toy("direct");
  auto plan = [&](const std::string& name, bool reproducible) {
    const fs::path out = scratch() / name;
    const RunResult r = run(kPlan + " " + shellQuote(scene) + " -q --seed 5" +
                                (reproducible ? " --reproducible" : "") + " -o " + shellQuote(out),
                            scratch());
    EXPECT_EQ(r.code, 0) << r.output;
    return readFile(out);
  };
  const std::string a = plan("a.json", true), b = plan("b.json", true);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b) << "--reproducible plan files differ";
  const std::string c = plan("c.json", false), d = plan("d.json", false);
  const json ja = json::parse(a), jc = json::parse(c), jd = json::parse(d);
  EXPECT_EQ(withoutTimings(jc), withoutTimings(jd)) << "plans differ beyond stats.t_*";
  EXPECT_EQ(withoutTimings(ja), withoutTimings(jc));
  EXPECT_EQ(ja["stats"]["t_total"].get<double>(), 0.0);
  EXPECT_GT(jc["stats"]["t_total"].get<double>(), 0.0);
  EXPECT_EQ(ja["stats"]["seed"].get<int>(), 5);
  EXPECT_EQ(ja["status"], "solved");
}

TEST_F(Cli, MonotonePlannerNamesTheCycleAndTheDefaultSolvesIt) {
  // Two boxes on each other's goal: --planner rsc proves it impossible
  // (exit 3, no plan file); the default planner moves one box twice.
  const fs::path scene = toy("swap");
  RunResult r = run(kPreprocess + " -q " + shellQuote(scene), scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path plan = scratch() / "swap.json";
  r = run(kPlan + " " + shellQuote(scene) + " --planner rsc -o " + shellQuote(plan), scratch());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(
      r.output,
      "swap: no plan: monotone planning (every object moved at most once) cannot solve it"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "(cycle 'box_a' -> 'box_b' -> 'box_a')")) << r.output;
  EXPECT_FALSE(fs::exists(plan));
  r = run(kPlan + " " + shellQuote(scene) + " --seed 2 -o " + shellQuote(plan), scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "swap: solved (seed 2)")) << r.output;
  r = run(kValidate + " " + shellQuote(scene) + " " + shellQuote(plan), scratch());
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream in(plan);
  const std::vector<std::string> moved = nlohmann::json::parse(in).at("objects_moved");
  EXPECT_TRUE(std::count(moved.begin(), moved.end(), "box_a") >= 2 ||
              std::count(moved.begin(), moved.end(), "box_b") >= 2);
  // An unknown planner is a usage error listing the registry: name and description.
  r = run(kPlan + " " + shellQuote(scene) + " --planner nope", scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--planner")) << r.output;
  EXPECT_TRUE(contains(r.output, "\n  rsc: the paper's monotone RSC")) << r.output;
  EXPECT_TRUE(contains(r.output, "\n  rsc-buffers: monotone RSC first")) << r.output;
}

TEST_F(Cli, UnsolvableSceneExitsThreeSayingWhichLimit) {
  const fs::path scene = toy("walled");
  RunResult r = run(kPreprocess + " -q " + shellQuote(scene), scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path plan = scratch() / "walled.json";
  // The wall keeps the arm from the goal object: found before the search.
  r = run(kPlan + " " + shellQuote(scene) + " --time-limit 1 -o " + shellQuote(plan), scratch());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "no plan: infeasible, found before searching")) << r.output;
  EXPECT_TRUE(contains(r.output, "link 'link3' vs static 'wall'")) << r.output;
  EXPECT_FALSE(fs::exists(plan)) << "a failed search must not leave a plan file";
  // The search itself stops when its rounds cannot progress, and says so.
  r = run(kPlan + " " + shellQuote(scene) + " --time-limit 30 --no-feasibility-check -o " +
              shellQuote(plan),
          scratch());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "the search cannot progress")) << r.output;
  EXPECT_TRUE(contains(r.output, "most failures at grasp ('goal_box'")) << r.output;
  EXPECT_TRUE(contains(r.output, "no plan")) << r.output;
  EXPECT_FALSE(fs::exists(plan)) << "a failed search must not leave a plan file";
}

TEST_F(Cli, ValidateAcceptsProducedPlansAndNamesTheStepOfABrokenOne) {
  const fs::path plan = scratch() / "cubicle.json";
  RunResult r =
      run(kPlan + " " + shellQuote(cubicle()) + " -q --seed 2 -o " + shellQuote(plan), scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  r = run(kValidate + " " + shellQuote(cubicle()) + " " + shellQuote(plan), scratch());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "valid")) << r.output;

  // Step 1 no longer starts where step 0 ends.
  json j = json::parse(readFile(plan));
  ASSERT_GE(j["steps"].size(), 2u);
  j["steps"][1]["path"][0][0] = j["steps"][1]["path"][0][0].get<double>() + 0.05;
  const fs::path broken = scratch() / "broken.json";
  std::ofstream(broken) << j.dump(1);
  r = run(kValidate + " " + shellQuote(cubicle()) + " " + shellQuote(broken), scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "step 1 (manipulate '")) << r.output;
  EXPECT_TRUE(contains(r.output, "gap")) << r.output;

  // A plan file without its steps names the key.
  j.erase("steps");
  std::ofstream(broken) << j.dump(1);
  r = run(kValidate + " " + shellQuote(cubicle()) + " " + shellQuote(broken), scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "steps")) << r.output;
  EXPECT_TRUE(contains(r.output, "missing key")) << r.output;
}

// --- issue 23 ---------------------------------------------------------------

// Range messages name the option and the rule, without CLI11's 309-digit
// largest double; --placements says where its limit comes from.
TEST_F(Cli, RangeMessagesSayWhatIsAllowed) {
  const std::string scene = shellQuote(toy("direct"));
  struct Case {
    std::string command, says;
  };
  const Case cases[] = {
      {kPlan + " " + scene + " --time-limit 0", "--time-limit: 0 is not above 0"},
      {kPlan + " " + scene + " --rrt-iterations 0", "--rrt-iterations: 0 is outside [1, 1e+09]"},
      {kValidate + " " + scene + " plan.json --resolution 0", "--resolution: 0 is outside (0, 1]"},
      {kPreprocess + " " + scene + " --placements 2e9",
       "--placements: 2e9 is not allowed: must be at most 20000 (the sampler makes at most 20000 "
       "attempts"},
      {kPreprocess + " " + scene + " --placements -1",
       "--placements: -1 is not allowed: must be at least 0"},
      {kPreprocess + " " + scene + " --placements 2.5",
       "--placements: expected a whole number, got '2.5'"},
  };
  for (const Case& c : cases) {
    const RunResult r = run(c.command, scratch());
    EXPECT_EQ(r.code, 2) << c.command << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, c.says)) << c.command << "\n" << r.output;
    EXPECT_FALSE(contains(r.output, "1797693134862315")) << c.command << "\n" << r.output;
  }
}

// A failing rsc-preprocess (its frames folder cannot be made) leaves the
// earlier report and cache as they were, byte for byte.
TEST_F(Cli, AFailingPreprocessKeepsTheEarlierReportAndCache) {
  const fs::path scene = freshCubicle("kept");
  const fs::path report = scene.parent_path() / "report.json";
  const fs::path cache = scene / ".rsc-cache" / "artifacts.rsccache";
  RunResult r =
      run(kPreprocess + " -q " + shellQuote(scene) + " --report " + shellQuote(report), scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ofstream(report, std::ios::app) << "\n";  // marked: a rewrite with the same bytes would show
  const std::string earlier_report = readFile(report), earlier_cache = readFile(cache);
  ASSERT_FALSE(earlier_cache.empty());
  const fs::path blocker = scene.parent_path() / "a_file";
  std::ofstream(blocker) << "not a folder";
  const std::string frames = " --frames " + shellQuote(blocker / "frames");
  // The cache is up to date: only the report and the frames are written.
  r = run(kPreprocess + " -q " + shellQuote(scene) + " --report " + shellQuote(report) + frames,
          scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "frames")) << r.output;
  EXPECT_EQ(readFile(report), earlier_report);
  // Rebuilt with other parameters: the earlier cache stays too.
  r = run(kPreprocess + " -q " + shellQuote(scene) + " --force --placements 30 --report " +
              shellQuote(report) + frames,
          scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(readFile(report), earlier_report);
  EXPECT_TRUE(readFile(cache) == earlier_cache) << "the earlier cache was replaced";
  for (const fs::path& dir : {scene.parent_path(), scene / ".rsc-cache"})
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// Goals met at the start: rsc-plan writes a plan of no steps (exit 0), the
// feasibility check asks no grasp of them, and rsc-validate accepts that
// plan; against a scene whose goal is elsewhere it is invalid.
TEST_F(Cli, AGoalMetAtTheStartIsAnEmptyValidPlan) {
  const fs::path dir = scratch() / "met_goal";
  RunResult r =
      run(test::program("rsc-make-clutter") + " -q " + shellQuote(dir) + " --m 4 --k 1", scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  fs::path scene;
  for (const auto& e : fs::directory_iterator(dir)) scene = e.path();
  ASSERT_FALSE(scene.empty());
  const fs::path original = scratch() / "met_goal_original";
  copyTree(scene, original);
  // The goal: clutter_01 (beyond the arm's 1.2 m reach for seed 1) where it
  // stands, its pose copied as text.
  std::string yaml = readFile(scene / "scene.yaml");
  const size_t name_at = yaml.find("- name: clutter_01 ");
  ASSERT_NE(name_at, std::string::npos) << yaml;
  const size_t pose_at = yaml.find("pose: {", name_at);
  const std::string pose = yaml.substr(pose_at, yaml.find('\n', pose_at) - pose_at);
  const size_t goal_at = yaml.find("\ngoal:");
  ASSERT_NE(goal_at, std::string::npos) << yaml;
  yaml = yaml.substr(0, goal_at) + "\ngoal:\n  object: clutter_01\n  " + pose + "\n";
  std::ofstream(scene / "scene.yaml") << yaml;

  r = run(kPreprocess + " -q " + shellQuote(scene), scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path plan = scratch() / "met_goal.json";
  r = run(kPlan + " -q " + shellQuote(scene) + " --time-limit 20 -o " + shellQuote(plan),
          scratch());
  ASSERT_EQ(r.code, 0) << "feasibility check of a goal already met\n" << yaml << "\n" << r.output;
  const json j = json::parse(readFile(plan));
  EXPECT_TRUE(j.at("steps").empty()) << j.dump(1);
  r = run(kValidate + " " + shellQuote(scene) + " " + shellQuote(plan), scratch());
  EXPECT_EQ(r.code, 0) << r.output;
  // The same plan where the goal (goal_box's) is elsewhere: invalid.
  r = run(kValidate + " " + shellQuote(original) + " " + shellQuote(plan), scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "from its goal pose (the plan has no steps")) << r.output;
}

// Eight blockers in a chain for the planar arm (rsc-make-clutter --m 16 --k 8,
// scene seed 1). For planner seeds 12 and 15 the first place found for
// indirect_1_1 is beside the arm's base, where it walls in direct_1, the next
// object of the order: the lazy planner takes that move back and puts the
// object elsewhere (without it, neither seed was solved in 30 s). An effort
// budget (sampling rounds), not a time limit, bounds the search.
TEST_F(Cli, DeepPlanarChainTakesBackAPlacementThatWallsInTheNextObject) {
  const fs::path dir = scratch() / "deep_chain";
  RunResult r =
      run(test::program("rsc-make-clutter") + " -q " + shellQuote(dir) + " --m 16 --k 8 --seed 1",
          scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path scene = dir / "clutter_m16_k8";
  r = run(kPreprocess + " -q " + shellQuote(scene), scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const int seed : {12, 15}) {
    const fs::path plan = scratch() / ("deep_chain_" + std::to_string(seed) + ".json");
    r = run(kPlan + " -q " + shellQuote(scene) + " --seed " + std::to_string(seed) +
                " --max-rounds 20 --time-limit 300 -o " + shellQuote(plan),
            scratch());
    ASSERT_EQ(r.code, 0) << "seed " << seed << "\n" << r.output;
    const json j = json::parse(readFile(plan));
    int moves = 0;
    for (const json& step : j.at("steps")) moves += step.at("op") == "manipulate" ? 1 : 0;
    EXPECT_GE(moves, 9) << "seed " << seed << ": the 8 blockers and the goal box";
    r = run(kValidate + " " + shellQuote(scene) + " " + shellQuote(plan), scratch());
    EXPECT_EQ(r.code, 0) << "seed " << seed << "\n" << r.output;
  }
}

}  // namespace
}  // namespace rsc
