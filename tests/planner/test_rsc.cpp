// RSC search on toy scenes with known answers, plus determinism and the
// unsolvable case. Every plan is replayed by the independent validator.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>

#include "rsc/cache/artifacts.h"
#include "rsc/common/error.h"
#include "rsc/model/allowed_collisions.h"
#include "rsc/model/scene.h"
#include "rsc/plan/plan.h"
#include "rsc/planner/planner_registry.h"
#include "rsc/planner/rsc.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/scenegen/crowd.h"
#include "rsc/validate/validator.h"
#include "test_support.h"

namespace rsc {
namespace {

struct Problem {
  Scene scene;
  SceneArtifacts artifacts;
};

Problem load(const std::string& name) {
  Problem p{loadScene(test::dataDir() / "rsc" / name), {}};
  PreprocessParams params;
  params.placements_per_object = 150;
  p.artifacts = preprocessScene(p.scene, params);
  return p;
}

// Searches are bounded by effort (kRoundBudget sampling rounds, more than
// the 500 idle rounds after which a stuck search stops); the default time
// limit is only a safety net that a loaded machine does not reach. The tests
// of the time limit pass their own.
constexpr int kRoundBudget = 1000;
constexpr double kSafetyNet = 3600.0;

PlannerOptions effortBound() {
  PlannerOptions opt;
  opt.max_rounds = kRoundBudget;
  opt.time_limit = kSafetyNet;
  return opt;
}

PlanResult solve(const Problem& p, std::uint64_t seed, double time_limit = kSafetyNet) {
  PlannerOptions opt = effortBound();
  opt.seed = seed;
  opt.time_limit = time_limit;
  return planRsc(p.scene, p.artifacts, opt);
}

void expectValid(const Problem& p, const Plan& plan, std::uint64_t seed) {
  const ValidationResult v = validatePlan(p.scene, plan);
  for (const auto& violation : v.violations)
    ADD_FAILURE() << "seed " << seed << ": " << describe(violation, plan);
  EXPECT_TRUE(v.valid) << "seed " << seed;
}

// Seeds 1-3 solve, move exactly `moved` (in execution order) and pass the
// validator; `more` checks anything else about each plan.
void expectSolvesMoving(const Problem& p, const std::vector<std::string>& moved,
                        const std::function<void(const PlanResult&, std::uint64_t)>& more = {}) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const PlanResult r = solve(p, seed);
    ASSERT_EQ(r.status, PlanStatus::Solved) << "seed " << seed << ": " << r.message;
    EXPECT_EQ(r.plan.objects_moved, moved) << "seed " << seed;
    if (more) more(r, seed);
    expectValid(p, r.plan, seed);
  }
}

TEST(Rsc, DirectBlockerMovesFirstAndUnreachableBoxNever) {
  // The box in front of the opening blocks every way out of the cubicle;
  // the far box is beyond the arm's reach and can never block.
  expectSolvesMoving(load("direct"), {"front", "goal_box"}, [](const PlanResult& r, std::uint64_t) {
    ASSERT_FALSE(r.plan.steps.empty());
    EXPECT_EQ(r.plan.steps.front().op, PlanStep::Op::Navigate);
    EXPECT_EQ(r.plan.steps.back().op, PlanStep::Op::Manipulate);
    EXPECT_EQ(r.plan.steps.back().object, "goal_box");
  });
}

TEST(Rsc, FirstNavigateFromTheStartIsCheckedForBlockers) {
  // Nothing blocks the goal's own Manipulate; only the way from the start
  // configuration to the first grasp passes through the side box.
  expectSolvesMoving(load("first_nav"), {"side", "goal_box"});
}

TEST(Rsc, GraspPathTouchingNearAnotherGraspIsPlannedAgainForTheGraspUsed) {
  // The first grasp path (the straight line from the start) is valid only
  // under the union of the four grasps' touch allowances. Rejecting it and
  // failing the node, as before, failed every round the same way: no plan in
  // 30 s. Planned again for the grasp reached, it solves in the first round
  // (or before any round, by the order of removals of the blocking graph).
  expectSolvesMoving(load("corner"), {"goal_box"}, [](const PlanResult& r, std::uint64_t seed) {
    EXPECT_LE(r.plan.stats.rounds, 1) << "seed " << seed;
  });
}

