// rsc-validate's replay (DESIGN.md "Validity"): every plan the planner makes
// passes, and plans broken by hand in one way each fail with their own rule
// and message. Broken waypoints are placed with an independent search: the
// collision world classifies states along a straight joint-space detour, so
// that the first invalid state of the detour is of exactly the wanted kind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "rsc/cache/artifacts.h"
#include "rsc/common/error.h"
#include "rsc/model/scene.h"
#include "rsc/motion/ik.h"
#include "rsc/plan/plan.h"
#include "rsc/planner/rsc.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/proximity/collision.h"
#include "rsc/validate/validator.h"
#include "test_support.h"

namespace rsc {
namespace {

using Config = Eigen::VectorXd;

std::string fmt(const Config& q) {
  std::ostringstream os;
  os.precision(17);
  os << "[";
  for (int i = 0; i < q.size(); ++i) os << (i ? ", " : "") << q[i];
  return os.str() + "]";
}

// What is wrong with a robot state, as bits.
enum Fault : unsigned {
  kFree = 0,
  kLimit = 1,        // outside the joint limits
  kStatic = 2,       // a link touches a static obstacle
  kMovable = 4,      // a link touches a movable object that is not being grasped or released
  kSelf = 8,         // two non-adjacent links touch
  kTouchObject = 16  // a link touches the object grasped or released next to this step
};

// Classifies states of one Navigate step: movables at their poses for that
// step, padding 0 (the validator's exact check).
class StateClassifier {
 public:
  StateClassifier(const Scene& scene, const std::vector<Pose>& X_WO, std::vector<int> touch)
      : scene_(scene), world_(scene, 0.0), touch_(std::move(touch)) {
    for (size_t m = 0; m < X_WO.size(); ++m) world_.setObjectPose(static_cast<int>(m), X_WO[m]);
    for (int m = 0; m < static_cast<int>(scene.movables.size()); ++m)
      if (std::find(touch_.begin(), touch_.end(), m) == touch_.end()) others_.push_back(m);
  }

  unsigned faults(const Config& q, std::string* what = nullptr) const {
    if (!scene_.robot_model.withinLimits(q, 0.0)) return kLimit;
    unsigned f = kFree;
    CollisionReport report;
    auto check = [&](bool statics, bool self, const std::vector<int>& movables, unsigned bit) {
      RobotQuery rq;
      rq.statics = statics;
      rq.self = self;
      rq.movables = movables;
      rq.all_contacts = true;
      if (world_.robotInCollision(q, rq, &report)) {
        f |= bit;
        if (what) *what += world_.describe(report) + "; ";
      }
    };
    check(true, false, {}, kStatic);
    check(false, false, others_, kMovable);
    check(false, true, {}, kSelf);
    if (!touch_.empty()) check(false, false, touch_, kTouchObject);
    return f;
  }

  const CollisionWorld& world() const { return world_; }

