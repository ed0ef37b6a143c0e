#pragma once
// "rsc": the paper's ResolveSpatialConstraints (Fig. 4), several goals in
// turn, every object moved at most once (monotone). It proves some requests
// impossible for monotone planning (a cycle of goal objects each standing in
// another's goal pose) and says so. One goal: the lazy planner of the
// blocking graph first (options.blocking_graph), then the RSC rounds.
#include "rsc/plan/planner.h"

namespace rsc {

class RscPlanner : public Planner {
 public:
  std::string name() const override { return "rsc"; }
  PlanResult solve(const PlanRequest& request, Workspace& ws) override;
};

}  // namespace rsc
