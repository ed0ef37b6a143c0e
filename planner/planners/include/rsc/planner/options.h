#pragma once
// Every planning option of PlannerOptions, declared once (option_table.h): name,
// type, default, bounds and help. rsc-plan's command line and the keywords of
// the Python module's rsc.plan are built from this table, and the checked
// entry point planWithChecks (feasibility.h) refuses options outside it, so
// the command line, Python and library callers accept the same values.
#include <vector>

#include "rsc/plan/option_table.h"
#include "rsc/planner/rsc.h"

namespace rsc {

// Effort budgets: iterations per RRT call, goals and IK solutions per node.
inline constexpr NumericRange kIterationRange{1.0, 1e9, "an effort budget is at most 1e9"};
inline constexpr NumericRange kGoalCountRange{1.0, 1000.0, "goal-set sizes are at most 1000"};

// In command-line order; rows without a flag are library-only.
const std::vector<OptionSpec<PlannerOptions>>& planOptionTable();

// InputError naming the first option (by its table name, "padding") whose
// value the table refuses, and the bound.
void checkPlanOptions(const PlannerOptions& options);

}  // namespace rsc
