#pragma once
// The unchecked one-call entry points (the options every planner takes are
// PlannerOptions, rsc/plan/planner_options.h). The planners are in
// the registry (planner_registry.h): "rsc", the paper's monotone
// ResolveSpatialConstraints (rsc_planner.h), and "rsc-buffers", which may
// park objects and move them again (rsc_buffers_planner.h); both are built
// from the primitives of search.h. The checked entry point, which rsc-plan
// and the Python module call, is planWithChecks (feasibility.h).
#include "rsc/plan/plan.h"
#include "rsc/plan/planner.h"
#include "rsc/plan/planner_options.h"

namespace rsc {

struct Scene;
struct SceneArtifacts;

// Runs options.planner on the scene's own request (PlanRequest::fromScene).
// Throws InputError when the scene and artefacts disagree (a stale cache that
// slipped through) or for an unknown planner name (listing the registry); a
// goal pose without IK solutions is not an error but a failure result. No
// option or feasibility checks: see planWithChecks (feasibility.h).
PlanResult planRsc(const Scene& scene, const SceneArtifacts& artifacts,
                   const PlannerOptions& options);
// The same for another request.
PlanResult planRequest(const Scene& scene, const SceneArtifacts& artifacts,
                       const PlannerOptions& options, const PlanRequest& request);

}  // namespace rsc