TEST(Rsc, ObjectStandingOnTheGoalPoseIsMovedFirst) {
  // The goal pose is occupied: the squatter is a blocker of the goal's
  // Manipulate (its placement a constraint, not a dead end) and moves first.
  expectSolvesMoving(load("occupied_goal"), {"squatter", "goal_box"});
}

// The shipped crowd (issue 25) with default options, as rsc-plan runs it:
// every plan, the carried target's Manipulate included, passes the exact
// validator (a report had the target grazing the table mid-segment).
TEST(Rsc, ShippedCrowdK08PlansPassTheValidator) {
  Problem p{loadScene(test::scenesDir() / "crowd_k08"), {}};
  p.artifacts = preprocessScene(p.scene, PreprocessParams{});
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    PlannerOptions opt = effortBound();
    opt.seed = seed;
    const PlanResult r = planRsc(p.scene, p.artifacts, opt);
    ASSERT_EQ(r.status, PlanStatus::Solved) << "seed " << seed << ": " << r.message;
    EXPECT_EQ(r.plan.objects_moved.back(), "target") << "seed " << seed;
    expectValid(p, r.plan, seed);
  }
}

// The generated crowd of 4 (seed 1) with plan seed 17: the target's grasp
// that the plan first took had no straight lift (IK along the line), and the
// can was slid over the table the way a planar arm slides what it carries,
// checked raised above it, while the Panda's joint-space segment dipped it
// into the table. A 3-D arm lifts what it carries or takes another grasp.
TEST(Rsc, ThreeDimensionalArmNeverSlidesTheCanOverTheTable) {
  const auto dir = test::tempDir("rsc_crowd_k04");
  const crowd::Written w =
      crowd::writeCrowdScene(dir, 4, 1, test::scenesDir() / "common" / "panda_description");
  Problem p{loadScene(w.dir), {}};
  p.artifacts = preprocessScene(p.scene, PreprocessParams{});
  for (std::uint64_t seed : {17u, 1u}) {
    PlannerOptions opt;
    opt.seed = seed;
    const PlanResult r = planRsc(p.scene, p.artifacts, opt);
    ASSERT_EQ(r.status, PlanStatus::Solved) << "seed " << seed << ": " << r.message;
    expectValid(p, r.plan, seed);
  }
}

TEST(Rsc, ObjectsRestingAtZeroGapArePickedAndPlacedAtZeroGap) {
  // Boxes rest exactly on the table; every placement rests exactly too (the
  // planar arm reaches its grasps only in the boxes' plane).
  expectSolvesMoving(load("zero_gap"), {"front", "goal_box"},
                     [](const PlanResult& r, std::uint64_t seed) {
                       for (const PlanStep& st : r.plan.steps)
                         if (st.op == PlanStep::Op::Manipulate) {
                           EXPECT_NEAR(st.final_pose.translation().z(), 0.050, 1e-9)
                               << "seed " << seed << " " << st.object;
                         }
                     });
}

