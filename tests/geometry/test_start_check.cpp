// Scenes that other people write: the start state checked at load
// (checkStartState, rsc-plan / rsc-preprocess exit 2), the goal checked for
// a usable grasp before any search (checkGoalFeasibility, rsc-plan exit 3 at
// once), and rsc-preprocess's warning when the approach corridors are
// blocked (approachWarnings). Fixtures: tests/data/start_check, each the
// tests/data/rsc/direct scene with one change.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "rsc/cache/artifacts.h"
#include "rsc/common/error.h"
#include "rsc/model/scene.h"
#include "rsc/planner/feasibility.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/start_check.h"
#include "test_process.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using test::run;
using test::RunResult;
using test::shellQuote;

const std::string kPlan = test::program("rsc-plan");
const std::string kPreprocess = test::program("rsc-preprocess");

fs::path fixture(const std::string& name) { return test::dataDir() / "start_check" / name; }
fs::path direct() { return test::dataDir() / "rsc" / "direct"; }

// --- checkStartState ------------------------------------------------------

TEST(StartCheck, ShippedAndTestScenesStartCollisionFree) {
  for (const fs::path& dir :
       {test::scenesDir() / "planar_cubicle", test::scenesDir() / "tools",
        test::scenesDir() / "workshop", direct(), test::dataDir() / "rsc" / "walled",
        fixture("resting"), fixture("unreachable_goal")}) {
    const Scene scene = loadScene(dir);
    const auto contacts = checkStartState(scene);
    EXPECT_TRUE(contacts.empty()) << dir << ": " << describeStartContacts(scene, contacts);
  }
}

TEST(StartCheck, MountedBaseRestingOnItsTableIsReportedNotRejected) {
  // The planar arm's base cylinder ends exactly on the raised table top.
  const Scene scene = loadScene(test::dataDir() / "rsc" / "mounted");
  const CollisionWorld world(scene, 0.0);
  EXPECT_TRUE(checkStartState(world).empty())
      << describeStartContacts(world, checkStartState(world));
  // Touching at zero gap may count either way (the base's cylinder and the
  // table are convex volumes, tested by MPR); named, it is named so.
  const auto touching = fixedLinkContacts(world);
  if (!touching.empty()) {
    EXPECT_EQ(describeStartContacts(world, touching),
              "link 'base_link' vs static 'table' (overlap 0.0 mm)");
  }
  // The table raised 1 mm into the base: reported with its depth.
  Scene sunk = scene;
  const int table = sunk.staticIndex("table");
  ASSERT_GE(table, 0);
  sunk.statics[table].X_WO.translation().z() += 0.001;
  const CollisionWorld sunk_world(sunk, 0.0);
  const auto fixed = fixedLinkContacts(sunk_world);
  ASSERT_EQ(fixed.size(), 1u) << describeStartContacts(sunk_world, fixed);
  EXPECT_EQ(describeStartContacts(sunk_world, fixed),
            "link 'base_link' vs static 'table' (overlap 1.0 mm)");
  // Nothing to say for the unmounted arm of `direct`.
  const Scene free_base = loadScene(direct());
  EXPECT_TRUE(fixedLinkContacts(CollisionWorld(free_base, 0.0)).empty());
}

TEST(StartCheck, LinkInsideAStaticIsNamedWithItsDepth) {
  const Scene scene = loadScene(fixture("link_in_static"));
  const auto contacts = checkStartState(scene);
  ASSERT_EQ(contacts.size(), 1u) << describeStartContacts(scene, contacts);
  const StartContact& c = contacts[0];
  EXPECT_EQ(c.a.kind, BodyRef::Kind::RobotLink);
  EXPECT_EQ(c.a.index, scene.robot_model.linkIndex("link2"));
  EXPECT_EQ(c.b.kind, BodyRef::Kind::Static);
  EXPECT_EQ(c.b.index, scene.staticIndex("post"));
  // link2 (5 cm wide) crosses the 10 cm post: far more than the tolerance.
  EXPECT_GT(c.depth, 0.02);
  const std::string text = describeStartContacts(scene, contacts);
  EXPECT_TRUE(contains(text, "link 'link2' vs static 'post' (overlap ")) << text;
  EXPECT_THROW_MSG(requireCollisionFreeStart(scene), InputError,
                   "start state in collision: link 'link2'");
  EXPECT_THROW_MSG(requireCollisionFreeStart(scene), InputError, scene.file.string());
}

