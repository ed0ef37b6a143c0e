// The shipped scenes with upstream robots (issue 27): scenes/pr2_kitchen
// (MoveIt's PR2, its SRDF's groups base + right_arm, the planar virtual joint
// as the mobile base) and scenes/ur5_shelf (VAMP's UR5 + Robotiq 85, group
// manipulator). Their robot files are the upstream ones byte for byte; every
// plan validates, the PR2's drives its base, the target is moved last.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "rsc/cache/artifacts.h"
#include "rsc/model/scene.h"
#include "rsc/plan/plan.h"
#include "rsc/planner/rsc.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/proximity/collision.h"
#include "rsc/search/search.h"
#include "rsc/validate/validator.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Every file under `fixture` that the scene ships (the same relative path
// under `shipped`) is byte-identical to it; returns how many were compared.
int expectSameFiles(const fs::path& fixture, const fs::path& shipped) {
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(shipped)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), shipped);
    if (!fs::exists(fixture / rel)) continue;  // the scene's own licence note
    EXPECT_EQ(bytes(e.path()), bytes(fixture / rel)) << rel;
    ++compared;
  }
  return compared;
}

TEST(RobotScenes, RobotFilesAreTheUpstreamOnes) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const fs::path scenes = test::scenesDir();
  // URDF, SRDF, package.xml and every collision mesh.
  EXPECT_GE(expectSameFiles(fixtures / "robots/pr2_description", scenes / "pr2_kitchen/robot"), 20);
  EXPECT_GE(expectSameFiles(fixtures / "robots/vamp_ur5", scenes / "ur5_shelf/robot"), 15);
  // No file the stop hook would refuse.
  for (const char* s : {"pr2_kitchen", "ur5_shelf"}) {
    for (auto it = fs::recursive_directory_iterator(scenes / s);
         it != fs::recursive_directory_iterator(); ++it) {
      const auto& e = *it;
      // A cache rsc-preprocess wrote into the scene is not a shipped file.
      if (e.is_directory() && e.path().filename() == ".rsc-cache") {
        it.disable_recursion_pending();
        continue;
      }
      if (e.is_regular_file()) {
        EXPECT_LE(fs::file_size(e.path()), 3u << 20) << e.path();
      }
    }
  }
}

// One preprocessed scene per test suite (the PR2's sphere models and
// self-collision matrix take half a minute).
struct Prepared {
  Scene scene;
  SceneArtifacts artifacts;
};

std::unique_ptr<Prepared> prepare(const std::string& name) {
  auto p = std::make_unique<Prepared>();
  p->scene = loadScene(test::scenesDir() / name);
  p->artifacts = preprocessScene(p->scene, PreprocessParams{});
  useCachedSelfCollision(p->scene, p->artifacts);
  return p;
}

Plan planSeed(const Prepared& p, std::uint64_t seed) {
  PlannerOptions options;
  options.seed = seed;
  options.time_limit = 60.0;
  const PlanResult result = planRsc(p.scene, p.artifacts, options);
  EXPECT_EQ(result.status, PlanStatus::Solved) << "seed " << seed << ": " << result.message;
  return result.plan;
}

void expectValid(const Scene& scene, const Plan& plan, std::uint64_t seed) {
  const ValidationResult v = validatePlan(scene, plan);
  for (const auto& violation : v.violations)
    ADD_FAILURE() << "seed " << seed << ": " << describe(violation, plan);
  EXPECT_TRUE(v.valid) << "seed " << seed;
}

int manipulateStep(const Plan& plan, const std::string& object) {
  for (int i = 0; i < static_cast<int>(plan.steps.size()); ++i)
    if (plan.steps[i].op == PlanStep::Op::Manipulate && plan.steps[i].object == object) return i;
  return -1;
}

// The start is free with the scene's self-collision matrix (exact geometry).
void expectStartFree(const Scene& scene) {
  CollisionWorld world(scene, 0.0, false, SelfCollisionUse::kCheckNever);
  RobotQuery rq;
  rq.all_contacts = true;
  for (int j = 0; j < static_cast<int>(scene.movables.size()); ++j) rq.movables.push_back(j);
  CollisionReport report;
  EXPECT_FALSE(world.robotInCollision(scene.robot.start, rq, &report)) << world.describe(report);
}