 private:
  const Scene& scene_;
  CollisionWorld world_;
  std::vector<int> touch_;
  std::vector<int> others_;
};

// A waypoint to insert after path[waypoint] of step `step` (the path then
// returns to path[waypoint]): the straight segment to it is free up to a
// state of exactly the wanted fault, and stays that fault until q_bad.
struct Detour {
  int step = -1;
  int waypoint = -1;
  Config q_bad;
  std::string what;  // the collision report at q_bad
};

// Object poses at the start of every step of a (valid) plan.
std::vector<std::vector<Pose>> posesPerStep(const Scene& scene, const Plan& plan) {
  std::vector<Pose> X;
  for (const auto& m : scene.movables) X.push_back(m.X_WO);
  std::vector<std::vector<Pose>> out;
  for (const auto& st : plan.steps) {
    out.push_back(X);
    if (st.op == PlanStep::Op::Manipulate) X[scene.movableIndex(st.object)] = st.final_pose;
  }
  return out;
}

// Objects grasped or released next to Navigate step i.
std::vector<int> touchObjects(const Scene& scene, const Plan& plan, size_t i) {
  std::vector<int> t;
  for (size_t j : {i - 1, i + 1})
    if (j < plan.steps.size() && plan.steps[j].op == PlanStep::Op::Manipulate)
      t.push_back(scene.movableIndex(plan.steps[j].object));
  return t;
}

// Marches from q0 along dir (max-norm 1) for at most t_max; returns the
// detour end when the first faulty state has exactly the fault `wanted`.
std::optional<Config> marchTo(const StateClassifier& c, const Config& q0, const Config& dir,
                              double t_max, unsigned wanted) {
  constexpr double kStep = 1e-3;  // half the validator's resolution
  double t_free = 0.0;
  unsigned f = kFree;
  double t = kStep;
  for (; t <= t_max; t += kStep) {
    f = c.faults(q0 + t * dir);
    if (f != kFree) break;
    t_free = t;
  }
  if (f != wanted) return std::nullopt;
  // Refine the boundary, then go 1 mrad (or mm) past it; every state up to
  // there must still have only the wanted fault.
  double lo = t_free, hi = t;
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    (c.faults(q0 + mid * dir) == kFree ? lo : hi) = mid;
  }
  const double t_bad = hi + 1e-3;
  for (double u = hi; u <= t_bad + 1e-12; u += 2.5e-4)
    if (c.faults(q0 + u * dir) != wanted) return std::nullopt;
  // The free part once more, finer than the validator.
  for (double u = 0; u < lo; u += 5e-4)
    if (c.faults(q0 + u * dir) != kFree) return std::nullopt;
  return Config(q0 + t_bad * dir);
}

// Searches the Navigate steps of `plan` for a detour whose first bad state
// has exactly the fault `wanted`, trying the given directions from every
// waypoint; `targets(q)` may add directions towards chosen configurations.
std::optional<Detour> findDetour(const Scene& scene, const Plan& plan, unsigned wanted,
                                 const std::function<std::vector<Config>(const Config&)>& targets) {
  const auto poses = posesPerStep(scene, plan);
  const RobotModel& robot = scene.robot_model;
  const int n = robot.dof();
  const Config lo = robot.lowerLimits(), hi = robot.upperLimits();
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    const PlanStep& st = plan.steps[i];
    if (st.op != PlanStep::Op::Navigate) continue;
    const StateClassifier c(scene, poses[i], touchObjects(scene, plan, i));
    for (size_t w = 0; w < st.path.size(); ++w) {
      const Config& q0 = st.path[w];
      std::vector<std::pair<Config, double>> dirs;  // direction (max-norm 1) and length
      for (const Config& target : targets(q0)) {
        const double len = (target - q0).cwiseAbs().maxCoeff();
        if (len > 1e-6) dirs.emplace_back((target - q0) / len, len);
      }
      for (int j = 0; j < n; ++j) {
        for (double sgn : {-1.0, 1.0}) {
          Config d = Config::Zero(n);
          d[j] = sgn;
          // Up to 5 mrad beyond the limit.
          const double len = (sgn > 0 ? hi[j] - q0[j] : q0[j] - lo[j]) + 5e-3;
          dirs.emplace_back(d, std::min(len, 2 * M_PI));
        }
      }
      for (int k = 0; k < 12; ++k) {
        Config d(n);
        for (int j = 0; j < n; ++j) d[j] = g(rng);
        dirs.emplace_back(d / d.cwiseAbs().maxCoeff(), 2 * M_PI);
      }
      for (const auto& [d, len] : dirs) {
        if (auto q = marchTo(c, q0, d, len, wanted)) {
          Detour det{static_cast<int>(i), static_cast<int>(w), *q, {}};
          c.faults(*q, &det.what);
          return det;
        }
      }
    }
  }
  return std::nullopt;
}

Plan withDetour(const Plan& plan, const Detour& d) {
  Plan broken = plan;
  auto& path = broken.steps[d.step].path;
  const Config back = path[d.waypoint];
  path.insert(path.begin() + d.waypoint + 1, {d.q_bad, back});
  // The straight parts' indices follow the waypoints they name.
  PlanStep& st = broken.steps[d.step];
  if (st.approach_from > d.waypoint) st.approach_from += 2;
  if (st.retreat_to > d.waypoint) st.retreat_to += 2;
  return broken;
}

// The first violation, or a failure when the plan is valid.
::testing::AssertionResult firstViolation(const Scene& scene, const Plan& plan, Violation& out) {
  const ValidationResult r = validatePlan(scene, plan);
  if (r.valid || r.violations.empty())
    return ::testing::AssertionFailure() << "the broken plan validates";
  out = r.violations.front();
  return ::testing::AssertionSuccess();
}

// --- the planar cubicle (paper Fig. 7), planned by RSC --------------------

class PlannedCubicle : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(loadScene(test::scenesDir() / "planar_cubicle"));
    PreprocessParams params;
    params.placements_per_object = 150;
    artifacts_ = new SceneArtifacts(preprocessScene(*scene_, params));
    plans_ = new std::vector<Plan>();
    for (std::uint64_t seed : {1, 2, 3}) {
      PlannerOptions opt;
      opt.seed = seed;
      opt.max_rounds = 200;  // bounded by effort; the time limit is a safety net
      opt.time_limit = 3600;
      const PlanResult r = planRsc(*scene_, *artifacts_, opt);
      if (r.status == PlanStatus::Solved)
        plans_->push_back(r.plan);
      else
        ADD_FAILURE() << "planar_cubicle seed " << seed << " not solved: " << r.message;
    }
  }
  static void TearDownTestSuite() {
    delete plans_;
    delete artifacts_;
    delete scene_;
  }
  void SetUp() override {
    if (plans_->empty()) GTEST_SKIP() << "no plan to break";
  }
  static const Plan& plan() { return plans_->front(); }

  static Scene* scene_;
  static SceneArtifacts* artifacts_;
  static std::vector<Plan>* plans_;
};
Scene* PlannedCubicle::scene_ = nullptr;
SceneArtifacts* PlannedCubicle::artifacts_ = nullptr;
std::vector<Plan>* PlannedCubicle::plans_ = nullptr;

