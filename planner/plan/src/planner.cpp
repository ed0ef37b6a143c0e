// planner.h's part that needs no planner, in rsc::plan: when an object counts
// as at its goal. The planners' names and makePlanner are the registry's
// (planner_registry.cpp, rsc::planner).
#include "rsc/plan/planner.h"

namespace rsc {

// An object counts as at its goal this close to it (a scene that states
// the same pose twice; placements at a goal are exact).
constexpr double kGoalPositionTolerance = 1e-4;  // metres
constexpr double kGoalRotationTolerance = 1e-3;  // radians

bool atGoalPose(const Pose& X_WO, const Pose& X_goal) {
  return (X_WO.translation() - X_goal.translation()).norm() <= kGoalPositionTolerance &&
         rotationDistance(X_WO.linear(), X_goal.linear()) <= kGoalRotationTolerance;
}

}  // namespace rsc
