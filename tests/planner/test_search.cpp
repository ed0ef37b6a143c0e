// The search primitives (search.h) one at a time, on toy scenes with known
// answers: a blocked grasp names its blocker, a placement avoids a given
// swept volume, a transit plan with and without an allowed contact, and a
// world state other than the scene's start.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "rsc/cache/artifacts.h"
#include "rsc/model/allowed_collisions.h"
#include "rsc/model/scene.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/search/search.h"
#include "rsc/validate/validator.h"
#include "test_support.h"

namespace rsc {
namespace {

// The "direct" toy: goal_box deep in the cubicle, `front` before its
// opening (every way in passes through it), `far` out of the arm's reach.
class Primitive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(loadScene(test::dataDir() / "rsc" / "direct"));
    PreprocessParams params;
    params.placements_per_object = 150;
    artifacts_ = new SceneArtifacts(preprocessScene(*scene_, params));
  }
  static void TearDownTestSuite() {
    delete artifacts_;
    delete scene_;
  }
  void SetUp() override {
    PlannerOptions opt;
    opt.seed = 3;
    opt.time_limit = 30;
    context_ = std::make_unique<SearchContext>(*scene_, *artifacts_, opt);
    ws_ = std::make_unique<Workspace>(*context_);
    prim_ = std::make_unique<Primitives>(*ws_);
  }
  int index(const char* name) const { return scene_->movableIndex(name); }

  static Scene* scene_;
  static SceneArtifacts* artifacts_;
  std::unique_ptr<SearchContext> context_;
  std::unique_ptr<Workspace> ws_;
  std::unique_ptr<Primitives> prim_;
};
Scene* Primitive::scene_ = nullptr;
SceneArtifacts* Primitive::artifacts_ = nullptr;

TEST(CheckSpacing, KeepsEveryPointBetweenTwoChecksClearOfObstacles) {
  constexpr double kSlack = SearchContext::kMarginSlack;
  for (double margin : {0.01, 0.005, 0.003, 0.002, 0.001, 2 * kSlack}) {
    const double s = checkSpacing(margin, 0.02);
    EXPECT_GT(s, 0.0) << margin;
    EXPECT_LE(s, 0.02) << margin;
    // A point between two checks is within s / 2 of a checked state, where
    // it is `margin` clear: at least kSlack clear.
    EXPECT_LE(s / 2, margin - kSlack + 1e-15) << margin;
  }
  EXPECT_LE(checkSpacing(0.05, 0.02), 0.02);        // never coarser than check_step
  EXPECT_DOUBLE_EQ(checkSpacing(0.0, 0.02), 0.02);  // exact checks: nothing to bound
}

// Segments whose states the padded check passes at the RRT's spacing never
// touch anything with exact geometry in between (the validator's rule), at
// a padding well below half the check step.
TEST_F(Primitive, PaddedSegmentsCheckedAtTheirSpacingStayClearInBetween) {
  PlannerOptions opt;
  opt.seed = 5;
  opt.padding = 0.003;
  const SearchContext ctx(*scene_, *artifacts_, opt);
  Workspace ws(ctx);
  Primitives prim(ws);
  const double step = checkSpacing(opt.padding, opt.check_step);
  std::vector<int> all;
  for (int i = 0; i < static_cast<int>(scene_->movables.size()); ++i) all.push_back(i);
  RobotQuery exact;
  exact.movables = all;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int passed = 0, near_misses = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Config a(ctx.lower.size()), b(ctx.lower.size());
    for (int j = 0; j < a.size(); ++j) {
      a[j] = ctx.lower[j] + u(ws.rng) * (ctx.upper[j] - ctx.lower[j]);
      b[j] = a[j] + (u(ws.rng) - 0.5) * 0.6;
    }
    b = b.cwiseMax(ctx.lower).cwiseMin(ctx.upper);
    const double l1 = (ctx.weights.array() * (b - a).array().abs()).sum();
    const int n = std::max(1, static_cast<int>(std::ceil(l1 / step)));
    bool ok = true;
    for (int k = 0; k <= n && ok; ++k)
      ok = prim.navValid(a + (b - a) * (static_cast<double>(k) / n), all);
    if (!ok) continue;
    ++passed;
    // Twenty times finer, exact geometry.
    for (int k = 0; k <= 20 * n; ++k) {
      const Config q = a + (b - a) * (static_cast<double>(k) / (20 * n));
      ASSERT_FALSE(ws.exactWorld().robotInCollision(q, exact))
          << "trial " << trial << " at " << k << "/" << 20 * n;
    }
    // At the old spacing (check_step) the same segment would have been
    // passed with fewer states: count those that the finer one needed.
    const int coarse = std::max(1, static_cast<int>(std::ceil(l1 / opt.check_step)));
    if (coarse < n) ++near_misses;
  }
  EXPECT_GT(passed, 20);
  EXPECT_GT(near_misses, 0);
}