TEST(Rsc, NavigateStepsEndWithTheStraightApproachAndStartWithTheRetreat) {
  const Problem p = load("zero_gap");
  const PlanResult r = solve(p, 1);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  const RobotModel& robot = p.scene.robot_model;
  const Eigen::Vector3d axis = p.scene.robot.approach_axis;
  const double length = p.scene.robot.approach_length;
  std::map<std::string, Pose> X_WO;
  for (const auto& m : p.scene.movables) X_WO[m.name] = m.X_WO;
  for (std::size_t i = 0; i < r.plan.steps.size(); ++i) {
    const PlanStep& st = r.plan.steps[i];
    if (st.op == PlanStep::Op::Manipulate) {
      X_WO[st.object] = st.final_pose;
      continue;
    }
    // The straight part: on the line of the next grasp, orientation fixed,
    // from approach_length back to the grasp.
    ASSERT_LT(i + 1, r.plan.steps.size());
    const PlanStep& next = r.plan.steps[i + 1];
    const int o = p.scene.movableIndex(next.object);
    const Pose X_WG = X_WO[next.object] * p.scene.movables[o].grasps[next.grasp];
    ASSERT_GE(st.approach_from, 0) << "step " << i;
    const auto offset = [&](const Eigen::VectorXd& q) {
      const Pose X_GE = X_WG.inverse() * robot.endEffectorPose(q);
      const double along = -X_GE.translation().dot(axis);
      return std::make_pair(along, (X_GE.translation() + along * axis).norm());
    };
    EXPECT_NEAR(offset(st.path[st.approach_from]).first, length, 1e-3) << "step " << i;
    for (std::size_t k = st.approach_from; k + 1 < st.path.size(); ++k)
      for (double f : {0.0, 0.25, 0.5, 0.75})
        EXPECT_LE(offset(st.path[k] + f * (st.path[k + 1] - st.path[k])).second, 1e-3)
            << "step " << i << " waypoint " << k;
    EXPECT_NEAR(offset(st.path.back()).first, 0.0, 1e-4);
    if (i > 0) {
      ASSERT_GE(st.retreat_to, 0) << "step " << i << " follows a release";
      const PlanStep& prev = r.plan.steps[i - 1];
      const int po = p.scene.movableIndex(prev.object);
      const Pose X_WR = prev.final_pose * p.scene.movables[po].grasps[prev.grasp];
      const Pose X_RE = X_WR.inverse() * robot.endEffectorPose(st.path[st.retreat_to]);
      EXPECT_NEAR(-X_RE.translation().dot(axis), length, 1e-3) << "step " << i;
    }
  }
}

TEST(Rsc, StartInsideThePaddingIsPlannedFrom) {
  // link1 starts 5 mm from a post: valid at padding 0, inside the 1 cm
  // padding. The first motion leaves the contact.
  expectSolvesMoving(load("start_near"), {"front", "goal_box"});
}

TEST(Rsc, RobotMountedOnItsTablePlans) {
  // The base link rests on the table (zero gap): inside the padding in every
  // configuration, but it never moves, so it is never tested against statics.
  const Problem p = load("mounted");
  const AllowedCollisions acm = AllowedCollisions::fromScene(p.scene);
  EXPECT_TRUE(acm.ignoresAllStatics(p.scene.robot_model.linkIndex("base_link")));
  EXPECT_FALSE(acm.ignoresAllStatics(p.scene.robot_model.linkIndex("link1")));
  expectSolvesMoving(p, {"front", "goal_box"});
}

TEST(Rsc, ObjectThatAPathCanGoAroundIsNotMoved) {
  // The goal's Manipulate path can carry it around the box "aside". The
  // paper's PlanManipulation ignores every object not yet in O_FUT, so its
  // path runs through "aside", which then has to move; planned around every
  // object first, nothing else moves.
  const Problem p = load("aside");
  expectSolvesMoving(p, {"goal_box"});
  PlannerOptions paper = effortBound();
  paper.seed = 1;
  paper.prefer_free_paths = false;
  paper.blocking_graph = false;  // the paper's RSC rounds alone
  const PlanResult r = planRsc(p.scene, p.artifacts, paper);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  EXPECT_EQ(r.plan.objects_moved, (std::vector<std::string>{"aside", "goal_box"}));
  expectValid(p, r.plan, 1);
}

TEST(Rsc, SameSeedGivesTheSamePlan) {
  const Problem p = load("direct");
  const PlanResult a = solve(p, 7), b = solve(p, 7);
  ASSERT_EQ(a.status, PlanStatus::Solved);
  ASSERT_EQ(b.status, PlanStatus::Solved);
  EXPECT_EQ(planToJson(a.plan, {true}), planToJson(b.plan, {true}));
}