TEST_F(PlannedCubicle, EveryPlanRscProducesIsValid) {
  ASSERT_EQ(plans_->size(), 3u);
  for (const Plan& p : *plans_) {
    const ValidationResult r = validatePlan(*scene_, p);
    for (const auto& v : r.violations)
      ADD_FAILURE() << "seed " << p.stats.seed << ": " << describe(v, p);
    EXPECT_TRUE(r.valid) << "seed " << p.stats.seed;
    EXPECT_GT(r.states_checked, 1000);
    // The same after a round trip through the plan file.
    const Plan back = planFromJson(planToJson(p), "roundtrip.json");
    EXPECT_TRUE(validatePlan(*scene_, back).valid) << "seed " << p.stats.seed;
  }
}

TEST_F(PlannedCubicle, WaypointInCollisionWithAStaticObstacle) {
  const auto d =
      findDetour(*scene_, plan(), kStatic, [](const Config&) { return std::vector<Config>{}; });
  ASSERT_TRUE(d) << "no detour into a static obstacle found";
  Violation v;
  ASSERT_TRUE(firstViolation(*scene_, withDetour(plan(), *d), v)) << "detour to " << fmt(d->q_bad);
  EXPECT_EQ(v.rule, "collision");
  EXPECT_EQ(v.step, d->step);
  EXPECT_EQ(v.segment, d->waypoint);
  EXPECT_TRUE(contains(v.message, "vs static '")) << v.message << "\nexpected: " << d->what;
  EXPECT_FALSE(contains(v.message, "movable")) << v.message;
  const std::string text = describe(v, withDetour(plan(), *d));
  EXPECT_TRUE(contains(text, "step " + std::to_string(d->step) + " (navigate), segment " +
                                 std::to_string(d->waypoint)))
      << text;
}

TEST_F(PlannedCubicle, WaypointInCollisionWithAMovableObject) {
  const auto d =
      findDetour(*scene_, plan(), kMovable, [](const Config&) { return std::vector<Config>{}; });
  ASSERT_TRUE(d) << "no detour into a movable object found";
  Violation v;
  ASSERT_TRUE(firstViolation(*scene_, withDetour(plan(), *d), v)) << "detour to " << fmt(d->q_bad);
  EXPECT_EQ(v.rule, "collision");
  EXPECT_EQ(v.step, d->step);
  EXPECT_EQ(v.segment, d->waypoint);
  EXPECT_TRUE(contains(v.message, "vs movable '")) << v.message << "\nexpected: " << d->what;
  EXPECT_FALSE(contains(v.message, "static")) << v.message;
}

TEST_F(PlannedCubicle, WaypointInSelfCollision) {
  // Fold the arm onto itself: link2 back along link1 (j2 near its +-2.8
  // limit) and link3 back across them, keeping j1.
  auto folds = [](const Config& q0) {
    std::vector<Config> t;
    for (double j2 : {2.75, -2.75, 2.6, -2.6})
      for (double j3 : {2.7, -2.7, 2.2, -2.2, 1.6, -1.6}) {
        Config q = q0;
        q[1] = j2;
        q[2] = j3;
        t.push_back(q);
      }
    return t;
  };
  const auto d = findDetour(*scene_, plan(), kSelf, folds);
  ASSERT_TRUE(d) << "no detour into a self-collision found";
  Violation v;
  ASSERT_TRUE(firstViolation(*scene_, withDetour(plan(), *d), v)) << "detour to " << fmt(d->q_bad);
  EXPECT_EQ(v.rule, "self-collision");
  EXPECT_EQ(v.step, d->step);
  EXPECT_EQ(v.segment, d->waypoint);
  EXPECT_TRUE(contains(v.message, "link '") && contains(v.message, "vs link '"))
      << v.message << "\nexpected: " << d->what;
}

TEST_F(PlannedCubicle, WaypointBeyondAJointLimit) {
  const auto d =
      findDetour(*scene_, plan(), kLimit, [](const Config&) { return std::vector<Config>{}; });
  ASSERT_TRUE(d) << "no detour past a joint limit found";
  Violation v;
  ASSERT_TRUE(firstViolation(*scene_, withDetour(plan(), *d), v)) << "detour to " << fmt(d->q_bad);
  EXPECT_EQ(v.rule, "joint-limit");
  EXPECT_EQ(v.step, d->step);
  EXPECT_EQ(v.segment, d->waypoint);
  // The joint that is out of range is named with its limits.
  const auto names = scene_->robot_model.planningJointNames();
  const Config lo = scene_->robot_model.lowerLimits(), hi = scene_->robot_model.upperLimits();
  int joint = -1;
  for (int j = 0; j < d->q_bad.size(); ++j)
    if (d->q_bad[j] < lo[j] || d->q_bad[j] > hi[j]) joint = j;
  ASSERT_GE(joint, 0);
  EXPECT_TRUE(contains(v.message, "joint '" + names[joint] + "'")) << v.message;
  EXPECT_TRUE(contains(v.message, "outside its limits")) << v.message;
}

