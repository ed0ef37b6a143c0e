// A third planner in one file (README "Adding a planner"): "stay" plans
// nothing and is right only when every goal is met at the start. Built with
// the project (tools/examples/CMakeLists.txt) so that it keeps compiling; the test
// test_planner_registry.cpp registers it and runs it through planWithChecks.
#include "stay_planner.h"

#include "rsc/model/scene.h"
#include "rsc/planner/planner_registry.h"
#include "rsc/planner/planner_support.h"
#include "rsc/search/search.h"

namespace rsc::examples {

class StayPlanner : public Planner {
 public:
  std::string name() const override { return "stay"; }
  PlanResult solve(const PlanRequest& request, Workspace& ws) override {
    startSolve(request, ws);  // checks the request, starts the clock, sets the world state
    const Scene& scene = ws.context().scene;
    for (const PlanGoal& g : request.goals)
      if (!atGoalPose(ws.state().X_WO[g.object], g.X_WO))
        return provedImpossible(ws, "'" + scene.movables[g.object].name +
                                        "' is not at its goal and stay moves nothing");
    return solvedResult(ws, {});  // every goal met: the empty plan
  }
};

void registerStayPlanner() {
  registerPlanner({"stay",
                   "moves nothing: solved when every goal is met at the start",
                   {},
                   &makeInstance<StayPlanner>});
}

}  // namespace rsc::examples
