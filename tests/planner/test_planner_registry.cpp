// The planner registry (planner_registry.h): the built-in rows, a planner
// registered at run time through the public API (a toy defined here, and
// the README's example planner from tools/examples), and such a planner run
// through planWithChecks, the entry rsc-plan and the Python module call.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "rsc/cache/artifacts.h"
#include "rsc/common/error.h"
#include "rsc/model/scene.h"
#include "rsc/planner/feasibility.h"
#include "rsc/planner/options.h"
#include "rsc/planner/planner_registry.h"
#include "rsc/planner/planner_support.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/proximity/collision.h"
#include "rsc/search/search.h"
#include "rsc/validate/validator.h"
#include "stay_planner.h"
#include "test_support.h"

namespace rsc {
namespace {

// A toy planner: gives up at once with a defined status and message,
// counting its calls (to see which checks ran before it).
int g_toy_calls = 0;

class GiveUpPlanner : public Planner {
 public:
  std::string name() const override { return "give-up"; }
  PlanResult solve(const PlanRequest& request, Workspace& ws) override {
    ++g_toy_calls;
    startSolve(request, ws);
    PlanResult r = resultOf(ws, PlanStatus::EffortLimit);
    r.message = "give-up: " + std::to_string(request.goals.size()) + " goal(s) left alone";
    return r;
  }
};

void registerToys() {
  static const bool once = [] {
    registerPlanner(
        {"give-up", "gives up at once (a test's toy)", {true}, &makeInstance<GiveUpPlanner>});
    examples::registerStayPlanner();
    return true;
  }();
  (void)once;
}

struct World {
  Scene scene;
  SceneArtifacts artifacts;
};

const World& direct() {
  static const World* w = [] {
    auto* p = new World{loadScene(test::dataDir() / "rsc" / "direct"), {}};
    PreprocessParams params;
    params.placements_per_object = 40;
    p->artifacts = preprocessScene(p->scene, params);
    return p;
  }();
  return *w;
}

PlanResult checkedPlan(const PlannerOptions& options, const PlanRequest& request) {
  const World& w = direct();
  CollisionWorld exact(w.scene, 0.0, false, SelfCollisionUse::kCheckNever);
  return planWithChecks(exact, w.artifacts, options, request);
}

TEST(PlannerRegistry, BuiltInRowsMakeThePlannersTheyName) {
  ASSERT_GE(plannerRegistry().size(), 2u);
  EXPECT_EQ(plannerRegistry()[0].name, "rsc");
  EXPECT_EQ(plannerRegistry()[1].name, "rsc-buffers");
  EXPECT_FALSE(plannerRegistry()[0].properties.may_park_objects);
  EXPECT_TRUE(plannerRegistry()[1].properties.may_park_objects);
  for (const PlannerInfo& info : plannerRegistry()) {
    const auto planner = info.make();
    ASSERT_NE(planner, nullptr) << info.name;
    EXPECT_EQ(planner->name(), info.name);
    EXPECT_FALSE(info.description.empty());
    EXPECT_EQ(findPlanner(info.name), &info);
  }
  EXPECT_EQ(findPlanner("nope"), nullptr);
  EXPECT_NE(findPlanner(kDefaultPlanner), nullptr);
}

TEST(PlannerRegistry, RegisteredPlannerIsKnownEverywhereAPlannerNameIsChecked) {
  registerToys();
  ASSERT_NE(findPlanner("give-up"), nullptr);
  const auto& names = plannerNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "give-up"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "stay"), names.end());
  EXPECT_TRUE(contains(plannerListing(), "  give-up: gives up at once (a test's toy)"));
  EXPECT_TRUE(contains(plannerListing(), "  rsc: the paper's monotone RSC"));
  // The option table's planner choices are the registry's.
  PlannerOptions opt;
  opt.planner = "give-up";
  EXPECT_NO_THROW(checkPlanOptions(opt));
  opt.planner = "nope";
  EXPECT_THROW_MSG(checkPlanOptions(opt), InputError, "stay: moves nothing");
  // Names are unique; a row needs a name and a factory.
  EXPECT_THROW(registerPlanner({"rsc", "again", {}, &makeInstance<GiveUpPlanner>}),
               std::invalid_argument);
  EXPECT_THROW(registerPlanner({"", "nameless", {}, &makeInstance<GiveUpPlanner>}),
               std::invalid_argument);
  EXPECT_THROW(registerPlanner({"no-factory", "none", {}, nullptr}), std::invalid_argument);
}