// The depth found for a box pushed into the table by p: nothing up to the
// 2 mm tolerance, then the box against the table with depth p (the MPR
// depth of a box in a slab is the push, to well under a millimetre).
TEST(StartCheck, RestingContactIsAllowedUpToTwoMillimetres) {
  Scene scene = loadScene(direct());
  const int front = scene.movableIndex("front");
  ASSERT_GE(front, 0);
  for (double p : {-0.001, 0.0, 0.001, 0.0015, 0.0019, 0.0025, 0.004, 0.01}) {
    scene.movables[front].X_WO.translation().z() = 0.05 - p;
    const auto contacts = checkStartState(scene);
    SCOPED_TRACE("box " + std::to_string(p * 1000) +
                 " mm into the table: " + describeStartContacts(scene, contacts));
    if (p <= 0.002) {
      EXPECT_TRUE(contacts.empty());
      continue;
    }
    ASSERT_EQ(contacts.size(), 1u);
    EXPECT_EQ(contacts[0].a.kind, BodyRef::Kind::Movable);
    EXPECT_EQ(contacts[0].a.index, front);
    EXPECT_EQ(contacts[0].b.kind, BodyRef::Kind::Static);
    EXPECT_EQ(contacts[0].b.index, scene.staticIndex("table"));
    EXPECT_NEAR(contacts[0].depth, p, 5e-4);
  }
}

TEST(StartCheck, ObjectsOverlappingByOneCentimetreAreNamedBoth) {
  const Scene scene = loadScene(fixture("overlap"));
  const auto contacts = checkStartState(scene);
  ASSERT_EQ(contacts.size(), 1u) << describeStartContacts(scene, contacts);
  EXPECT_EQ(contacts[0].a.kind, BodyRef::Kind::Movable);
  EXPECT_EQ(contacts[0].b.kind, BodyRef::Kind::Movable);
  EXPECT_EQ(contacts[0].a.index, scene.movableIndex("front"));
  EXPECT_EQ(contacts[0].b.index, scene.movableIndex("beside"));
  EXPECT_NEAR(contacts[0].depth, 0.01, 5e-4);
}

TEST(StartCheck, RobotAgainstAMovableAndItselfToo) {
  Scene scene = loadScene(direct());
  // The 'front' box moved onto link1 at the start configuration.
  std::vector<Pose> X_WL;
  scene.robot_model.forwardKinematics(scene.robot.start, X_WL);
  const int link1 = scene.robot_model.linkIndex("link1");
  const int front = scene.movableIndex("front");
  scene.movables[front].X_WO.translation().head<2>() =
      (X_WL[link1] * Eigen::Vector3d(0.25, 0, 0)).head<2>();
  auto contacts = checkStartState(scene);
  ASSERT_FALSE(contacts.empty());
  EXPECT_EQ(contacts[0].a.kind, BodyRef::Kind::RobotLink);
  EXPECT_EQ(contacts[0].a.index, link1);
  EXPECT_EQ(contacts[0].b.kind, BodyRef::Kind::Movable);
  EXPECT_EQ(contacts[0].b.index, front);

  // The arm folded onto itself: j2 and j3 at +-2.8 put link3 across link1.
  scene = loadScene(direct());
  scene.robot.start << 0.0, 2.8, 2.8;
  contacts = checkStartState(scene);
  bool self = false;
  for (const auto& c : contacts)
    self |= c.a.kind == BodyRef::Kind::RobotLink && c.b.kind == BodyRef::Kind::RobotLink;
  EXPECT_TRUE(self) << describeStartContacts(scene, contacts);
}

// --- checkGoalFeasibility --------------------------------------------------

TEST(Feasibility, SolvableScenesAreFeasible) {
  for (const fs::path& dir : {direct(), test::scenesDir() / "planar_cubicle",
                              test::scenesDir() / "tools", test::scenesDir() / "workshop"}) {
    const Scene scene = loadScene(dir);
    const Feasibility f = checkGoalFeasibility(scene);
    EXPECT_TRUE(f.feasible) << dir << ": " << f.reason;
    EXPECT_GE(f.feasible_grasp, 0) << dir;
    EXPECT_TRUE(f.reason.empty()) << dir;
  }
}