class Pr2Kitchen : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { p_ = prepare("pr2_kitchen").release(); }
  static void TearDownTestSuite() { delete p_; }
  static Prepared* p_;
};
Prepared* Pr2Kitchen::p_ = nullptr;

TEST_F(Pr2Kitchen, PlansTheSrdfGroupsBaseAndRightArmWithTheRestHeld) {
  const Scene& s = p_->scene;
  const RobotModel& m = s.robot_model;
  EXPECT_EQ(s.robot.group, (std::vector<std::string>{"base", "right_arm"}));
  EXPECT_EQ(m.planningJointNames(),
            (std::vector<std::string>{
                "world_joint/x", "world_joint/y", "world_joint/theta", "r_shoulder_pan_joint",
                "r_shoulder_lift_joint", "r_upper_arm_roll_joint", "r_elbow_flex_joint",
                "r_forearm_roll_joint", "r_wrist_flex_joint", "r_wrist_roll_joint"}));
  // The end effector from the SRDF's r_end_effector, the gripper from its group.
  EXPECT_EQ(s.robot.end_effector, "r_wrist_roll_link");
  EXPECT_NE(std::find(s.robot.gripper_links.begin(), s.robot.gripper_links.end(),
                      "r_gripper_l_finger_tip_link"),
            s.robot.gripper_links.end());
  EXPECT_DOUBLE_EQ(m.fixedJointValue(m.jointIndex("torso_lift_joint")), 0.2);
  EXPECT_DOUBLE_EQ(m.lowerLimits()[0], -0.5);
  EXPECT_DOUBLE_EQ(m.upperLimits()[0], 1.8);
  expectStartFree(s);
  // The casters never move relative to the base: a NeverMoving pair of the matrix.
  const int base = m.linkIndex("base_link"), wheel = m.linkIndex("fl_caster_l_wheel_link");
  ASSERT_GE(base, 0);
  ASSERT_GE(wheel, 0);
  EXPECT_TRUE(m.relativelyFixed(base, wheel));
}

TEST_F(Pr2Kitchen, TheTargetIsOutOfReachFromTheStartBase) {
  const Scene& s = p_->scene;
  const RobotModel& m = s.robot_model;
  const Eigen::Vector3d shoulder =
      m.linkPose(s.robot.start, m.linkIndex("r_shoulder_pan_link")).translation();
  const auto& target = s.movables[s.goals.front().object_index];
  // The PR2's arm reaches about 0.8 m from the shoulder (plus 0.18 m to the tool frame).
  EXPECT_GT((target.X_WO.translation() - shoulder).norm(), 1.5);
}

TEST_F(Pr2Kitchen, EveryPlanDrivesTheBaseMovesABlockerAndValidates) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const Plan plan = planSeed(*p_, seed);
    if (plan.steps.empty()) continue;
    expectValid(p_->scene, plan, seed);
    double base_travel = 0.0;
    const Eigen::VectorXd& q0 = p_->scene.robot.start;
    for (const auto& step : plan.steps)
      for (const auto& q : step.path)
        base_travel = std::max(base_travel, std::hypot(q[0] - q0[0], q[1] - q0[1]));
    EXPECT_GT(base_travel, 1.0) << "seed " << seed;
    const int target = manipulateStep(plan, "target");
    EXPECT_EQ(target, static_cast<int>(plan.steps.size()) - 1) << "seed " << seed;
    const int left = manipulateStep(plan, "can_left"), right = manipulateStep(plan, "can_right");
    EXPECT_TRUE(left >= 0 || right >= 0) << "seed " << seed << ": no blocker moved";
  }
}