TEST_F(PlannedCubicle, GraspIndexOfAnotherDeclaredGrasp) {
  Plan broken = plan();
  size_t m = 0;
  while (broken.steps[m].op != PlanStep::Op::Manipulate) ++m;
  PlanStep& st = broken.steps[m];
  const int declared =
      static_cast<int>(scene_->movables[scene_->movableIndex(st.object)].grasps.size());
  st.grasp = (st.grasp + 2) % declared;  // the opposite side of the box
  // The navigate step before it declares a straight approach to the grasp it
  // really reaches; without that claim the grasp itself is what fails.
  broken.steps[m - 1].approach_from = -1;
  Violation v;
  ASSERT_TRUE(firstViolation(*scene_, broken, v));
  EXPECT_EQ(v.rule, "grasp");
  EXPECT_EQ(v.step, static_cast<int>(m));
  EXPECT_TRUE(contains(v.message,
                       "away from grasp " + std::to_string(st.grasp) + " of '" + st.object + "'"))
      << v.message;
}

TEST_F(PlannedCubicle, GraspIndexThatIsNotDeclared) {
  Plan broken = plan();
  size_t m = 0;
  while (broken.steps[m].op != PlanStep::Op::Manipulate) ++m;
  broken.steps[m].grasp = 7;
  Violation v;
  ASSERT_TRUE(firstViolation(*scene_, broken, v));
  EXPECT_EQ(v.rule, "grasp");
  EXPECT_EQ(v.step, static_cast<int>(m));
  EXPECT_TRUE(contains(v.message, "grasp 7 of '" + broken.steps[m].object + "' does not exist"))
      << v.message;
}

TEST_F(PlannedCubicle, GapBetweenSteps) {
  // A step dropped from the middle: the next one starts elsewhere.
  ASSERT_GE(plan().steps.size(), 4u);
  Plan broken = plan();
  broken.steps.erase(broken.steps.begin() + 2);
  Violation v;
  ASSERT_TRUE(firstViolation(*scene_, broken, v));
  EXPECT_EQ(v.rule, "gap");
  EXPECT_EQ(v.step, 2);
  EXPECT_TRUE(contains(v.message, "the end of the previous step")) << v.message;

  // The first waypoint moved by 1 cm.
  Plan nudged = plan();
  nudged.steps[3].path.front()[0] += 0.01;
  ASSERT_TRUE(firstViolation(*scene_, nudged, v));
  EXPECT_EQ(v.rule, "gap");
  EXPECT_EQ(v.step, 3);
  EXPECT_TRUE(contains(describe(v, nudged), "step 3 (")) << describe(v, nudged);

  // The plan no longer starts at the robot's start configuration.
  Plan headless = plan();
  headless.steps.erase(headless.steps.begin());
  ASSERT_TRUE(firstViolation(*scene_, headless, v));
  EXPECT_EQ(v.rule, "gap");
  EXPECT_EQ(v.step, 0);
  EXPECT_TRUE(contains(v.message, "the robot's start configuration")) << v.message;
}

TEST_F(PlannedCubicle, GoalNotReached) {
  // Without its last Navigate and Manipulate steps the plan is valid up to
  // its end, but the goal object is still in the cubicle.
  Plan broken = plan();
  ASSERT_EQ(broken.steps.back().object, scene_->goals.front().object);
  broken.steps.resize(broken.steps.size() - 2);
  Violation v;
  ASSERT_TRUE(firstViolation(*scene_, broken, v));
  EXPECT_EQ(v.rule, "goal");
  EXPECT_EQ(v.step, -1);
  EXPECT_TRUE(contains(describe(v, broken),
                       "plan: goal: the goal object '" + scene_->goals.front().object + "' ends"))
      << describe(v, broken);
}

TEST_F(PlannedCubicle, FinalPoseThatTheGraspDoesNotCarryTo) {
  Plan broken = plan();
  size_t m = 0;
  while (broken.steps[m].op != PlanStep::Op::Manipulate) ++m;
  broken.steps[m].final_pose.translation().x() += 0.02;
  Violation v;
  ASSERT_TRUE(firstViolation(*scene_, broken, v));
  EXPECT_EQ(v.rule, "final-pose");
  EXPECT_EQ(v.step, static_cast<int>(m));
  EXPECT_TRUE(contains(v.message, "final_pose of '" + broken.steps[m].object + "'")) << v.message;
}

// The end effector `ahead` metres further along the approach axis than the
// grasp pose X_WG (IK from q).
Config pastTheGrasp(const Scene& scene, const Pose& X_WG, const Config& q, double ahead) {
  Pose X = X_WG;
  X.translation() += ahead * (X_WG.linear() * scene.robot.approach_axis);
  const DlsIkSolver ik(scene.robot_model);
  const auto r = ik.descend(X, q);
  EXPECT_TRUE(r) << "no IK " << ahead << " m past the grasp";
  return r ? *r : q;
}

// The scene with the face of the first grasped box that the gripper
// approaches pushed `grow` metres towards the gripper (the grasp leaves 1 cm
// between tool and face): the plan's straight approach then ends inside it.
Scene withGrownFace(const Scene& scene, const Plan& p, double grow) {
  Scene s = scene;
  const PlanStep& m = p.steps[1];
  const int o = s.movableIndex(m.object);
  const Pose& X_OG = s.movables[o].grasps[m.grasp];
  const Eigen::Vector3d dir_O = X_OG.linear() * s.robot.approach_axis;  // into the box
  for (auto& v : s.movables[o].mesh.vertices)
    if (v.dot(dir_O) < 0.0) v -= grow * dir_O;
  return s;
}