TEST(Feasibility, GoalOutOfReachNamesEveryGrasp) {
  const Scene scene = loadScene(fixture("unreachable_goal"));
  const auto t0 = std::chrono::steady_clock::now();
  const Feasibility f = checkGoalFeasibility(scene);
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("checkGoalFeasibility(unreachable_goal): %.3f s\n", t);
  EXPECT_FALSE(f.feasible);
  EXPECT_EQ(f.feasible_grasp, -1);
  const MovableObject& obj = scene.movables[scene.goals.front().object_index];
  int at_goal = 0;
  for (const GraspFailure& g : f.failures)
    if (g.at_goal) {
      ++at_goal;
      EXPECT_TRUE(contains(g.reason, "out of reach")) << g.reason;
    }
  EXPECT_EQ(at_goal, static_cast<int>(obj.grasps.size()));
  for (int g = 0; g < static_cast<int>(obj.grasps.size()); ++g)
    EXPECT_TRUE(contains(f.reason, "grasp " + std::to_string(g) + ": ")) << f.reason;
  EXPECT_TRUE(contains(f.reason, "goal object 'goal_box'")) << f.reason;
}

TEST(Feasibility, CollidingSolutionsNameWhatTheyHit) {
  // The walled cubicle: the only grasp the arm reaches puts link3 into the wall.
  const Scene scene = loadScene(test::dataDir() / "rsc" / "walled");
  const Feasibility f = checkGoalFeasibility(scene);
  EXPECT_FALSE(f.feasible);
  EXPECT_TRUE(contains(f.reason, "colliding: link 'link3' vs static 'wall'")) << f.reason;
}

TEST(Feasibility, BlockedCorridorsCountWithTheCache) {
  const Scene scene = loadScene(fixture("approach_down"));
  PreprocessParams params;
  params.placements_per_object = 10;
  const SceneArtifacts a = preprocessScene(scene, params);
  // Without the flags the goal is fine (the direct scene's geometry) ...
  EXPECT_TRUE(checkGoalFeasibility(scene).feasible);
  // ... with them, every start grasp is one the search never tries.
  const Feasibility f = checkGoalFeasibility(scene, {}, &a);
  EXPECT_FALSE(f.feasible);
  EXPECT_TRUE(contains(f.reason, "approach corridor blocked")) << f.reason;
  FeasibilityOptions off;
  off.approach_prefilter = false;
  EXPECT_TRUE(checkGoalFeasibility(scene, off, &a).feasible);
}

// --- approachWarnings ------------------------------------------------------

TEST(ApproachWarnings, CorridorsIntoTheTableAreNamedWithTheCause) {
  PreprocessParams params;
  params.placements_per_object = 20;
  const Scene bad = loadScene(fixture("approach_down"));
  const auto warnings = approachWarnings(bad, preprocessScene(bad, params));
  // At least the two boxes in front of the cubicle ('far', in a corner of
  // the table out of reach, may keep a clear pair at some sampled placement).
  ASSERT_GE(warnings.size(), 2u);
  for (const std::string& w : warnings) {
    EXPECT_TRUE(contains(w, "blocked by static geometry along the approach corridor")) << w;
    EXPECT_TRUE(contains(w, "robot.approach axis [0 0 1], length 0.06, width 0.03 x 0.03")) << w;
    EXPECT_TRUE(contains(w, "static 'table'")) << w;
    EXPECT_TRUE(contains(w, "downwards")) << w;
    EXPECT_TRUE(contains(w, "check robot.approach")) << w;
  }
  // Their start grasps all blocked (and the placements all or nearly all).
  EXPECT_TRUE(contains(warnings[0], "object 'goal_box': ")) << warnings[0];
  EXPECT_TRUE(contains(warnings[1], "object 'front': ")) << warnings[1];
  for (int i : {0, 1})
    EXPECT_TRUE(contains(warnings[i], "pairs (start pose included) are blocked") ||
                contains(warnings[i], "every grasp at its start pose is blocked"))
        << warnings[i];

  const Scene good = loadScene(direct());
  EXPECT_TRUE(approachWarnings(good, preprocessScene(good, params)).empty());
}

TEST(ApproachWarnings, AllPairsBlocked) {
  const Scene scene = loadScene(fixture("approach_down"));
  SceneArtifacts a;
  a.objects.resize(scene.movables.size());
  for (auto& o : a.objects) {
    o.initial_grasp_clear.assign(4, 0);
    o.placements.resize(8);
    for (auto& pc : o.placements) pc.grasp_clear.assign(4, 0);
  }
  a.objects[2].placements[3].grasp_clear[1] = 1;  // 'far' keeps one pair
  const auto warnings = approachWarnings(scene, a);
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_TRUE(contains(warnings[0], "object 'goal_box': all 36 grasp/placement pairs"))
      << warnings[0];
  EXPECT_TRUE(contains(
      warnings[2],
      "object 'far': every grasp at its start pose is blocked by static geometry along the "
      "approach corridor (robot.approach axis [0 0 1], length 0.06, width 0.03 x 0.03): "
      "4 of 4 (and 31 of 32 at its placements), so it cannot be picked up"))
      << warnings[2];
}

