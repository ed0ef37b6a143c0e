// rsc_buffers_planner.h: monotone RSC, then RSC with buffers.
#include "rsc/planner/rsc_buffers_planner.h"

#include "rsc/model/scene.h"
#include "rsc/planner/planner_support.h"
#include "rsc_rounds.h"

namespace rsc {

using namespace rsc_rounds;

PlanResult RscBuffersPlanner::solve(const PlanRequest& request, Workspace& ws) {
  startSolve(request, ws);
  const Scene& scene = ws.context().scene;
  const double limit = ws.context().options.time_limit;
  const Obstruction o = monotoneObstruction(ws, request);
  if (o.all) return provedImpossible(ws, o.reason);
  std::vector<PlanStep> steps;
  // One goal: a buffer cannot help (every other object may already go
  // anywhere), so the monotone search has all the time; with several, a
  // third of it (and, with a round budget, options.max_rounds rounds).
  if (o.reason.empty()) {
    if (tryRemovals(request, ws, steps)) return solvedResult(ws, std::move(steps));
    if (request.goals.size() > 1) ws.setDeadline(limit / 3);
    Rounds monotone(request, ws, false);
    if (monotone.run(steps)) return solvedResult(ws, std::move(steps));
    if (request.goals.size() == 1 || ws.cancelled()) return failedResult(request, ws, monotone);
    ws.setDeadline(limit);
    ws.setState(WorldState::initial(scene, &request.start));
  }
  Rounds buffered(request, ws, true);
  if (buffered.run(steps)) return solvedResult(ws, std::move(steps));
  const std::string prefix =
      o.reason.empty() ? std::string()
                       : "monotone planning cannot solve it (" + o.reason + "); with buffers: ";
  return failedResult(request, ws, buffered, prefix);
}

}  // namespace rsc