TEST_F(PlannedCubicle, GripperThreeMillimetresIntoTheObjectOnTheApproachIsRejected) {
  const Plan& p = plan();
  ASSERT_EQ(p.steps[0].op, PlanStep::Op::Navigate);
  ASSERT_GE(p.steps[0].approach_from, 0) << "the first navigate ends with its straight approach";
  const std::string object = p.steps[1].object;
  Violation v;
  ASSERT_TRUE(firstViolation(withGrownFace(*scene_, p, 0.013), p, v));
  EXPECT_EQ(v.rule, "collision");
  EXPECT_EQ(v.step, 0);
  EXPECT_GE(v.segment, p.steps[0].approach_from);
  // The first state past 2 mm fails; the depth is named.
  const std::string key = "link 'link3' vs movable '" + object + "' (overlap ";
  const auto at = v.message.find(key);
  ASSERT_NE(at, std::string::npos) << v.message;
  const double depth_mm = std::stod(v.message.substr(at + key.size()));
  EXPECT_GT(depth_mm, 2.0) << v.message;
  EXPECT_LE(depth_mm, 3.05) << v.message;
  EXPECT_TRUE(contains(v.message, "by at most 2.0 mm")) << v.message;
  // 1.5 mm on the approach is a touch the rule allows.
  const ValidationResult ok = validatePlan(withGrownFace(*scene_, p, 0.0115), p);
  EXPECT_TRUE(ok.valid || ok.violations.front().step > 0) << describe(ok.violations.front(), p);
}

TEST_F(PlannedCubicle, LinkThroughTheBoxJustReleasedIsRejected) {
  // After the first release, the arm pushes 4 cm on into the box it let go
  // of (3 cm inside: the grasp leaves 1 cm), then retreats as planned.
  Plan broken = plan();
  std::size_t n = 2;
  while (n < broken.steps.size() && broken.steps[n].op != PlanStep::Op::Navigate) ++n;
  ASSERT_LT(n, broken.steps.size()) << "a navigate step after a release";
  PlanStep& nav = broken.steps[n];
  ASSERT_GE(nav.retreat_to, 0);
  const PlanStep& released = broken.steps[n - 1];
  const int o = scene_->movableIndex(released.object);
  const Pose X_WG = released.final_pose * scene_->movables[o].grasps[released.grasp];
  const Config q_release = nav.path.front();
  const Config q_in = pastTheGrasp(*scene_, X_WG, q_release, 0.04);
  nav.path.insert(nav.path.begin() + 1, {q_in, q_release});
  nav.retreat_to += 2;
  if (nav.approach_from >= 0) nav.approach_from += 2;
  Violation v;
  ASSERT_TRUE(firstViolation(*scene_, broken, v));
  EXPECT_EQ(v.rule, "collision");
  EXPECT_EQ(v.step, static_cast<int>(n));
  EXPECT_EQ(v.segment, 0);
  EXPECT_TRUE(contains(v.message, "link 'link3' vs movable '" + released.object + "' (overlap "))
      << v.message;
  EXPECT_TRUE(contains(v.message, "mm)")) << v.message;
}

TEST_F(PlannedCubicle, DeclaredApproachThatIsNotStraightIsRejected) {
  // A detour sideways inside the part the plan declares straight.
  Plan broken = plan();
  PlanStep& nav = broken.steps[0];
  ASSERT_GE(nav.approach_from, 0);
  const int k = static_cast<int>(nav.path.size()) - 1;
  Config side = nav.path[k - 1];
  side[0] += 0.02;
  nav.path.insert(nav.path.begin() + k, side);
  Violation v;
  ASSERT_TRUE(firstViolation(*scene_, broken, v));
  EXPECT_EQ(v.rule, "approach");
  EXPECT_EQ(v.step, 0);
  EXPECT_TRUE(contains(v.message, "is not straight")) << v.message;
}

TEST_F(PlannedCubicle, EveryBrokenPlanGetsItsOwnRule) {
  // The header of the plan too: status, joints, emptiness, unknown objects.
  Violation v;
  Plan failed = plan();
  failed.status = "failed";
  ASSERT_TRUE(firstViolation(*scene_, failed, v));
  EXPECT_EQ(v.rule, "status");
  Plan joints = plan();
  std::swap(joints.joints[0], joints.joints[1]);
  ASSERT_TRUE(firstViolation(*scene_, joints, v));
  EXPECT_EQ(v.rule, "joints");
  // No steps where the goal is not met at the start (issue 23: valid when it is).
  Plan empty = plan();
  empty.steps.clear();
  ASSERT_TRUE(firstViolation(*scene_, empty, v));
  EXPECT_EQ(v.rule, "goal");
  EXPECT_TRUE(contains(v.message, "the plan has no steps")) << v.message;
  Plan unknown = plan();
  for (auto& st : unknown.steps)
    if (st.op == PlanStep::Op::Manipulate) {
      st.object = "no_such_box";
      break;
    }
  ASSERT_TRUE(firstViolation(*scene_, unknown, v));
  EXPECT_EQ(v.rule, "object");
  EXPECT_TRUE(contains(v.message, "no_such_box")) << v.message;
}