// --- settle hints -------------------------------------------------------------

TEST(StartCheck, ObjectSunkIntoItsSupportGetsTheLiftThatMakesItRest) {
  const Scene scene = loadScene(fixture("sunk"));
  const auto contacts = checkStartState(scene);
  ASSERT_EQ(contacts.size(), 1u) << describeStartContacts(scene, contacts);
  EXPECT_NEAR(contacts[0].lift, 0.010, 1e-4);
  EXPECT_NE(describeStartContacts(scene, contacts)
                .find("movable 'front' vs static 'table' (overlap 10.0 mm); lift 'front' by 10.0 "
                      "mm to rest "
                      "on 'table'"),
            std::string::npos)
      << describeStartContacts(scene, contacts);
  EXPECT_THROW_MSG(requireCollisionFreeStart(scene), InputError, "rsc-preprocess --settle");
  // Deeper than 2 cm: no hint (that is not mesh noise or a rounded export).
  const fs::path dir = test::tempDir("sunk_deep");
  std::string text = test::readFile(fixture("sunk") / "scene.yaml");
  const std::string scenes = "../../../../scenes";
  for (std::size_t at; (at = text.find(scenes)) != std::string::npos;)
    text.replace(at, scenes.size(), test::scenesDir().string());
  const std::string z = "0.640, 0.000, 0.040";
  text.replace(text.find(z), z.size(), "0.640, 0.000, 0.025");
  std::ofstream(dir / "scene.yaml") << text;
  const Scene deep = loadScene(dir);
  const auto deep_contacts = checkStartState(deep);
  ASSERT_EQ(deep_contacts.size(), 1u);
  EXPECT_TRUE(std::isnan(deep_contacts[0].lift));
  EXPECT_EQ(describeStartContacts(deep, deep_contacts).find("lift"), std::string::npos);
  fs::remove_all(dir);
}

// --- the programs ----------------------------------------------------------

class StartCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { root_ = new fs::path(test::tempDir("start_cli")); }
  static void TearDownTestSuite() {
    const auto* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    if (suite && suite->Passed()) fs::remove_all(*root_);
    delete root_;
  }
  static fs::path scratch() { return *root_; }
  static fs::path cacheOf(const std::string& name) { return *root_ / (name + ".rsccache"); }
  static RunResult preprocess(const std::string& name, const std::string& extra = "") {
    return run(kPreprocess + " -q " + shellQuote(fixture(name)) + " --out " +
                   shellQuote(cacheOf(name)) + " --force" + extra,
               scratch());
  }
  static RunResult plan(const std::string& name, const std::string& extra = "") {
    return run(kPlan + " -q " + shellQuote(fixture(name)) + " --cache " +
                   shellQuote(cacheOf(name)) + extra,
               scratch());
  }
  static fs::path* root_;
};
fs::path* StartCli::root_ = nullptr;

TEST_F(StartCli, LinkInsideAStaticExitsTwoNamingBoth) {
  const std::string file = (fixture("link_in_static") / "scene.yaml").string();
  for (const RunResult& r : {preprocess("link_in_static"), plan("link_in_static")}) {
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_TRUE(contains(
        r.output, file + ": start state in collision: link 'link2' vs static 'post' (overlap "))
        << r.output;
    EXPECT_TRUE(contains(r.output, " mm)")) << r.output;
  }
  EXPECT_FALSE(fs::exists(cacheOf("link_in_static"))) << "no cache for a bad scene";
}

TEST_F(StartCli, ObjectsOverlappingExitTwoNamingBoth) {
  const RunResult r = preprocess("overlap");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(
      r.output, "start state in collision: movable 'front' vs movable 'beside' (overlap 10.0 mm)"))
      << r.output;
}

