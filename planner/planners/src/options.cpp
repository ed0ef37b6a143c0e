#include "rsc/planner/options.h"

#include "rsc/planner/planner_registry.h"

namespace rsc {
namespace {

std::string plannerLine(const std::string& name) {
  const PlannerInfo* planner = findPlanner(name);
  return planner ? planner->description : std::string();
}

}  // namespace

const std::vector<OptionSpec<PlannerOptions>>& planOptionTable() {
  using O = PlannerOptions;
  static const std::vector<OptionSpec<O>> table = {
      {"planner",
       "--planner",
       "the planner",
       {{0, 0, ""}, false, "", &plannerNames, &plannerLine},
       &O::planner},
      {"seed", "--seed", "random seed; the same seed gives the same plan", {}, &O::seed},
      {"time_limit",
       "--time-limit",
       "seconds for the whole search (more than a year counts as a year)",
       {kTimeLimitRange, true, "s"},
       &O::time_limit},
      {"padding",
       "--padding",
       "clearance of robot links from obstacles",
       {kPaddingRange, false, "m"},
       &O::padding},
      {"rrt_iterations",
       "--rrt-iterations",
       "effort per RRT-Connect call",
       {kIterationRange},
       &O::rrt_iterations},
      {"grasp_clearance",
       "--grasp-clearance",
       "clearance of the gripper links (and of an object put down) from their neighbours at a "
       "grasp, on its "
       "straight approach and retreat, lift and set-down (the other links keep the padding)",
       {kPaddingRange, true, "m"},
       &O::grasp_clearance},
      {"simplify",
       "--no-simplify",
       "shortcut RRT paths (smaller swept volumes, fewer blockers)",
       {},
       &O::simplify},
      {"prefer_free_paths",
       "--no-free-paths-first",
       "plan each Manipulate, Navigate and grasp path around every movable object first, and only "
       "then "
       "with the objects moved later as the only movable obstacles (the paper's paths)",
       {},
       &O::prefer_free_paths},
      {"blocking_graph",
       "--no-blocking-graph",
       "one goal: plan the order of removals on the geometric blocking graph (no RRT) first, then "
       "the RSC "
       "rounds",
       {},
       &O::blocking_graph},
      {"discrete_swept_volume",
       "--discrete-swept-volume",
       "paper mode: C_V as link hulls at poses along each path (no conservative sweep hulls)",
       {},
       &O::discrete_swept_volume},
      {"approach_prefilter",
       "--no-approach-prefilter",
       "skip grasps whose approach corridor rsc-preprocess found blocked (the Embree prefilter)",
       {},
       &O::approach_prefilter},
      {"fcl_only",
       "--fcl-only",
       "collision checks through FCL BVHs only (no convex MPR fast path, no culling)",
       {},
       &O::fcl_only},
      {"feasibility_check",
       "--no-feasibility-check",
       "fail at once, saying why, when no grasp of a goal object has a collision-free IK solution "
       "at both "
       "its start and its goal pose (rsc-plan exits 3)",
       {},
       &O::feasibility_check},
      // Library only.
      {"check_step",
       nullptr,
       "largest displacement between two collision checks along a path",
       {{0.0, 1.0, "a check step is at most 1 m"}, true, "m"},
       &O::check_step},
      {"rrt_range",
       nullptr,
       "RRT-Connect extension length in the lever-weighted joint metric (0: OMPL's default, a "
       "fifth of the joint space's diagonal)",
       {{0.0, 100.0, "an RRT range is at most 100 m"}, false, "m"},
       &O::rrt_range},
      {"max_grasp_goals", nullptr, "grasp goal-set size", {kGoalCountRange}, &O::max_grasp_goals},
      {"max_placement_goals",
       nullptr,
       "placement goal-set size",
       {kGoalCountRange},
       &O::max_placement_goals},
      {"ik_solutions",
       nullptr,
       "IK solutions tried per grasp or placement",
       {kGoalCountRange},
       &O::ik_solutions},
      {"max_nodes_per_round",
       nullptr,
       "RSC nodes per sampling round (0: no limit)",
       {{0.0, 1e9, "a node budget is at most 1e9"}},
       &O::max_nodes_per_round},
      {"sweep_inflation",
       nullptr,
       "growth budget of a swept hull before it is subdivided",
       {kPaddingRange, false, "m"},
       &O::sweep_inflation},
      {"max_rounds",
       "--max-rounds",
       "effort budget: sampling rounds per run of the RSC rounds, then the search stops (exit 3, "
       "status "
       "effort-limit); 0: no budget, only the time limit",
       {{0.0, 1e9, "a round budget is at most 1e9"}},
       &O::max_rounds},
  };
  return table;
}

void checkPlanOptions(const PlannerOptions& options) { checkOptions(options, planOptionTable()); }

}  // namespace rsc