TEST_F(Primitive, BlockedGraspNamesItsBlocker) {
  const int goal = index("goal_box");
  // Among no other movable the grasp is planned (through `front`), ...
  const auto grasp = prim_->planGrasp(goal, {});
  ASSERT_TRUE(grasp.has_value());
  EXPECT_EQ(grasp->path.front(), scene_->robot.start);
  EXPECT_EQ(grasp->path.back(), grasp->q);
  EXPECT_EQ(grasp->retreat_to, -1);  // nothing released before
  // ... and `front`, only `front`, is what the path runs through.
  EXPECT_EQ(prim_->identifyBlockers(grasp->path, -1, Pose::Identity(), {goal}),
            std::vector<int>{index("front")});
  // With `front` as an obstacle there is no grasp at all.
  EXPECT_FALSE(prim_->planGrasp(goal, {index("front")}).has_value());
}

TEST_F(Primitive, PlacementAvoidsAGivenSweptVolume) {
  const int front = index("front");
  const auto grasp = prim_->planGrasp(front, {});
  ASSERT_TRUE(grasp.has_value());
  PlacementRequest free;
  const std::vector<PlacementGoal> placements =
      prim_->findPlacements(front, grasp->grasp, grasp->q, free);
  ASSERT_FALSE(placements.empty());
  const PlacementGoal& p = placements.front();
  EXPECT_GE(p.candidate, 0);
  // That pose, asked for alone, is found while C_V is empty ...
  PlacementRequest only;
  only.poses = {p.X_WO};
  only.free = false;
  ASSERT_EQ(prim_->findPlacements(front, grasp->grasp, grasp->q, only).size(), 1u);
  // ... and refused once C_V holds the object carried there (its hull
  // swept at that very pose).
  prim_->addSweptVolumes(front, grasp->grasp, {p.q}, {});
  ASSERT_GT(ws_->cv.size(), 0u);
  EXPECT_TRUE(ws_->cv.intersects(ws_->query_mesh[front], p.X_WO, context_->options.padding));
  EXPECT_TRUE(prim_->findPlacements(front, grasp->grasp, grasp->q, only).empty());
  // Free placements now all keep the padding away from C_V.
  const std::vector<PlacementGoal> after =
      prim_->findPlacements(front, grasp->grasp, grasp->q, free);
  EXPECT_FALSE(after.empty());
  for (const PlacementGoal& a : after)
    EXPECT_FALSE(ws_->cv.intersects(ws_->query_mesh[front], a.X_WO, context_->options.padding));
}

TEST_F(Primitive, TransferCarriesTheObjectFromItsGraspToAPlacement) {
  const int front = index("front");
  const auto grasp = prim_->planGrasp(front, {});
  ASSERT_TRUE(grasp.has_value());
  PlacementRequest free;
  const auto placements = prim_->findPlacements(front, grasp->grasp, grasp->q, free);
  ASSERT_FALSE(placements.empty());
  const auto transfer = prim_->planTransfer(front, grasp->grasp, grasp->q, placements, {});
  ASSERT_TRUE(transfer.has_value());
  ASSERT_GE(transfer->placement, 0);
  ASSERT_LT(transfer->placement, static_cast<int>(placements.size()));
  // From the grasp to the chosen placement's grasp configuration: the
  // object carried rigidly ends exactly at that placement.
  EXPECT_EQ(transfer->path.front(), grasp->q);
  EXPECT_EQ(transfer->path.back(), placements[transfer->placement].q);
  const Pose X_EO = scene_->movables[front].grasps[grasp->grasp].inverse();
  const Pose end = scene_->robot_model.endEffectorPose(transfer->path.back()) * X_EO;
  EXPECT_LT((end.translation() - placements[transfer->placement].X_WO.translation()).norm(), 1e-6);
  // Nothing else stands in its way (goal_box is in the cubicle, far away).
  EXPECT_TRUE(prim_->identifyBlockers(transfer->path, front, X_EO, {}).empty());
  // The planar arm slides it: not a transfer to keep for later.
  EXPECT_EQ(transfer->lift_to, -1);
  EXPECT_FALSE(prim_->transferStillValid(front, grasp->grasp, *transfer, {}));
}