// The door closes the cubicle: it must be swung open first, on its hinge.
// Its Manipulate path is planned on the constraint (retraction, Eq. 4):
// everywhere along it (waypoints and between them) the door only turns about
// the hinge, within its limits; the validator agrees.
TEST(Rsc, HingedDoorIsOpenedFirstAlongItsHinge) {
  const Problem p = load("door");
  int door_index = -1;
  for (size_t i = 0; i < p.scene.movables.size(); ++i)
    if (p.scene.movables[i].name == "door") door_index = static_cast<int>(i);
  ASSERT_GE(door_index, 0);
  const MovableObject& door = p.scene.movables[door_index];
  ASSERT_TRUE(door.motion.has_value());
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    // 70-130 sampling rounds (4-6 s in a Release build): most door placements
    // leave no straight retreat from the door's edge past the cubicle.
    const PlanResult r = solve(p, seed);
    ASSERT_EQ(r.status, PlanStatus::Solved) << "seed " << seed << ": " << r.message;
    EXPECT_EQ(r.plan.objects_moved, (std::vector<std::string>{"door", "goal_box"}))
        << "seed " << seed;
    double max_off = 0.0, min_yaw = 1e9, max_yaw = -1e9;
    for (const PlanStep& step : r.plan.steps) {
      if (step.op != PlanStep::Op::Manipulate || step.object != "door") continue;
      const Pose X_EO = door.grasps[step.grasp].inverse();
      for (size_t i = 0; i + 1 < step.path.size(); ++i)
        for (int k = 0; k <= 10; ++k) {
          const Eigen::VectorXd q = step.path[i] + (step.path[i + 1] - step.path[i]) * (k / 10.0);
          const auto v = constraintCoordinates(door, p.scene.robot_model.endEffectorPose(q) * X_EO);
          for (int c = 0; c < 5; ++c) max_off = std::max(max_off, std::abs(v[c]));
          min_yaw = std::min(min_yaw, v[5]);
          max_yaw = std::max(max_yaw, v[5]);
        }
      const auto v_end = constraintCoordinates(door, step.final_pose);
      EXPECT_GT(v_end[5], 0.3) << "seed " << seed << ": the door is opened";
    }
    EXPECT_LT(max_off, 1e-3) << "seed " << seed << ": the door leaves its hinge";
    EXPECT_GE(min_yaw, door.motion->lower[5] - 1e-3) << "seed " << seed;
    EXPECT_LE(max_yaw, door.motion->upper[5] + 1e-3) << "seed " << seed;
    expectValid(p, r.plan, seed);
  }
}