// robot.base_weight: the base's joints weigh base_weight times their lever
// arms in the path metric (a metre driven moves every point a metre, a
// radian turned moves the farthest point by its radius), while the checks
// keep the lever arms' spacing; a heavier base drives less.
TEST_F(Pr2Kitchen, AHeavyBaseDrivesLessInTheSameValidPlans) {
  Scene& s = p_->scene;
  ASSERT_DOUBLE_EQ(s.robot.base_weight, 3.0);  // the default
  {
    const SearchContext ctx(s, p_->artifacts, PlannerOptions{});
    EXPECT_DOUBLE_EQ(ctx.weights[0], 1.0);  // a translation moves every point that far
    EXPECT_DOUBLE_EQ(ctx.weights[1], 1.0);
    EXPECT_GT(ctx.weights[2], 0.8);  // the arm's reach about the base's axis
    EXPECT_TRUE(ctx.metric_weights.head(3).isApprox(3.0 * ctx.weights.head(3)));
    EXPECT_TRUE(ctx.metric_weights.tail(7) == ctx.weights.tail(7));
    EXPECT_TRUE(ctx.held_metric_weights.head(3).isApprox(3.0 * ctx.held_weights.head(3)));
  }
  const auto baseTravel = [](const Plan& plan) {
    double d = 0.0;
    for (const auto& step : plan.steps)
      for (std::size_t i = 1; i < step.path.size(); ++i)
        d += std::hypot(step.path[i][0] - step.path[i - 1][0],
                        step.path[i][1] - step.path[i - 1][1]);
    return d;
  };
  double light = 0.0, heavy = 0.0;
  for (double weight : {1.0, 3.0}) {
    s.robot.base_weight = weight;
    for (std::uint64_t seed : {1, 2, 3}) {
      const Plan plan = planSeed(*p_, seed);
      expectValid(s, plan, seed);
      (weight == 1.0 ? light : heavy) += baseTravel(plan);
    }
  }
  s.robot.base_weight = 3.0;
  EXPECT_LT(heavy, 0.75 * light) << heavy << " m against " << light << " m";
}

class Ur5Shelf : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { p_ = prepare("ur5_shelf").release(); }
  static void TearDownTestSuite() { delete p_; }
  static Prepared* p_;
};
Prepared* Ur5Shelf::p_ = nullptr;

TEST_F(Ur5Shelf, PlansTheManipulatorGroupFromTheUpstreamFiles) {
  const Scene& s = p_->scene;
  EXPECT_EQ(s.robot.group, (std::vector<std::string>{"manipulator"}));
  EXPECT_EQ(s.robot_model.planningJointNames(),
            (std::vector<std::string>{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                      "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"}));
  expectStartFree(s);
}

TEST_F(Ur5Shelf, PlansMoveABlockerThenTheTargetAndValidate) {
  for (std::uint64_t seed : {1, 2}) {
    const Plan plan = planSeed(*p_, seed);
    if (plan.steps.empty()) continue;
    expectValid(p_->scene, plan, seed);
    const int target = manipulateStep(plan, "target");
    EXPECT_EQ(target, static_cast<int>(plan.steps.size()) - 1) << "seed " << seed;
    const int left = manipulateStep(plan, "can_left"), right = manipulateStep(plan, "can_right");
    EXPECT_TRUE(left >= 0 || right >= 0) << "seed " << seed << ": no blocker moved";
  }
}

// The narrow way into the shelf: RRT-Connect's extensions of the default
// rrt_range (0.6) pass where OMPL's default (a fifth of the joint space's
// diagonal, 1.9 here) rarely does, so the removals' RRTs rarely fail and
// the plans need few calls (seeds 1-4: 22 in all; 45 at 5b90fee, with
// OMPL's range). A budget of calls, not of time.
TEST_F(Ur5Shelf, TheShelfIsPlannedWithinAnRrtCallBudget) {
  int calls = 0;
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    PlannerOptions options;
    options.seed = seed;
    options.time_limit = 60.0;
    const PlanResult result = planRsc(p_->scene, p_->artifacts, options);
    ASSERT_EQ(result.status, PlanStatus::Solved) << "seed " << seed << ": " << result.message;
    expectValid(p_->scene, result.plan, seed);
    EXPECT_LE(result.plan.stats.rrt_calls, 10) << "seed " << seed;
    calls += result.plan.stats.rrt_calls;
  }
  EXPECT_LE(calls, 30);
}

}  // namespace
}  // namespace rsc