// A lifting transfer kept for later (the lazy planner keeps the target's):
// valid where it was planned, not once an object stands on its way, and
// never for an arm that slides objects.
TEST(TransferStillValid, HoldsUntilAnObjectStandsOnItsWay) {
  const Scene scene = loadScene(test::scenesDir() / "panda_table");
  PreprocessParams params;
  params.placements_per_object = 150;
  const SceneArtifacts artifacts = preprocessScene(scene, params);
  PlannerOptions opt;
  opt.seed = 5;
  opt.time_limit = 30;
  const SearchContext context(scene, artifacts, opt);
  Workspace ws(context);
  Primitives prim(ws);
  const int box = scene.movableIndex("box_left"), can = scene.movableIndex("can");
  const int other = scene.movableIndex("box_right");
  const auto grasp = prim.planGrasp(box, {can, other});
  ASSERT_TRUE(grasp.has_value());
  PlacementRequest free;
  free.obstacles = {can, other};
  const auto placements = prim.findPlacements(box, grasp->grasp, grasp->q, free);
  ASSERT_FALSE(placements.empty());
  const auto transfer =
      prim.planTransfer(box, grasp->grasp, grasp->q, placements, {can, other}, true);
  ASSERT_TRUE(transfer.has_value());
  ASSERT_GE(transfer->lift_to, 0) << "the Panda lifts";
  EXPECT_TRUE(prim.transferStillValid(box, grasp->grasp, *transfer, {can, other}));
  // The can where the carried box is halfway along the path.
  const Pose X_EO = scene.movables[box].grasps[grasp->grasp].inverse();
  const Config& mid = transfer->path[transfer->path.size() / 2];
  ws.setObjectPose(can, scene.robot_model.endEffectorPose(mid) * X_EO);
  EXPECT_FALSE(prim.transferStillValid(box, grasp->grasp, *transfer, {can, other}));
  // Not among the obstacles: it does not count.
  EXPECT_TRUE(prim.transferStillValid(box, grasp->grasp, *transfer, {other}));
  // A path cut short at its set-down is not a transfer.
  TransferPlan broken = *transfer;
  broken.down_from = static_cast<int>(broken.path.size());
  EXPECT_FALSE(prim.transferStillValid(box, grasp->grasp, broken, {other}));
}

