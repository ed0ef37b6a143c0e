// The offline self-collision matrix (self_collision.h): a toy robot with a
// pair of every reason (tests/data/self_collision/toy.urdf says which), its
// cache round trip, its use by the worlds and the validator's per-pair
// check, and MoveIt's own PR2 (fixtures), whose start state only passes the
// start check with the matrix.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "rsc/cache/artifacts.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/self_collision_sampling.h"
#include "rsc/proximity/start_check.h"
#include "rsc/validate/validator.h"
#include "test_process.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using R = SelfCollisionReason;

const std::string kPreprocess = test::program("rsc-preprocess");

fs::path toyUrdf() { return test::dataDir() / "self_collision" / "toy.urdf"; }
fs::path boxMesh() { return test::scenesDir() / "planar_cubicle" / "meshes" / "box.stl"; }

// A scene around the toy robot: one static and one movable 10 m away.
fs::path writeToyScene(const fs::path& dir, const std::string& robot_extra = "") {
  fs::create_directories(dir);
  std::ofstream(dir / "scene.yaml") << "robot:\n"
                                       "  urdf: "
                                    << toyUrdf().string()
                                    << "\n"
                                       "  start: [0, 0.5, 0]\n"
                                       "  end_effector: paddle\n"
                                       "  disable_collisions: [[paddle, disc]]\n"
                                    << robot_extra
                                    << "static:\n"
                                       "  - {name: block, mesh: "
                                    << boxMesh().string()
                                    << ", pose: {xyz: [10, 0, 0]}}\n"
                                       "movable:\n"
                                       "  - name: box\n"
                                       "    mesh: "
                                    << boxMesh().string()
                                    << "\n"
                                       "    pose: {xyz: [10, 0, 1]}\n"
                                       "    grasps: [{xyz: [0, 0, 0.1]}]\n"
                                       "goal: {object: box, pose: {xyz: [10, 1, 1]}}\n";
  return dir;
}

std::map<std::pair<std::string, std::string>, R> byName(const RobotModel& robot,
                                                        const SelfCollisionMatrix& m) {
  std::map<std::pair<std::string, std::string>, R> out;
  for (const auto& p : m.pairs)
    out[{robot.link(p.link_a).name, robot.link(p.link_b).name}] = p.reason;
  return out;
}

class ToyRobot : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::tempDir("self_collision_toy");
    scene_ = std::make_unique<Scene>(loadScene(writeToyScene(dir_)));
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  SelfCollisionParams params(int samples = 2000) const {
    SelfCollisionParams p;
    p.samples = samples;
    p.seed = 7;
    return p;
  }
  fs::path dir_;
  std::unique_ptr<Scene> scene_;
};