TEST_F(StartCli, SettleWritesALiftedCopyThatPassesAndLeavesTheOriginal) {
  // The sunk scene with absolute mesh paths, in a folder of its own.
  const fs::path dir = scratch() / "settle";
  fs::create_directories(dir);
  std::string text = test::readFile(fixture("sunk") / "scene.yaml");
  const std::string scenes = "../../../../scenes";
  for (std::size_t at; (at = text.find(scenes)) != std::string::npos;)
    text.replace(at, scenes.size(), test::scenesDir().string());
  std::ofstream(dir / "scene.yaml") << text;
  RunResult r = run(
      kPreprocess + " " + shellQuote(dir) + " --out " + shellQuote(dir / "c.rsccache"), scratch());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "lift 'front' by 10.0 mm to rest on 'table'")) << r.output;

  r = run(kPreprocess + " " + shellQuote(dir) + " --settle", scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(
      contains(r.output, "movable 'front': z 0.04 -> 0.05 (lifted 10.0 mm to rest on 'table')"))
      << r.output;
  EXPECT_EQ(test::readFile(dir / "scene.yaml"), text) << "the original is never changed";
  const fs::path settled = dir / "scene.settled.yaml";
  ASSERT_TRUE(fs::exists(settled));
  // Only the height changed: comments and layout stay.
  std::string expected = text;
  const std::string z = "[0.640, 0.000, 0.040]";
  expected.replace(expected.find(z), z.size(), "[0.640, 0.000, 0.05]");
  EXPECT_EQ(test::readFile(settled), expected);
  const Scene fixed = loadScene(settled);
  EXPECT_TRUE(checkStartState(fixed).empty())
      << describeStartContacts(fixed, checkStartState(fixed));
  r = run(kPreprocess + " -q " + shellQuote(settled) + " --out " + shellQuote(dir / "c.rsccache"),
          scratch());
  EXPECT_EQ(r.code, 0) << r.output;
  // Nothing to settle in a scene that rests.
  r = run(kPreprocess + " " + shellQuote(settled) + " --settle", scratch());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "nothing to settle")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "scene.settled.settled.yaml"));
}

TEST_F(StartCli, RestingAtZeroGapOrOneMillimetreInIsAccepted) {
  RunResult r = preprocess("resting");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(contains(r.output, "start state")) << r.output;
  r = plan("resting", " --time-limit 0.5");
  EXPECT_NE(r.code, 2) << r.output;
  EXPECT_FALSE(contains(r.output, "start state")) << r.output;
}

TEST_F(StartCli, UnreachableGoalExitsThreeAtOnceSayingWhyPerGrasp) {
  RunResult r = preprocess("unreachable_goal");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto t0 = std::chrono::steady_clock::now();
  r = plan("unreachable_goal", " --time-limit 30");
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("rsc-plan unreachable_goal: exit %d after %.3f s\n", r.code, t);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_LT(t, 5.0) << "a goal out of reach must fail before the search (time limit 30 s)";
  EXPECT_TRUE(contains(r.output, "no plan")) << r.output;
  EXPECT_TRUE(contains(r.output, "goal object 'goal_box'")) << r.output;
  for (int g = 0; g < 4; ++g)
    EXPECT_TRUE(contains(r.output, "grasp " + std::to_string(g) + ": ")) << r.output;
  EXPECT_TRUE(contains(r.output, "out of reach")) << r.output;
  EXPECT_FALSE(contains(r.output, "time limit")) << r.output;
}

TEST_F(StartCli, BlockedCorridorsGetAPreprocessWarningInTheReport) {
  const fs::path report = scratch() / "approach_down.json";
  RunResult r = preprocess("approach_down", " --report " + shellQuote(report));
  ASSERT_EQ(r.code, 0) << r.output;  // -q: warnings are printed all the same
  EXPECT_TRUE(contains(r.output, "rsc-preprocess: warning: object 'goal_box': ")) << r.output;
  EXPECT_TRUE(contains(r.output, "blocked by static geometry along the approach corridor"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "check robot.approach")) << r.output;
  const auto j = nlohmann::json::parse(test::readFile(report));
  ASSERT_TRUE(j.at("warnings").is_array());
  ASSERT_GE(j["warnings"].size(), 2u) << j["warnings"];
  EXPECT_TRUE(contains(j["warnings"][0].get<std::string>(), "static 'table'"));
  // An up-to-date cache reports the same.
  r = run(kPreprocess + " -q " + shellQuote(fixture("approach_down")) + " --out " +
              shellQuote(cacheOf("approach_down")) + " --report " + shellQuote(report),
          scratch());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "warning: object 'front'")) << r.output;
  EXPECT_EQ(nlohmann::json::parse(test::readFile(report)).at("warnings"), j["warnings"]);
  // The planner then says at once why it cannot start.
  r = plan("approach_down", " --time-limit 30");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "approach corridor blocked")) << r.output;
}

}  // namespace
}  // namespace rsc
