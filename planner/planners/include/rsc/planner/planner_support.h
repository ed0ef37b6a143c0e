#pragma once
// What every planner's solve() does around its search (planner.h): the
// request checked and the clock started, and the result built with the
// plan's header and the run's statistics. A new planner (README "Adding a
// planner") needs only these and the Workspace (search.h).
#include <string>
#include <vector>

#include "rsc/plan/plan.h"
#include "rsc/plan/planner.h"

namespace rsc {

class Workspace;
struct Scene;

// InputError for a request that does not fit the scene: no goal, a goal
// object index out of range or named twice, a start of the wrong size.
void checkRequest(const Scene& scene, const PlanRequest& request);

// The request checked (checkRequest), the clock started at the options'
// time limit, the objects and the robot where the request starts.
void startSolve(const PlanRequest& request, Workspace& ws);

// A result of `status` with the plan's header (scene, joints, "solved" or
// "failed") and the run's statistics, t_total up to now.
PlanResult resultOf(Workspace& ws, PlanStatus status);
// Solved with these steps (objects_moved filled from them).
PlanResult solvedResult(Workspace& ws, std::vector<PlanStep> steps);
// Infeasible, with the reason as the message.
PlanResult provedImpossible(Workspace& ws, const std::string& reason);

}  // namespace rsc