TEST_F(ToyRobot, EveryPairGetsTheReasonTheGeometrySays) {
  const CollisionWorld world(*scene_, 0.0);
  const SelfCollisionMatrix m = computeSelfCollisionMatrix(world, params());
  const RobotModel& robot = scene_->robot_model;
  ASSERT_EQ(robot.planningJointNames(), (std::vector<std::string>{"j1", "j2", "j3"}));
  // Linked by index order in the file: base disc stop flag hub piston paddle.
  const std::map<std::pair<std::string, std::string>, R> expected = {
      {{"base", "disc"}, R::kAdjacent},
      {{"base", "stop"}, R::kAdjacent},
      {{"base", "flag"}, R::kAdjacent},
      {{"base", "hub"}, R::kAdjacent},
      {{"hub", "piston"}, R::kAdjacent},
      {{"piston", "paddle"}, R::kAdjacent},
      {{"disc", "stop"}, R::kNeverMoving},
      {{"disc", "flag"}, R::kNeverMoving},
      {{"stop", "flag"}, R::kNeverMoving},
      {{"disc", "paddle"}, R::kScene},
      {{"stop", "paddle"}, R::kDefault},
      {{"disc", "piston"}, R::kAlways},
      {{"base", "piston"}, R::kNever},
      {{"base", "paddle"}, R::kNever},
      // MoveIt merges fixed joints: disc and stop are the base's body, which j1 joins to the hub.
      {{"disc", "hub"}, R::kAdjacent},
      {{"stop", "hub"}, R::kAdjacent},
      {{"stop", "piston"}, R::kNever},
      {{"flag", "hub"}, R::kNever},
      {{"flag", "piston"}, R::kNever},
      {{"flag", "paddle"}, R::kNever},
      {{"hub", "paddle"}, R::kNever}};
  const auto got = byName(robot, m);
  for (const auto& [pair, reason] : expected) {
    const auto it = got.find(pair);
    if (it == got.end()) {
      ADD_FAILURE() << pair.first << "-" << pair.second << ": not in the matrix (expected "
                    << selfCollisionReasonName(reason) << ")";
      continue;
    }
    EXPECT_EQ(selfCollisionReasonName(it->second), std::string(selfCollisionReasonName(reason)))
        << pair.first << "-" << pair.second;
  }
  EXPECT_EQ(got.size(), expected.size()) << "every pair of the 7 links is decided";
  const auto counts = m.counts();
  EXPECT_EQ(counts[static_cast<int>(R::kNever)], 7);
  EXPECT_EQ(counts[static_cast<int>(R::kAdjacent)], 8);
  EXPECT_EQ(m.samples, 2000);
  // The always pair is in contact nearly always.
  EXPECT_GE(m.find(robot.linkIndex("disc"), robot.linkIndex("piston"))->fraction, 0.95);
  // find is symmetric; a pair that is sometimes in contact is not listed.
  EXPECT_EQ(m.find(robot.linkIndex("piston"), robot.linkIndex("disc")),
            m.find(robot.linkIndex("disc"), robot.linkIndex("piston")));
}

TEST_F(ToyRobot, DeterministicForASeedAndEachPairCheckableOnItsOwn) {
  const CollisionWorld world(*scene_, 0.0);
  const SelfCollisionMatrix a = computeSelfCollisionMatrix(world, params());
  const SelfCollisionMatrix b = computeSelfCollisionMatrix(world, params());
  ASSERT_EQ(a.pairs.size(), b.pairs.size());
  for (std::size_t i = 0; i < a.pairs.size(); ++i) {
    EXPECT_EQ(a.pairs[i].link_a, b.pairs[i].link_a);
    EXPECT_EQ(a.pairs[i].reason, b.pairs[i].reason);
    EXPECT_EQ(a.pairs[i].fraction, b.pairs[i].fraction);
  }
  // The validator's per-pair decision agrees with the matrix for every
  // sampled pair (the same samples, drawn one by one).
  const RobotModel& robot = scene_->robot_model;
  for (const auto& p : a.pairs) {
    if (p.reason != R::kDefault && p.reason != R::kAlways && p.reason != R::kNever) continue;
    EXPECT_EQ(classifySampledPair(world, p.link_a, p.link_b, params()), p.reason)
        << robot.link(p.link_a).name << "-" << robot.link(p.link_b).name;
  }
  // A sample is a pure function of (seed, k).
  EXPECT_TRUE(selfCollisionSample(robot, 7, 123).isApprox(selfCollisionSample(robot, 7, 123), 0.0));
  EXPECT_FALSE(selfCollisionSample(robot, 7, 123).isApprox(selfCollisionSample(robot, 8, 123)));
  EXPECT_TRUE(robot.withinLimits(selfCollisionSample(robot, 7, 5)));
  EXPECT_THROW(computeSelfCollisionMatrix(world, params(-1)), std::invalid_argument);
}

TEST_F(ToyRobot, HeldJointsMakePairsNeverMovingAndSrdfLinesNameTheReason) {
  const RobotModel& robot = scene_->robot_model;
  // flag_joint is off the chain: the flag never moves relative to the base's
  // welded links, but does relative to the hub.
  EXPECT_TRUE(robot.relativelyFixed(robot.linkIndex("flag"), robot.linkIndex("disc")));
  EXPECT_FALSE(robot.relativelyFixed(robot.linkIndex("flag"), robot.linkIndex("hub")));
  const CollisionWorld world(*scene_, 0.0);
  const SelfCollisionMatrix m = computeSelfCollisionMatrix(world, params(200));
  const std::string lines = srdfDisableLines(robot, m);
  EXPECT_NE(
      lines.find("  <disable_collisions link1=\"disc\" link2=\"piston\" reason=\"Always\"/>\n"),
      std::string::npos)
      << lines;
  EXPECT_NE(lines.find("link1=\"disc\" link2=\"flag\" reason=\"NeverMoving\""), std::string::npos)
      << lines;
}