// --- the gantry: hand-written plans that lift and tilt ---------------------

class Gantry : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = loadScene(test::dataDir() / "validator" / "gantry");
    box_ = scene_.movableIndex("box");
    ASSERT_GE(box_, 0);
  }

  Config q(double x, double y, double z, double yaw, double roll) const {
    Config c(5);
    c << x, y, z, yaw, roll;
    return c;
  }

  // Where grasp `g` carries the box when the robot is at q.
  Pose carried(const Config& c, int g = 0) const {
    return scene_.robot_model.endEffectorPose(c) * scene_.movables[box_].grasps[g].inverse();
  }

  // Grasp 0 from above at the start pose, carried to the goal (yaw 0.5) and
  // set down there; `last` replaces the final waypoint (and final_pose
  // follows it, so that only the placement is wrong).
  Plan plan(std::optional<Config> last = std::nullopt) const {
    Plan p;
    p.scene = scene_.name;
    p.joints = scene_.robot_model.planningJointNames();
    const double z_grasp = 0.051 + 0.08;
    PlanStep nav;
    nav.path = {scene_.robot.start, q(0.5, 0, 0.3, 0, 0), q(0.5, 0, z_grasp, 0, 0)};
    PlanStep man;
    man.op = PlanStep::Op::Manipulate;
    man.object = "box";
    man.grasp = 0;
    man.path = {q(0.5, 0, z_grasp, 0, 0), q(0.5, 0, 0.3, 0, 0), q(-0.3, 0.5, 0.3, 0.5, 0),
                last.value_or(q(-0.3, 0.5, z_grasp, 0.5, 0))};
    if (last)
      man.path.insert(man.path.end() - 1, Config(q((*last)[0], (*last)[1], 0.3, (*last)[3], 0)));
    man.final_pose = carried(man.path.back());
    p.steps = {nav, man};
    p.objects_moved = {"box"};
    return p;
  }

  // Grasp 0 at the start pose, set down at (0.1, 0.4) turned by 0.2 rad; up,
  // a quarter turn and down again to grasp 1 there; carried on to the goal.
  Plan planMovedTwice() const {
    Plan p;
    p.scene = scene_.name;
    p.joints = scene_.robot_model.planningJointNames();
    const double turn = 1.570796;
    PlanStep nav;
    nav.path = {scene_.robot.start, q(0.5, 0, 0.3, 0, 0), q(0.5, 0, kZGrasp, 0, 0)};
    PlanStep first;
    first.op = PlanStep::Op::Manipulate;
    first.object = "box";
    first.grasp = 0;
    first.path = {q(0.5, 0, kZGrasp, 0, 0), q(0.5, 0, 0.3, 0, 0), q(0.1, 0.4, 0.3, 0.2, 0),
                  q(0.1, 0.4, kZGrasp, 0.2, 0)};
    first.final_pose = carried(first.path.back());
    PlanStep regrasp;
    regrasp.path = {q(0.1, 0.4, kZGrasp, 0.2, 0), q(0.1, 0.4, 0.3, 0.2, 0),
                    q(0.1, 0.4, 0.3, 0.2 + turn, 0), q(0.1, 0.4, kZGrasp, 0.2 + turn, 0)};
    PlanStep second;
    second.op = PlanStep::Op::Manipulate;
    second.object = "box";
    second.grasp = 1;
    second.path = {q(0.1, 0.4, kZGrasp, 0.2 + turn, 0), q(0.1, 0.4, 0.3, 0.2 + turn, 0),
                   q(-0.3, 0.5, 0.3, 0.5 + turn, 0), q(-0.3, 0.5, kZGrasp, 0.5 + turn, 0)};
    second.final_pose = carried(second.path.back(), 1);
    p.steps = {nav, first, regrasp, second};
    p.objects_moved = {"box"};
    return p;
  }

  // Tool height at a grasp of a box resting on the table.
  static constexpr double kZGrasp = 0.051 + 0.08;

  Scene scene_;
  int box_ = -1;
};

TEST_F(Gantry, HandWrittenPlanIsValid) {
  const Plan p = plan();
  const ValidationResult r = validatePlan(scene_, p);
  for (const auto& v : r.violations) ADD_FAILURE() << describe(v, p);
  EXPECT_TRUE(r.valid);
  // It does reach the goal pose.
  EXPECT_LT(
      (p.steps.back().final_pose.translation() - scene_.goals.front().X_WO.translation()).norm(),
      1e-9);
}

TEST_F(Gantry, FloatingPlacement) {
  const Plan p = plan(q(-0.3, 0.5, 0.051 + 0.08 + 0.04, 0.5, 0));  // set down 4 cm too high
  Violation v;
  ASSERT_TRUE(firstViolation(scene_, p, v));
  EXPECT_EQ(v.rule, "placement");
  EXPECT_EQ(v.step, 1);
  EXPECT_TRUE(contains(v.message, "'box' does not rest on a static upward surface")) << v.message;
  EXPECT_TRUE(contains(v.message, "floats 0.04")) << v.message;
}

