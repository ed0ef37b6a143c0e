# rsc::planner — OMPL spaces, inverse kinematics, swept volumes, the RSC search
# and plan output; plus the rsc-plan application. Never links rsc::preprocess.
# rsc::plan: the plan file (read, write) and the option tables' checks
# (option_table.h), for everything that handles plans without planning them
# (rsc-validate, rsc-view). The planners and their registry
# (planner_registry.h) are rsc::planner.
add_library(rsc_plan STATIC src/plan.cpp src/planner.cpp src/option_table.cpp)
add_library(rsc::plan ALIAS rsc_plan)
target_include_directories(rsc_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_plan PUBLIC rsc::mesh PRIVATE nlohmann_json::nlohmann_json)

# Every other source in src/ is the planner.
file(GLOB RSC_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM RSC_PLANNER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/plan.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/planner.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/option_table.cpp)
add_library(rsc_planner STATIC ${RSC_PLANNER_SOURCES})
add_library(rsc::planner ALIAS rsc_planner)
target_include_directories(rsc_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_planner
  PUBLIC rsc::proximity rsc::plan rsc::cache
  PRIVATE ${OMPL_LIBRARIES} Boost::filesystem Boost::serialization Boost::system
          nlohmann_json::nlohmann_json)
target_include_directories(rsc_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

add_executable(rsc-plan app/rsc_plan.cpp)
target_link_libraries(rsc-plan PRIVATE rsc::planner CLI11::CLI11 nlohmann_json::nlohmann_json)