TEST(PlannerRegistry, PropertyNotNameDecidesTheFeasibilityCheck) {
  registerToys();
  PlannerOptions opt;
  opt.planner = "rsc";
  EXPECT_TRUE(feasibilityOptions(opt, 2).same_grasp);
  opt.planner = "rsc-buffers";
  EXPECT_FALSE(feasibilityOptions(opt, 2).same_grasp);
  EXPECT_TRUE(feasibilityOptions(opt, 1).same_grasp);
  // The toys: give-up may park objects, stay (default properties) may not.
  opt.planner = "give-up";
  EXPECT_FALSE(feasibilityOptions(opt, 2).same_grasp);
  opt.planner = "stay";
  EXPECT_TRUE(feasibilityOptions(opt, 2).same_grasp);
}

TEST(PlannerRegistry, ToyPlannerRunsThroughTheCheckedEntryPoint) {
  registerToys();
  const World& w = direct();
  PlannerOptions opt;
  opt.planner = "give-up";
  opt.seed = 7;
  g_toy_calls = 0;
  const PlanResult r = checkedPlan(opt, PlanRequest::fromScene(w.scene));
  EXPECT_EQ(g_toy_calls, 1);
  EXPECT_EQ(r.status, PlanStatus::EffortLimit);
  EXPECT_STREQ(toString(r.status), "effort-limit");
  EXPECT_EQ(r.message, "give-up: 1 goal(s) left alone");
  EXPECT_EQ(r.plan.scene, "direct");
  EXPECT_EQ(r.plan.status, "failed");
  EXPECT_EQ(r.plan.joints, w.scene.robot_model.planningJointNames());
  EXPECT_EQ(r.plan.stats.seed, 7u);
  EXPECT_TRUE(r.plan.steps.empty());

  // The checks before any planner: options out of bounds, then the
  // feasibility check; the toy is never called.
  opt.padding = 2.0;
  EXPECT_THROW_MSG(checkedPlan(opt, PlanRequest::fromScene(w.scene)), InputError,
                   "2 is outside [0, 1]");
  opt.padding = 0.01;
  PlanRequest far_away = PlanRequest::fromScene(w.scene);
  far_away.goals.front().X_WO.translation() << 5.0, 5.0, 0.051;
  const PlanResult infeasible = checkedPlan(opt, far_away);
  EXPECT_EQ(infeasible.status, PlanStatus::Infeasible);
  EXPECT_TRUE(contains(infeasible.message, "infeasible, found before searching"))
      << infeasible.message;
  EXPECT_EQ(g_toy_calls, 1);
}

TEST(PlannerRegistry, ExamplePlannerSolvesOnlyWhatIsMetAtTheStart) {
  registerToys();
  const World& w = direct();
  PlannerOptions opt;
  opt.planner = "stay";
  // The scene's goal is not met: a failure naming the object.
  const PlanResult no = checkedPlan(opt, PlanRequest::fromScene(w.scene));
  EXPECT_EQ(no.status, PlanStatus::Infeasible);
  EXPECT_EQ(no.message, "'goal_box' is not at its goal and stay moves nothing");
  // A goal where the object stands: the empty plan, which the validator accepts.
  PlanRequest here = PlanRequest::fromScene(w.scene);
  const int front = w.scene.movableIndex("front");
  here.goals = {{front, w.scene.movables[static_cast<std::size_t>(front)].X_WO}};
  const PlanResult yes = checkedPlan(opt, here);
  ASSERT_EQ(yes.status, PlanStatus::Solved) << yes.message;
  EXPECT_TRUE(yes.plan.steps.empty());
  EXPECT_EQ(yes.plan.status, "solved");
}

std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// README "Adding a planner" shows the example as it is compiled: the first
// C++ block of that section is tools/examples/stay_planner.cpp without its
// leading comment.
TEST(PlannerRegistry, ReadmeExampleIsTheCompiledOne) {
  const std::filesystem::path root = test::dataDir().parent_path().parent_path();
  const std::string readme = readText(root / "README.md");
  const std::size_t section = readme.find("### Adding a planner");
  ASSERT_NE(section, std::string::npos);
  const std::size_t begin = readme.find("```cpp\n", section);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = readme.find("```\n", begin + 7);
  ASSERT_NE(end, std::string::npos);
  const std::string shown = readme.substr(begin + 7, end - begin - 7);
  std::string source = readText(root / "tools" / "examples" / "stay_planner.cpp");
  while (source.rfind("//", 0) == 0) source.erase(0, source.find('\n') + 1);
  EXPECT_EQ(shown, source);
}

}  // namespace
}  // namespace rsc