TEST_F(Gantry, PlacementWithNothingUnderTheCentreOfGravity) {
  const Plan p = plan(q(-1.5, 0.5, 0.051 + 0.08, 0.5, 0));  // beyond the table's edge at x = -1
  Violation v;
  ASSERT_TRUE(firstViolation(scene_, p, v));
  EXPECT_EQ(v.rule, "placement");
  EXPECT_TRUE(contains(v.message, "no static upward surface lies under its centre of gravity"))
      << v.message;
}

TEST_F(Gantry, TiltedPlacement) {
  // Rolled by 0.3 rad, held high enough that the box clears the table.
  const Plan p = plan(q(-0.3, 0.5, 0.25, 0.5, 0.3));
  Violation v;
  ASSERT_TRUE(firstViolation(scene_, p, v));
  EXPECT_EQ(v.rule, "placement");
  EXPECT_EQ(v.step, 1);
  EXPECT_TRUE(contains(v.message, "'box' is placed tilted by 17.1")) << v.message;
}

TEST_F(Gantry, GraspPoseThatMatchesNoDeclaredGrasp) {
  // The gripper closes 1 cm beside grasp 0 (and rotated 0.2 rad): the box
  // would be carried from a pose the scene does not declare.
  Plan p = plan();
  const Config off = q(0.51, 0, 0.051 + 0.08, 0.2, 0);
  p.steps[0].path.back() = off;
  p.steps[1].path.front() = off;
  Violation v;
  ASSERT_TRUE(firstViolation(scene_, p, v));
  EXPECT_EQ(v.rule, "grasp");
  EXPECT_EQ(v.step, 1);
  EXPECT_EQ(v.segment, 0);
  EXPECT_TRUE(
      contains(v.message, "the end effector is 0.01 m and 0.2 rad away from grasp 0 of 'box'"))
      << v.message;
}

TEST_F(Gantry, HeldObjectDraggedThroughTheTable) {
  // Carried low: the box's bottom passes 1 cm below the table top.
  Plan p = plan();
  auto& path = p.steps[1].path;
  path.insert(path.begin() + 1, q(0.3, 0, 0.051 + 0.08 - 0.011, 0, 0));
  Violation v;
  ASSERT_TRUE(firstViolation(scene_, p, v));
  EXPECT_EQ(v.rule, "held-object-collision");
  EXPECT_EQ(v.step, 1);
  EXPECT_TRUE(contains(v.message, "static 'table'")) << v.message;
}

TEST_F(Gantry, RobotThroughAnotherMovable) {
  // The tool passes through the crate on its way to the box.
  Plan p = plan();
  auto& path = p.steps[0].path;
  path.insert(path.begin() + 1, q(0, -0.6, 0.06, 0, 0));
  path.insert(path.begin() + 2, q(0, 0, 0.3, 0, 0));
  Violation v;
  ASSERT_TRUE(firstViolation(scene_, p, v));
  EXPECT_EQ(v.rule, "collision");
  EXPECT_EQ(v.step, 0);
  EXPECT_EQ(v.segment, 0);
  EXPECT_TRUE(contains(v.message, "link 'tool' vs movable 'crate'")) << v.message;
}

TEST_F(Gantry, GoalNotReached) {
  // A valid placement, but 10 cm short of the goal.
  const Plan p = plan(q(-0.3, 0.4, 0.051 + 0.08, 0.5, 0));
  Violation v;
  ASSERT_TRUE(firstViolation(scene_, p, v));
  EXPECT_EQ(v.rule, "goal");
  EXPECT_TRUE(contains(v.message, "the goal object 'box' ends 0.1 m")) << v.message;
}

// The box moved twice (planMovedTwice): the second Manipulate starts where
// the first one left the box, with the other grasp.
TEST_F(Gantry, ObjectMovedTwiceIsValid) {
  const Plan p = planMovedTwice();
  const ValidationResult r = validatePlan(scene_, p);
  for (const auto& v : r.violations) ADD_FAILURE() << describe(v, p);
  EXPECT_TRUE(r.valid);
}

TEST_F(Gantry, SecondMoveThatGraspsTheObjectWhereItStartedIsRejected) {
  // The second Manipulate grasps the box at its initial pose, where it no
  // longer is (the first one put it elsewhere).
  Plan p = planMovedTwice();
  const Config at_start = q(0.5, 0, kZGrasp, 0, 0);
  p.steps[2].path = {p.steps[2].path.front(), q(0.1, 0.4, 0.3, 0.2, 0), q(0.5, 0, 0.3, 0, 0),
                     at_start};
  p.steps[3].path.front() = at_start;
  p.steps[3].path.insert(p.steps[3].path.begin() + 1, q(0.5, 0, 0.3, 0, 0));
  p.steps[3].grasp = 0;
  Violation v;
  ASSERT_TRUE(firstViolation(scene_, p, v));
  EXPECT_EQ(v.rule, "grasp");
  EXPECT_EQ(v.step, 3);
  EXPECT_TRUE(contains(v.message, "away from grasp 0 of 'box'")) << v.message;
}

