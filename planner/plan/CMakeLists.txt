# rsc::plan: plans and the planner interface, for every program that handles
# plans without planning them.
rsc_library(plan
  SOURCES plan.cpp planner.cpp option_table.cpp
  PUBLIC rsc::mesh
  PRIVATE nlohmann_json::nlohmann_json)
