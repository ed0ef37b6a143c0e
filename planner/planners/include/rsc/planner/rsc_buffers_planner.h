#pragma once
// "rsc-buffers" (the default planner): monotone RSC first (rsc_planner.h);
// then objects may be parked at intermediate placements (buffers) and moved
// again: each goal in turn, its blockers (other goal objects among them)
// moved to any stable placement, goals reached so far kept, or disturbed and
// reached again when nothing else works.
#include "rsc/plan/planner.h"

namespace rsc {

class RscBuffersPlanner : public Planner {
 public:
  std::string name() const override { return "rsc-buffers"; }
  PlanResult solve(const PlanRequest& request, Workspace& ws) override;
};

}  // namespace rsc
