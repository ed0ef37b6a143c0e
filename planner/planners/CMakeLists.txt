# rsc::planner: the planners (a header/source pair each, a row each in
# planner_registry.cpp), the options every planner takes with their bounds,
# the feasibility check and the checked entry point planWithChecks.
rsc_library(planner
  SOURCES options.cpp feasibility.cpp planner_registry.cpp planner_support.cpp rsc_planner.cpp
          rsc_buffers_planner.cpp rsc_rounds.cpp
  PUBLIC rsc::search
  PRIVATE nlohmann_json::nlohmann_json)