TEST(Rsc, WalledInGoalStopsWhenItsRoundsCannotProgressSayingWhatWasTried) {
  // No grasp of the walled-in box has a valid IK goal: every round fails
  // before any RRT call, so the search stops long before its limit.
  const Problem p = load("walled");
  const PlanResult r = solve(p, 1);
  EXPECT_EQ(r.status, PlanStatus::Infeasible) << r.message;
  EXPECT_LT(r.plan.stats.t_total, 10.0);
  EXPECT_EQ(r.plan.stats.rrt_calls, 0);
  EXPECT_NE(r.message.find("the search cannot progress"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("most failures at grasp ('goal_box' "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("could never be grasped"), std::string::npos) << r.message;
}

TEST(Rsc, SearchThatNeedsMoreTimeSaysWhichLimitItReached) {
  // The door needs tens of rounds; a tenth of a second is not enough.
  const Problem p = load("door");
  const PlanResult r = solve(p, 1, 0.1);
  EXPECT_EQ(r.status, PlanStatus::TimeLimit) << r.message;
  EXPECT_LT(r.plan.stats.t_total, 3.0);  // the limit is honoured (slack for sanitizer builds)
  EXPECT_NE(r.message.find("time limit 0.1 s reached"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("most failures at "), std::string::npos) << r.message;
}

// The effort budget stops the search after that many sampling rounds, however
// much time is left, with the same result on any machine.
TEST(Rsc, RoundBudgetStopsTheSearchWithEffortLimit) {
  const Problem p = load("door");
  PlannerOptions opt = effortBound();
  opt.seed = 1;
  opt.time_limit = 3600.0;
  opt.max_rounds = 2;
  opt.blocking_graph = false;  // only the RSC rounds count
  const PlanResult r = planRsc(p.scene, p.artifacts, opt);
  EXPECT_EQ(r.status, PlanStatus::EffortLimit) << r.message;
  EXPECT_EQ(r.plan.stats.rounds, 2);
  EXPECT_NE(r.message.find("round budget (max_rounds 2) used up after 2 sampling round(s)"),
            std::string::npos)
      << r.message;
  const PlanResult again = planRsc(p.scene, p.artifacts, opt);
  EXPECT_EQ(again.message, r.message);
  EXPECT_EQ(again.plan.stats.nodes, r.plan.stats.nodes);
}

// --- several goals, objects moved twice, the planners ------------------------

PlanResult solveWith(const Problem& p, const std::string& planner, std::uint64_t seed,
                     double time_limit = kSafetyNet) {
  PlannerOptions opt = effortBound();
  opt.planner = planner;
  opt.seed = seed;
  opt.time_limit = time_limit;
  return planRsc(p.scene, p.artifacts, opt);
}

// Each goal object ends at its goal pose (the last Manipulate of it).
void expectGoalsReached(const Problem& p, const Plan& plan, std::uint64_t seed) {
  for (const GoalSpec& g : p.scene.goals) {
    const PlanStep* last = nullptr;
    for (const PlanStep& s : plan.steps)
      if (s.op == PlanStep::Op::Manipulate && s.object == g.object) last = &s;
    ASSERT_NE(last, nullptr) << "seed " << seed << ": '" << g.object << "' never moved";
    EXPECT_LT((last->final_pose.translation() - g.X_WO.translation()).norm(), 1e-9)
        << "seed " << seed;
  }
}

TEST(Planners, MonotoneRscProvesTheSwapImpossibleNamingTheCycle) {
  // Each box stands on the other's goal: moved once, each must go before
  // the other. Known before any search.
  const Problem p = load("swap");
  const PlanResult r = solveWith(p, "rsc", 1);
  EXPECT_EQ(r.status, PlanStatus::Infeasible) << r.message;
  EXPECT_EQ(r.plan.stats.rounds, 0);
  EXPECT_EQ(r.plan.stats.rrt_calls, 0);
  EXPECT_NE(r.message.find("monotone planning (every object moved at most once) cannot solve it"),
            std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("(cycle 'box_a' -> 'box_b' -> 'box_a')"), std::string::npos)
      << r.message;
}

TEST(Planners, DefaultPlannerSolvesTheSwapMovingABoxTwice) {
  const Problem p = load("swap");
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const PlanResult r = solveWith(p, kDefaultPlanner, seed);
    ASSERT_EQ(r.status, PlanStatus::Solved) << "seed " << seed << ": " << r.message;
    const auto& moved = r.plan.objects_moved;
    const auto twice = [&](const char* name) {
      return std::count(moved.begin(), moved.end(), name) >= 2;
    };
    EXPECT_TRUE(twice("box_a") || twice("box_b")) << "seed " << seed;
    expectGoalsReached(p, r.plan, seed);
    expectValid(p, r.plan, seed);
    // Between the two sub-plans the robot retreats straight from the box
    // it has just put down.
    bool retreat_then_approach = false;
    for (const PlanStep& s : r.plan.steps)
      retreat_then_approach =
          retreat_then_approach ||
          (s.op == PlanStep::Op::Navigate && s.retreat_to > 0 && s.approach_from > s.retreat_to);
    EXPECT_TRUE(retreat_then_approach) << "seed " << seed;
  }
  // Deterministic for a seed.
  EXPECT_EQ(planToJson(solveWith(p, kDefaultPlanner, 5).plan, {true}),
            planToJson(solveWith(p, kDefaultPlanner, 5).plan, {true}));
}

TEST(Planners, OneGoalSceneGivesTheSamePlanWithEitherPlanner) {
  // A buffer cannot help one goal: rsc-buffers is monotone RSC there.
  const Problem p = load("direct");
  EXPECT_EQ(planToJson(solveWith(p, "rsc", 4).plan, {true}),
            planToJson(solveWith(p, "rsc-buffers", 4).plan, {true}));
}

TEST(Planners, RequestOtherThanTheScenesIsPlanned) {
  // Only box_a's goal: box_b stands there, is not a goal, and is moved
  // out of the way once (monotone).
  const Problem p = load("swap");
  PlannerOptions opt = effortBound();
  opt.planner = "rsc";
  opt.seed = 2;
  PlanRequest request = PlanRequest::fromScene(p.scene);
  ASSERT_EQ(request.goals.size(), 2u);
  request.goals.pop_back();
  const PlanResult r = planRequest(p.scene, p.artifacts, opt, request);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  EXPECT_EQ(r.plan.objects_moved, (std::vector<std::string>{"box_b", "box_a"}));
  EXPECT_LT(
      (r.plan.steps.back().final_pose.translation() - request.goals[0].X_WO.translation()).norm(),
      1e-9);
  // Goals met by the start need nothing.
  PlanRequest met;
  met.start = p.scene.robot.start;
  met.goals = {
      {p.scene.movableIndex("box_b"), p.scene.movables[p.scene.movableIndex("box_b")].X_WO}};
  const PlanResult none = planRequest(p.scene, p.artifacts, opt, met);
  EXPECT_EQ(none.status, PlanStatus::Solved) << none.message;
  EXPECT_TRUE(none.plan.steps.empty());
  // A request that does not fit the scene is an input error.
  PlanRequest bad = met;
  bad.goals.push_back(bad.goals.front());
  EXPECT_THROW(planRequest(p.scene, p.artifacts, opt, bad), InputError);
  bad.goals = {{7, Pose::Identity()}};
  EXPECT_THROW(planRequest(p.scene, p.artifacts, opt, bad), InputError);
}

TEST(Planners, GoalReachedAtTheStartIsDisturbedOnlyWhenNeededAndRestored) {
  // `front` is at its goal already but stands before the cubicle's
  // opening: kept first (no way to goal_box), then moved aside and put back.
  const Problem p = load("direct");
  PlanRequest request = PlanRequest::fromScene(p.scene);
  const int front = p.scene.movableIndex("front");
  request.goals.push_back({front, p.scene.movables[front].X_WO});
  PlannerOptions opt = effortBound();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    opt.seed = seed;
    const PlanResult r = planRequest(p.scene, p.artifacts, opt, request);
    ASSERT_EQ(r.status, PlanStatus::Solved) << "seed " << seed << ": " << r.message;
    EXPECT_EQ(std::count(r.plan.objects_moved.begin(), r.plan.objects_moved.end(), "front"), 2)
        << "seed " << seed;
    const PlanStep* last_front = nullptr;
    for (const PlanStep& s : r.plan.steps)
      if (s.op == PlanStep::Op::Manipulate && s.object == "front") last_front = &s;
    ASSERT_NE(last_front, nullptr);
    EXPECT_LT(
        (last_front->final_pose.translation() - p.scene.movables[front].X_WO.translation()).norm(),
        1e-9);
  }
  // Goal poses that overlap each other: impossible for every planner.
  request.goals.back().X_WO = request.goals.front().X_WO;
  const PlanResult clash = planRequest(p.scene, p.artifacts, opt, request);
  EXPECT_EQ(clash.status, PlanStatus::Infeasible);
  EXPECT_EQ(clash.message, "the goal poses of 'goal_box' and 'front' overlap");
}

TEST(Planners, KnownByNameAndAnUnknownNameIsAnInputError) {
  for (const std::string& name : plannerNames()) {
    const auto planner = makePlanner(name);
    ASSERT_NE(planner, nullptr) << name;
    EXPECT_EQ(planner->name(), name);
    ASSERT_NE(findPlanner(name), nullptr) << name;
    EXPECT_FALSE(findPlanner(name)->description.empty());
  }
  EXPECT_NE(std::find(plannerNames().begin(), plannerNames().end(), kDefaultPlanner),
            plannerNames().end());
  EXPECT_EQ(makePlanner("nope"), nullptr);
  const Problem p = load("direct");
  try {
    solveWith(p, "nope", 1);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown planner 'nope' (known: rsc, rsc-buffers)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rsc
