// rsc_planner.h: monotone RSC.
#include "rsc/planner/rsc_planner.h"

#include "rsc/planner/planner_support.h"
#include "rsc_rounds.h"

namespace rsc {

using namespace rsc_rounds;

PlanResult RscPlanner::solve(const PlanRequest& request, Workspace& ws) {
  startSolve(request, ws);
  if (const Obstruction o = monotoneObstruction(ws, request); !o.reason.empty())
    return provedImpossible(
        ws, "monotone planning (every object moved at most once) cannot solve it: " + o.reason);
  std::vector<PlanStep> steps;
  if (tryRemovals(request, ws, steps)) return solvedResult(ws, std::move(steps));
  Rounds rounds(request, ws, false);
  if (rounds.run(steps)) return solvedResult(ws, std::move(steps));
  return failedResult(request, ws, rounds);
}

}  // namespace rsc