TEST_F(ToyRobot, WorldsSkipTheMatrixPairsAndCheckersTestTheNeverOnes) {
  const CollisionWorld plain(*scene_, 0.0);
  const SelfCollisionMatrix m = computeSelfCollisionMatrix(plain, params());
  const RobotModel& robot = scene_->robot_model;
  const int disc = robot.linkIndex("disc"), piston = robot.linkIndex("piston"),
            flag = robot.linkIndex("flag");
  // Without the matrix, the start state (j2 = 0.5) has the piston in the disc.
  EXPECT_FALSE(checkStartState(plain).empty());
  StartCheckOptions start;
  start.self_collision = &m;
  EXPECT_TRUE(checkStartState(plain, start).empty())
      << describeStartContacts(plain, checkStartState(plain, start));

  scene_->self_collision = m;
  const auto link = [](int i) { return BodyRef{BodyRef::Kind::RobotLink, i}; };
  const CollisionWorld planner(*scene_, 0.0);
  const CollisionWorld checker(*scene_, 0.0, false, SelfCollisionUse::kCheckNever);
  EXPECT_TRUE(AllowedCollisions::ignored(planner.allowed().get(link(disc), link(piston))));
  EXPECT_TRUE(AllowedCollisions::ignored(planner.allowed().get(link(flag), link(piston))));
  EXPECT_TRUE(AllowedCollisions::ignored(checker.allowed().get(link(disc), link(piston))));
  EXPECT_FALSE(AllowedCollisions::ignored(checker.allowed().get(link(flag), link(piston))));
  EXPECT_TRUE(checkStartState(checker).empty());
}

TEST_F(ToyRobot, CacheKeepsTheMatrixAndItsParametersEnterTheFingerprint) {
  PreprocessParams params;
  params.self_collision_samples = 300;
  params.placements_per_object = 5;
  const SceneArtifacts a = preprocessScene(*scene_, params);
  ASSERT_FALSE(a.self_collision.empty());
  const fs::path cache = dir_ / "cache.rsccache";
  saveArtifacts(cache, a);
  const SceneArtifacts b = loadArtifacts(cache, *scene_);
  ASSERT_EQ(b.self_collision.pairs.size(), a.self_collision.pairs.size());
  for (std::size_t i = 0; i < a.self_collision.pairs.size(); ++i) {
    EXPECT_EQ(b.self_collision.pairs[i].link_a, a.self_collision.pairs[i].link_a);
    EXPECT_EQ(b.self_collision.pairs[i].link_b, a.self_collision.pairs[i].link_b);
    EXPECT_EQ(b.self_collision.pairs[i].reason, a.self_collision.pairs[i].reason);
  }
  EXPECT_EQ(b.self_collision.samples, 300);
  EXPECT_EQ(b.params.self_collision_samples, 300);
  PreprocessParams other = params;
  other.self_collision_samples = 301;
  EXPECT_NE(computeFingerprint(*scene_, other), computeFingerprint(*scene_, params));
  useCachedSelfCollision(*scene_, b);
  EXPECT_EQ(scene_->self_collision.pairs.size(), a.self_collision.pairs.size());
}

TEST_F(ToyRobot, PreprocessReportsTheCountsAndWritesSrdfLines) {
  const fs::path srdf = dir_ / "pairs.srdf", report = dir_ / "report.json";
  const test::RunResult r = test::run(
      kPreprocess + " " + test::shellQuote(dir_) + " --self-collision-samples 500 --placements 5" +
          " --write-srdf-pairs " + test::shellQuote(srdf) + " --report " + test::shellQuote(report),
      dir_);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find(
                "self-collision matrix: adjacent 8, never moving 3, SRDF 0, scene 1, default 1, "
                "always 1, never 7 (500 samples)"),
            std::string::npos)
      << r.output;
  const std::string lines = test::readFile(srdf);
  EXPECT_NE(lines.find("<disable_collisions link1=\"stop\" link2=\"paddle\" reason=\"Default\"/>"),
            std::string::npos)
      << lines;
  const nlohmann::json j = nlohmann::json::parse(test::readFile(report));
  EXPECT_EQ(j["self_collision"]["counts"]["Always"], 1);
  EXPECT_EQ(j["self_collision"]["samples"], 500);
  EXPECT_EQ(j["self_collision"]["pairs"].size(), 21u);
}