TEST_F(Primitive, ScopedObjectPoseRestoresEveryWorldOnException) {
  const int front = index("front");
  CollisionWorld& exact = ws_->exactWorld();
  const Pose before = ws_->world.objectPose(front);
  const Pose there = before * poseFromXyzRpy({0.1, 0.0, 0.0}, {0.0, 0.0, 0.5});
  const auto allAt = [&](const Pose& X) {
    return ws_->world.objectPose(front).isApprox(X, 0.0) &&
           ws_->near_world.objectPose(front).isApprox(X, 0.0) &&
           exact.objectPose(front).isApprox(X, 0.0);
  };
  try {
    const Workspace::ScopedObjectPose at(*ws_, front, there);
    EXPECT_TRUE(allAt(there));
    throw std::runtime_error("leaves the scope");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(allAt(before));
}

TEST_F(Primitive, BlockingGraphNamesTheBlockerWithoutAnRrt) {
  const int goal = index("goal_box"), front = index("front");
  const Pose& X_goal = scene_->goals.front().X_WO;
  const int rrt_before = ws_->stats.rrt_calls;
  const std::vector<Access> ways = prim_->accessOptions(goal, &X_goal);
  EXPECT_EQ(ws_->stats.rrt_calls, rrt_before);  // geometry only
  ASSERT_FALSE(ways.empty());
  // The arm reaching into the cubicle passes `front`, whatever the way;
  // `far` is never in it.
  for (const Access& a : ways) {
    EXPECT_EQ(a.blockers, std::vector<int>{front});
    EXPECT_EQ(a.approach.back(), a.q);
    EXPECT_GT(a.q_goal.size(), 0);
  }
  // `front` itself is free, and once it stands elsewhere it is out of the way.
  const std::vector<Access> front_ways = prim_->accessOptions(front, nullptr);
  ASSERT_FALSE(front_ways.empty());
  EXPECT_TRUE(front_ways.front().blockers.empty());
  WorldState s = ws_->state();
  s.X_WO[front].translation() += Eigen::Vector3d(-1.6, -0.9, 0.0);
  ++s.moves[front];
  ws_->setState(s);
  for (const Access& a : ways) EXPECT_FALSE(prim_->accessBlockedBy(a, goal, front, &X_goal));
}

TEST_F(Primitive, RemovedObjectNeverLandsInALaterSweptVolume) {
  // The corridors (approach, grasp, goal side) of the object still to come
  // go into C_V; the removed object's placements all stay off them, and
  // some candidates would not have.
  const int goal = index("goal_box"), front = index("front");
  const Pose& X_goal = scene_->goals.front().X_WO;
  for (const Access& a : prim_->accessOptions(goal, &X_goal)) prim_->addAccessVolumes(goal, a);
  ASSERT_GT(ws_->cv.size(), 0u);
  const double pad = context_->options.padding;
  int excluded = 0;
  for (const auto& c : artifacts_->objects[front].placements)
    excluded += ws_->cv.intersects(ws_->query_mesh[front], c.X_WO, pad) ? 1 : 0;
  EXPECT_GT(excluded, 0);
  const auto grasp = prim_->planGrasp(front, {goal});
  ASSERT_TRUE(grasp.has_value());
  PlacementRequest request;
  request.obstacles = {goal};
  request.with_retreat = true;
  const std::vector<PlacementGoal> placements =
      prim_->findPlacements(front, grasp->grasp, grasp->q, request);
  ASSERT_FALSE(placements.empty());
  for (const PlacementGoal& p : placements)
    EXPECT_FALSE(ws_->cv.intersects(ws_->query_mesh[front], p.X_WO, pad));
}

TEST_F(Primitive, LazyPlannerMovesTheBlockerThenTheGoalValidly) {
  const int goal = index("goal_box");
  std::vector<PlanStep> steps;
  ASSERT_TRUE(planByRemovals(*ws_, goal, scene_->goals.front().X_WO, steps));
  std::vector<std::string> moved;
  for (const PlanStep& s : steps)
    if (s.op == PlanStep::Op::Manipulate) moved.push_back(s.object);
  EXPECT_EQ(moved, (std::vector<std::string>{"front", "goal_box"}));
  Plan plan;
  plan.scene = scene_->name;
  plan.joints = scene_->robot_model.planningJointNames();
  plan.status = "solved";
  plan.steps = steps;
  const ValidationResult v = validatePlan(*scene_, plan);
  for (const auto& violation : v.violations) ADD_FAILURE() << describe(violation, plan);
  EXPECT_TRUE(v.valid);
}

TEST_F(Primitive, TransitToAContactNeedsTheContactAllowed) {
  const int front = index("front");
  const auto grasp = prim_->planGrasp(front, {});
  ASSERT_TRUE(grasp.has_value());
  // At the grasp the gripper touches `front`: not a valid end of a transit
  // among the movables ...
  EXPECT_FALSE(prim_->navValid(grasp->q, {front}));
  EXPECT_FALSE(prim_->planTransit(scene_->robot.start, grasp->q, {front}).has_value());
  // ... unless that contact is allowed (as on a grasp approach).
  {
    AllowedCollisions::Scope touch(ws_->acm);
    touch.setLinks(context_->gripper, {BodyRef::Kind::Movable, front}, 0.0f);
    EXPECT_TRUE(prim_->navValid(grasp->q, {front}));
    const auto path = prim_->planTransit(scene_->robot.start, grasp->q, {front});
    ASSERT_TRUE(path.has_value());
    EXPECT_EQ(path->front(), scene_->robot.start);
    EXPECT_EQ(path->back(), grasp->q);
  }
  // The scope ended: the scene's entries again.
  EXPECT_FALSE(prim_->navValid(grasp->q, {front}));
}

TEST_F(Primitive, WorldStateMovesTheObjectsAndTheStart) {
  const int goal = index("goal_box"), front = index("front");
  const auto grasp = prim_->planGrasp(front, {});
  ASSERT_TRUE(grasp.has_value());
  PlacementRequest free;
  const auto placements = prim_->findPlacements(front, grasp->grasp, grasp->q, free);
  ASSERT_FALSE(placements.empty());
  // `front` put down away from the cubicle (x 0.6 to 1 m), the robot at
  // that release.
  const PlacementGoal& away = *std::min_element(
      placements.begin(), placements.end(), [](const PlacementGoal& a, const PlacementGoal& b) {
        return a.X_WO.translation().x() < b.X_WO.translation().x();
      });
  ASSERT_LT(away.X_WO.translation().x(), 0.45);
  WorldState s = ws_->state();
  s.X_WO[front] = away.X_WO;
  ++s.moves[front];
  s.q = away.q;
  s.released = front;
  s.released_grasp = grasp->grasp;
  ws_->setState(s);
  EXPECT_FALSE(ws_->state().unmoved(front));
  // Now goal_box is grasped around every movable, starting with the
  // straight retreat from `front`.
  const auto g = prim_->planGrasp(goal, {front});
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->path.front(), away.q);
  ASSERT_GT(g->retreat_to, 0);
  // The retreat touches `front` (as it may); after it, nothing is in the way.
  const std::vector<Config> after(g->path.begin() + g->retreat_to, g->path.end());
  EXPECT_TRUE(prim_->identifyBlockers(after, -1, Pose::Identity(), {goal}).empty());
}

TEST_F(Primitive, StateOfAnotherSceneIsRefused) {
  WorldState s = ws_->state();
  s.X_WO.pop_back();
  EXPECT_THROW(ws_->setState(s), std::invalid_argument);
}

}  // namespace
}  // namespace rsc
