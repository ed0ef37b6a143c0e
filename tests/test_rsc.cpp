// RSC search on toy scenes with known answers, plus determinism and the
// unsolvable case. Every plan is replayed by the independent validator.
#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "rsc/cache/artifacts.h"
#include "rsc/geometry/scene.h"
#include "rsc/planner/plan.h"
#include "rsc/planner/rsc.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/tools/validator.h"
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

RscResult solve(const Problem& p, std::uint64_t seed, double time_limit = 20.0) {
  RscOptions opt;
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

TEST(Rsc, DirectBlockerMovesFirstAndUnreachableBoxNever) {
  const Problem p = load("direct");
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const RscResult r = solve(p, seed);
    ASSERT_EQ(r.status, RscStatus::Solved) << "seed " << seed << ": " << r.message;
    // The box in front of the opening blocks every way out of the cubicle;
    // the far box is beyond the arm's reach and can never block.
    EXPECT_EQ(r.plan.objects_moved, (std::vector<std::string>{"front", "goal_box"})) << "seed " << seed;
    ASSERT_FALSE(r.plan.steps.empty());
    EXPECT_EQ(r.plan.steps.front().op, PlanStep::Op::Navigate);
    EXPECT_EQ(r.plan.steps.back().op, PlanStep::Op::Manipulate);
    EXPECT_EQ(r.plan.steps.back().object, "goal_box");
    expectValid(p, r.plan, seed);
  }
}

TEST(Rsc, FirstNavigateFromTheStartIsCheckedForBlockers) {
  // Nothing blocks the goal's own Manipulate; only the way from the start
  // configuration to the first grasp passes through the side box.
  const Problem p = load("first_nav");
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const RscResult r = solve(p, seed);
    ASSERT_EQ(r.status, RscStatus::Solved) << "seed " << seed << ": " << r.message;
    EXPECT_EQ(r.plan.objects_moved, (std::vector<std::string>{"side", "goal_box"})) << "seed " << seed;
    expectValid(p, r.plan, seed);
  }
}

TEST(Rsc, SameSeedGivesTheSamePlan) {
  const Problem p = load("direct");
  const RscResult a = solve(p, 7), b = solve(p, 7);
  ASSERT_EQ(a.status, RscStatus::Solved);
  ASSERT_EQ(b.status, RscStatus::Solved);
  EXPECT_EQ(planToJson(a.plan, {true}), planToJson(b.plan, {true}));
}

TEST(Rsc, WalledInGoalFailsWithinTheTimeLimitSayingWhatWasTried) {
  const Problem p = load("walled");
  const RscResult r = solve(p, 1, 1.0);
  EXPECT_NE(r.status, RscStatus::Solved);
  EXPECT_LT(r.plan.stats.t_total, 3.0);  // the limit is honoured (with slack for sanitizer builds)
  EXPECT_NE(r.message.find("time limit 1 s"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("could never be grasped"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace rsc
