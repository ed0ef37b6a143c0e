# The example planner of README "Adding a planner" (registered and run by
# tests/planner/test_planner_registry.cpp), built so that it keeps compiling.
add_library(rsc_example_planner STATIC stay_planner.cpp)
add_library(rsc::example_planner ALIAS rsc_example_planner)
target_include_directories(rsc_example_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rsc_example_planner PUBLIC rsc::planner)
