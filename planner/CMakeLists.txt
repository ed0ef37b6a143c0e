# The run-time stage, one folder per library (never links rsc::preprocess):
#   plan/      rsc::plan     the plan file (read, write), the planner interface
#                            (PlanRequest, PlanResult, Planner), PlannerOptions and the
#                            option tables' checks: all that rsc-validate, rsc-view and
#                            rsc-bench need without planning
#   motion/    rsc::motion   inverse kinematics, RRT-Connect (OMPL), swept volumes
#   search/    rsc::search   the RSC search taken apart: SearchContext, WorldState,
#                            Workspace, Primitives (search.h), the blocking graph
#   planners/  rsc::planner  the planners, one header/source each, and their registry;
#                            the option table, the feasibility check and planWithChecks
#   app/       rsc-plan
foreach(lib plan motion search planners)
  add_subdirectory(${lib})
endforeach()

add_executable(rsc-plan app/rsc_plan.cpp)
target_link_libraries(rsc-plan PRIVATE rsc::planner CLI11::CLI11 nlohmann_json::nlohmann_json)
