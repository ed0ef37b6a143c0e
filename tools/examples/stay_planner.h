#pragma once
// The example planner of README "Adding a planner" (stay_planner.cpp).
namespace rsc::examples {

// Adds "stay" to the planner registry (planner_registry.h); call once.
void registerStayPlanner();

}  // namespace rsc::examples