// Two goals: a plan that brings the box to its goal but leaves the crate
// where it was is refused, naming the crate (and only the crate); with
// neither reached and every violation asked for, each goal object is named.
TEST_F(Gantry, EveryGoalIsChecked) {
  Scene two = scene_;
  GoalSpec crate;
  crate.object = "crate";
  crate.object_index = two.movableIndex("crate");
  crate.X_WO = poseFromXyzRpy(Eigen::Vector3d(0.0, -0.3, 0.051), Eigen::Vector3d::Zero());
  two.goals.push_back(crate);
  ASSERT_EQ(two.goalOf(crate.object_index), 1);

  const Plan p = plan();
  ValidationResult r = validatePlan(two, p);
  EXPECT_FALSE(r.valid);
  ASSERT_EQ(r.violations.size(), 1u);
  EXPECT_EQ(r.violations[0].rule, "goal");
  EXPECT_EQ(r.violations[0].step, -1);
  EXPECT_TRUE(
      contains(describe(r.violations[0], p), "plan: goal: the goal object 'crate' ends 0.3 m"))
      << describe(r.violations[0], p);

  ValidateOptions all;
  all.stop_at_first = false;
  const Plan short_of_both = plan(q(-0.3, 0.4, kZGrasp, 0.5, 0));
  r = validatePlan(two, short_of_both, all);
  ASSERT_EQ(r.violations.size(), 2u);
  EXPECT_TRUE(contains(r.violations[0].message, "the goal object 'box' ends 0.1 m"))
      << r.violations[0].message;
  EXPECT_TRUE(contains(r.violations[1].message, "the goal object 'crate' ends 0.3 m"))
      << r.violations[1].message;

  // The one-goal scene accepts the plan that leaves the crate alone.
  EXPECT_TRUE(validatePlan(scene_, p).valid);
}

// --- malformed plan files ---------------------------------------------------

class PlanFile : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::tempDir("validator_plans"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  static std::string validText() {
    return R"({"scene": "s", "joints": ["j1", "j2", "j3"], "status": "solved", "steps": [
      {"op": "navigate", "path": [[0, 0, 0], [0.1, 0, 0]]},
      {"op": "manipulate", "object": "box", "grasp": 1, "path": [[0.1, 0, 0], [0.2, 0, 0]],
       "final_pose": {"xyz": [1, 2, 3], "quat": [0, 0, 0, 1]}}],
      "objects_moved": ["box"], "stats": {"seed": 4, "t_total": 0.5}})";
  }

  // readPlan must throw InputError naming the file and `key`.
  void expectRejected(const std::string& text, const std::string& key, const std::string& reason) {
    const auto p = write("plan.json", text);
    try {
      readPlan(p);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), p.string());
      EXPECT_TRUE(contains(e.what(), key)) << e.what() << "\nexpected key: " << key;
      EXPECT_TRUE(contains(e.what(), reason)) << e.what() << "\nexpected reason: " << reason;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  }

  static std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  }

  std::filesystem::path dir_;
};

TEST_F(PlanFile, ValidFileReads) {
  const Plan p = readPlan(write("plan.json", validText()));
  ASSERT_EQ(p.steps.size(), 2u);
  EXPECT_EQ(p.steps[1].object, "box");
  EXPECT_EQ(p.steps[1].grasp, 1);
  EXPECT_EQ(p.steps[1].final_pose.translation(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(p.stats.seed, 4u);
}

TEST_F(PlanFile, MalformedFilesNameTheKey) {
  const std::string ok = validText();
  expectRejected(replaced(ok, R"("steps": [)", R"("stops": [)"), "steps", "missing key");
  expectRejected(replaced(ok, R"([0.1, 0, 0], [0.2, 0, 0])", R"([0.1, 0], [0.2, 0, 0])"),
                 "steps[1].path[0]", "expected 3 numbers, got 2");
  expectRejected(replaced(ok, R"("op": "navigate")", R"("op": "fly")"), "steps[0].op",
                 "unknown op 'fly'");
  expectRejected(replaced(ok, R"("grasp": 1)", R"("grasp": 1.5)"), "steps[1].grasp",
                 "expected a grasp index");
  expectRejected(replaced(ok, R"("quat": [0, 0, 0, 1])", R"("q": [0, 0, 0, 1])"),
                 "steps[1].final_pose.quat", "missing key");
  expectRejected(replaced(ok, R"("quat": [0, 0, 0, 1])", R"("quat": [0, 0, 0, 0])"),
                 "steps[1].final_pose.quat", "zero quaternion");
  expectRejected(replaced(ok, R"([[0, 0, 0], [0.1, 0, 0]])", R"([[0, "a", 0], [0.1, 0, 0]])"),
                 "steps[0].path[0][1]", "expected a number");
  expectRejected(replaced(ok, R"("path": [[0, 0, 0], [0.1, 0, 0]])", R"("path": [])"),
                 "steps[0].path", "non-empty array");
  expectRejected(replaced(ok, R"("status": "solved")", R"("status": 1)"), "status",
                 "expected a string");
  expectRejected(ok.substr(0, ok.size() / 2), "plan.json", "malformed JSON");
}

TEST_F(PlanFile, MissingFileIsAnInputError) {
  EXPECT_THROW_MSG(readPlan(dir_ / "nope.json"), InputError, "plan file does not exist");
}

}  // namespace
}  // namespace rsc
