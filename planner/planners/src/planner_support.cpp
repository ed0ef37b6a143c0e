// planner_support.h: the request checks, the clock, and the results every
// planner builds.
#include "rsc/planner/planner_support.h"

#include <algorithm>

#include "rsc/common/error.h"
#include "rsc/model/scene.h"
#include "rsc/search/search.h"

namespace rsc {
namespace {

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

}  // namespace

void checkRequest(const Scene& scene, const PlanRequest& request) {
  const int n = static_cast<int>(scene.movables.size());
  if (request.goals.empty())
    throw InputError(scene.file.string(), "the planning request has no goal");
  std::vector<int> seen;
  for (const PlanGoal& g : request.goals) {
    if (g.object < 0 || g.object >= n)
      throw InputError(scene.file.string(), "a goal names object index " +
                                                std::to_string(g.object) + " (the scene has " +
                                                std::to_string(n) + " movables)");
    if (contains(seen, g.object))
      throw InputError(scene.file.string(),
                       "'" + scene.movables[g.object].name + "' has two goals");
    seen.push_back(g.object);
  }
  if (request.start.size() != scene.robot_model.dof())
    throw InputError(scene.file.string(),
                     "the planning request's start has " + std::to_string(request.start.size()) +
                         " values, the robot " + std::to_string(scene.robot_model.dof()) +
                         " planning joints");
}

// A result of `status` with the plan's header and the run's statistics
// (t_total up to now).
PlanResult resultOf(Workspace& ws, PlanStatus status) {
  const Scene& scene = ws.context().scene;
  PlanResult result;
  result.status = status;
  result.plan.scene = scene.name;
  result.plan.joints = scene.robot_model.planningJointNames();
  result.plan.status = status == PlanStatus::Solved ? "solved" : "failed";
  ws.stats.t_total = ws.elapsed();
  result.plan.stats = ws.stats;
  return result;
}

PlanResult solvedResult(Workspace& ws, std::vector<PlanStep> steps) {
  PlanResult result = resultOf(ws, PlanStatus::Solved);
  result.plan.steps = std::move(steps);
  for (const auto& s : result.plan.steps)
    if (s.op == PlanStep::Op::Manipulate) result.plan.objects_moved.push_back(s.object);
  return result;
}

PlanResult provedImpossible(Workspace& ws, const std::string& reason) {
  PlanResult result = resultOf(ws, PlanStatus::Infeasible);
  result.message = reason;
  return result;
}

// What every planner does first: the request checked against the scene, the
// clock started, the objects and the robot where the request starts.
void startSolve(const PlanRequest& request, Workspace& ws) {
  const Scene& scene = ws.context().scene;
  checkRequest(scene, request);
  ws.startClock(ws.context().options.time_limit);
  ws.setState(WorldState::initial(scene, &request.start));
}

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Solved:
      return "solved";
    case PlanStatus::TimeLimit:
      return "time-limit";
    case PlanStatus::Infeasible:
      return "infeasible";
    case PlanStatus::Cancelled:
      return "cancelled";
    case PlanStatus::EffortLimit:
      return "effort-limit";
  }
  return "unknown";
}

PlanRequest PlanRequest::fromScene(const Scene& scene) {
  PlanRequest r;
  r.start = scene.robot.start;
  for (const GoalSpec& g : scene.goals) r.goals.push_back({g.object_index, g.X_WO});
  return r;
}

}  // namespace rsc