// The validator: default and always pairs may touch, never pairs are tested.
Plan standStill(const Scene& scene, const Eigen::VectorXd& q) {
  Plan plan;
  plan.scene = scene.name;
  plan.joints = scene.robot_model.planningJointNames();
  PlanStep step;
  step.path = {q};
  plan.steps.push_back(step);
  return plan;
}

std::vector<std::string> selfViolations(const Scene& scene, const Plan& plan) {
  ValidateOptions opt;
  opt.stop_at_first = false;
  opt.self_collision_samples = 500;
  std::vector<std::string> out;
  for (const Violation& v : validatePlan(scene, plan, opt).violations)
    if (v.rule == "self-collision") out.push_back(v.message);
  return out;
}

TEST_F(ToyRobot, ValidatorLetsAlwaysPairsTouchAndTestsNeverPairs) {
  // The piston in the disc's rim (an Always pair): not a violation.
  Eigen::VectorXd q(3);
  q << 0.0, 0.5, 0.0;
  EXPECT_TRUE(selfViolations(*scene_, standStill(*scene_, q)).empty());
  // Without the scene's [paddle, disc] pair, the paddle across the rim is.
  Scene bare = loadScene(writeToyScene(dir_ / "bare"));
  bare.robot.disable_collisions.clear();
  bare.robot.scene_disable_collisions = 0;
  q << 0.0, 0.3, 0.0;
  const auto found = selfViolations(bare, standStill(bare, q));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NE(found[0].find("link 'disc' vs link 'paddle'"), std::string::npos) << found[0];
  // A matrix that calls the pair "never" (a sampling that missed its
  // contact) lets the planner skip it; the validator still tests it.
  const RobotModel& robot = bare.robot_model;
  SelfCollisionMatrix m = computeSelfCollisionMatrix(CollisionWorld(bare, 0.0), params(500));
  ASSERT_EQ(m.find(robot.linkIndex("disc"), robot.linkIndex("paddle")), nullptr)
      << "sometimes in contact";
  m.pairs.push_back({robot.linkIndex("disc"), robot.linkIndex("paddle"), R::kNever, 0.0});
  std::sort(m.pairs.begin(), m.pairs.end(),
            [](const SelfCollisionPair& a, const SelfCollisionPair& b) {
              return std::make_pair(a.link_a, a.link_b) < std::make_pair(b.link_a, b.link_b);
            });
  bare.self_collision = m;
  const CollisionWorld planner(bare, 0.0);
  EXPECT_FALSE(planner.robotInCollision(q, RobotQuery{}));
  EXPECT_EQ(selfViolations(bare, standStill(bare, q)).size(), 1u);
}

// --- MoveIt's PR2 (fixtures) -------------------------------------------------

fs::path writePr2Scene(const fs::path& fixtures, const fs::path& dir) {
  const fs::path pr2 = fixtures / "robots" / "pr2_description";
  fs::create_directories(dir);
  std::ofstream(dir / "scene.yaml")
      << "# The PR2 as moveit_resources has it, its URDF and SRDF unchanged; a fixed base.\n"
         "robot:\n"
         "  urdf: "
      << (pr2 / "urdf" / "robot.xml").string()
      << "\n"
         "  srdf: "
      << (pr2 / "srdf" / "robot.xml").string()
      << "\n"
         "  end_effector: r_wrist_roll_link\n"
         "  start: [0.1, 0, 0, 0, -0.5, 0, -0.5, 0]\n"
         "static:\n"
         "  - {name: block, mesh: "
      << boxMesh().string()
      << ", pose: {xyz: [10, 0, 0]}}\n"
         "movable:\n"
         "  - name: box\n"
         "    mesh: "
      << boxMesh().string()
      << "\n"
         "    pose: {xyz: [10, 0, 0.1]}\n"
         "    grasps: [{xyz: [0, 0, 0.1]}]\n"
         "goal: {object: box, pose: {xyz: [10, 0.5, 0.1]}}\n";
  return dir;
}

