#pragma once
// The options every planner takes (declared once with their bounds in
// rsc/planner/options.h, from which the command line and the Python keywords
// are built) and the progress a run reports.
#include <cstdint>
#include <functional>
#include <string>

#include "rsc/plan/planner.h"

namespace rsc {

struct PlannerOptions {
  // The planner (planner_registry.h: "rsc", "rsc-buffers", ...).
  std::string planner = kDefaultPlanner;
  std::uint64_t seed = 1;
  double time_limit = 30.0;  // seconds, whole search
  // Robot links and held objects are kept this far from obstacles (metres);
  // a held object may come within the placement gap / 2 of what is under it.
  double padding = 0.01;
  // At a grasp, on its straight approach and retreat, on the straight lift
  // off a support and set-down, the gripper links (and the object put down)
  // are kept this far (metres) from their neighbours instead, the other
  // links the padding: an open hand fits a 2 cm gap. The RRT ends (the
  // pre-grasp, the top of a lift) keep the padding for every link.
  double grasp_clearance = 0.002;
  // Largest displacement (metres) of any robot or held-object point between
  // two collision checks along a path.
  double check_step = 0.02;
  // Bounded effort per RRT call (iterations), then backtrack.
  int rrt_iterations = 1000;
  // RRT-Connect's extension length in the path metric (the lever-arm
  // weighted joint distance, about metres of robot motion); 0: OMPL's
  // default, a fifth of the joint space's diagonal (1.9 for a 6-DOF arm
  // with +-pi joints, 9 times this), whose long edges rarely pass in a
  // narrow way such as a shelf: ur5_shelf needs a third of the RRT calls
  // and collision checks with 0.6.
  double rrt_range = 0.6;
  // Goal-set sizes for the multi-goal plans.
  int max_grasp_goals = 8;
  int max_placement_goals = 6;
  // IK solutions tried per grasp/placement.
  int ik_solutions = 2;
  // Limit on RSC nodes per sampling round (0: none).
  int max_nodes_per_round = 400;
  // Effort budget of the search (0: none): at most this many sampling rounds
  // per run of the RSC rounds (rsc: one run; rsc-buffers: the monotone
  // rounds, then the buffered ones), after which it stops with
  // PlanStatus::EffortLimit. With a time limit that is never reached, the
  // outcome no longer depends on the machine's speed.
  int max_rounds = 0;
  // Swept volumes: the growth budget of a hull before subdividing (metres).
  double sweep_inflation = 0.01;
  // Shortcut RRT paths (smaller swept volumes, fewer blockers).
  bool simplify = true;
  // Plan each Manipulate, Navigate and grasp path around every movable object
  // first (with a tenth of rrt_iterations), and only then with O_FUT as
  // the only movable obstacles (the paper's PlanManipulation and
  // PlanNavigation): an object that a path can go around is not moved.
  bool prefer_free_paths = true;
  // One goal: first the lazy planner of dense clutter (search.h:
  // planByRemovals: the order of removals from a geometric blocking graph,
  // motion-planned forwards), then the RSC rounds if it fails.
  bool blocking_graph = true;
  // Paper-faithful variants (for rsc-bench --mode paper), each switching one
  // of our improvements off:
  // C_V as the link (and held-object) hulls at every check_step along each
  // path (Sec. VII-A's discrete sequence of models) instead of conservative
  // hulls of consecutive poses.
  bool discrete_swept_volume = false;
  // Skip grasp/placement pairs whose approach corridor the preprocessing
  // found blocked (Embree prefilter); off: every pair gets its IK tried.
  bool approach_prefilter = true;
  // Collision checks through FCL's BVHs for every pair and every static
  // (no convex-part MPR fast path, no reachability culling of statics).
  bool fcl_only = false;
  // planWithChecks (feasibility.h): a goal object that no grasp can hold at
  // its start and its goal pose fails at once, saying why; off: search anyway.
  bool feasibility_check = true;

  // Library use (rsc::pipeline, the Python module). `cancel` is polled as
  // often as the deadline (it must be cheap and thread-safe, e.g. an atomic
  // flag); when it returns true the search stops with PlanStatus::Cancelled.
  // `progress` is called at the start of every sampling round.
  // options.h declares every option above with its bounds (the command line
  // and the Python keywords are built from it).
  std::function<bool()> cancel;
  std::function<void(const struct PlannerProgress&)> progress;
};

// What `PlannerOptions::progress` is told.
struct PlannerProgress {
  int round = 0;  // the round about to start (1 = first try)
  int nodes = 0;  // RSC nodes expanded so far
  int rrt_calls = 0;
  double elapsed = 0;  // seconds since the search started
  double time_limit = 0;
};

}  // namespace rsc
