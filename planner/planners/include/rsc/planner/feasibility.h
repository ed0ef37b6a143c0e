#pragma once
// Fail fast, and say why: before any search, can the goal object be grasped
// at all? A plan must grasp the goal object at its start pose and hold it by
// the same grasp at its goal pose, so some grasp needs a collision-free IK
// solution at both (statics and self only: every other movable could be
// moved away; the gripper links may touch the goal object itself). When no
// grasp has, no ordering of the other objects can help, and the reason is
// per grasp: out of reach, no solution within the joint limits, or what the
// best solution collides with.
//
// A necessary condition, not a sufficient one: exact geometry (no padding),
// more IK solutions than the search tries per grasp, no approach corridor.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rsc/planner/rsc.h"

namespace rsc {

struct Scene;
struct SceneArtifacts;
class CollisionWorld;

struct FeasibilityOptions {
  std::uint64_t seed = 1;
  // IK solutions tried per grasp and pose, from the start configuration.
  int ik_solutions = 16;
  // Random restarts of an iterative IK solver (the closed forms ignore it).
  int ik_restarts = 32;
  // With artefacts given: a grasp whose approach corridor at the object's
  // start pose rsc-preprocess found blocked is one the search never tries
  // (PlannerOptions::approach_prefilter), so it counts as failing.
  bool approach_prefilter = true;
  // One grasp must work at both poses (an object moved once). Off: some
  // grasp at the start pose and some at the goal pose (an object that may be
  // put down on the way and grasped anew).
  bool same_grasp = true;
};

// Why one grasp fails, at the goal object's start pose or its goal pose.
struct GraspFailure {
  int grasp = -1;
  bool at_goal = false;  // false: at the start pose
  std::string reason;    // "out of reach ...", "colliding: link 'a' vs static 'b'"
};

struct Feasibility {
  bool feasible = true;
  // Empty when feasible; otherwise a line naming the object, then one line
  // per grasp saying why it fails at which pose ("goal object 'box' has no
  // grasp ...:\n  grasp 0: start pose: out of reach (...)\n  grasp 1: goal
  // pose: colliding: link 'l3' vs static 'wall' (the best of 2 IK solutions)").
  std::string reason;
  int feasible_grasp = -1;             // the first grasp found feasible (of the first goal)
  std::vector<GraspFailure> failures;  // one per grasp tried, when infeasible
};

// Checks every goal of the scene (the first failing one is reported); builds its own exact
// collision world. `artifacts` (optional) supplies the approach flags.
Feasibility checkGoalFeasibility(const Scene& scene, const FeasibilityOptions& options = {},
                                 const SceneArtifacts* artifacts = nullptr);

// The same with a world of the scene (its object poses are changed during
// the call and restored; its padding is used for the forbidden pairs, so pass
// an exact one for a necessary condition).
Feasibility checkGoalFeasibility(CollisionWorld& world, const FeasibilityOptions& options = {},
                                 const SceneArtifacts* artifacts = nullptr);

// Checks only these goals (a request's) instead of the scene's.
Feasibility checkGoalFeasibility(CollisionWorld& world, const std::vector<PlanGoal>& goals,
                                 const FeasibilityOptions& options = {},
                                 const SceneArtifacts* artifacts = nullptr);

// The one checked planning entry point, of rsc-plan and the Python module
// alike: the options within their table (options.h; InputError naming the
// option and the bound), the request's start and goal poses within the
// numeric policy (InputError, element "goals" / "start"); unless
// options.feasibility_check is false, a goal object of the request that no
// grasp can hold at both its start and goal pose gives an Infeasible result
// at once (the reason in its message, no search); then the planner.
// `exact` is a world of the scene with padding 0 whose start state the
// caller has checked (requireCollisionFreeStart; rsc-plan does it before
// loading the cache).
PlanResult planWithChecks(CollisionWorld& exact, const SceneArtifacts& artifacts,
                          const PlannerOptions& options, const PlanRequest& request);
// The same for the scene's own request, with the start state checked here
// (InputError naming the bodies).
PlanResult planWithChecks(const Scene& scene, const SceneArtifacts& artifacts,
                          const PlannerOptions& options);
// The feasibility check that fits options.planner for that many goals.
FeasibilityOptions feasibilityOptions(const PlannerOptions& options, std::size_t goals);

}  // namespace rsc