TEST(Pr2, StartCheckPassesWithTheMatrixAndItNamesWheelAndShoulderPairs) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const fs::path dir = writePr2Scene(fixtures, test::tempDir("pr2_matrix"));
  const Scene scene = loadScene(dir);
  const RobotModel& robot = scene.robot_model;
  ASSERT_EQ(robot.dof(), 8);
  const CollisionWorld world(scene, 0.0);
  // What a new user met (issue 27): base/wheel and shoulder pairs in
  // contact. The wheels hang on held caster joints, so even without a matrix
  // they are skipped now (never moving); the right shoulder moves.
  const std::string before = describeStartContacts(world, checkStartState(world));
  EXPECT_EQ(before.find("wheel"), std::string::npos) << before;
  EXPECT_NE(before.find("link 'r_shoulder_pan_link' vs link 'r_upper_arm_link'"), std::string::npos)
      << before;

  SelfCollisionParams p;
  p.samples = 1000;
  const auto t0 = std::chrono::steady_clock::now();
  const SelfCollisionMatrix m = computeSelfCollisionMatrix(world, p);
  std::printf("PR2 matrix, %d samples: %.2f s, %zu pairs\n", p.samples,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              m.pairs.size());
  StartCheckOptions start;
  start.self_collision = &m;
  const auto after = checkStartState(world, start);
  EXPECT_TRUE(after.empty()) << describeStartContacts(world, after);

  const auto reasons = byName(robot, m);
  const auto reasonOf = [&](const std::string& a, const std::string& b) -> std::string {
    int ia = robot.linkIndex(a), ib = robot.linkIndex(b);
    const SelfCollisionPair* pair = m.find(ia, ib);
    return pair ? selfCollisionReasonName(pair->reason) : "tested";
  };
  // The casters are off the planned chain (torso and right arm): held.
  EXPECT_EQ(reasonOf("base_link", "fl_caster_l_wheel_link"), "NeverMoving");
  EXPECT_EQ(reasonOf("base_link", "br_caster_r_wheel_link"), "NeverMoving");
  EXPECT_EQ(reasonOf("l_shoulder_pan_link", "l_upper_arm_link"), "NeverMoving");
  // The right shoulder moves: in contact in the default state.
  const std::string right = reasonOf("r_shoulder_pan_link", "r_upper_arm_link");
  EXPECT_TRUE(right == "Default" || right == "Always") << right;
  EXPECT_EQ(reasonOf("r_shoulder_pan_link", "r_shoulder_lift_link"), "Adjacent");
  EXPECT_GT(m.counts()[static_cast<int>(R::kNever)], 0);
  fs::remove_all(dir);
}

TEST(Pr2, PreprocessRunsOnTheUpstreamFilesAndReportsThePairs) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const fs::path dir = writePr2Scene(fixtures, test::tempDir("pr2_preprocess"));
  const fs::path report = dir / "report.json";
  const test::RunResult r = test::run(
      kPreprocess + " " + test::shellQuote(dir) +
          " --self-collision-samples 1000 --placements 5 --report " + test::shellQuote(report),
      dir);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(test::readFile(report));
  std::map<std::string, std::string> reason;
  for (const auto& p : j["self_collision"]["pairs"])
    reason[p["link1"].get<std::string>() + " " + p["link2"].get<std::string>()] = p["reason"];
  EXPECT_EQ(reason["base_link fl_caster_l_wheel_link"], "NeverMoving");
  EXPECT_EQ(reason["base_link bl_caster_r_wheel_link"], "NeverMoving");
  EXPECT_TRUE(reason["r_shoulder_pan_link r_upper_arm_link"] == "Default" ||
              reason["r_shoulder_pan_link r_upper_arm_link"] == "Always")
      << reason["r_shoulder_pan_link r_upper_arm_link"];
  EXPECT_EQ(reason["r_shoulder_pan_link r_shoulder_lift_link"], "Adjacent");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rsc
