# rsc::planner — OMPL spaces, inverse kinematics, swept volumes, the RSC search
# and plan output; plus the rsc-plan application. Never links rsc::preprocess.
file(GLOB RSC_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(RSC_PLANNER_SOURCES)
  add_library(rsc_planner STATIC ${RSC_PLANNER_SOURCES})
  add_library(rsc::planner ALIAS rsc_planner)
  target_include_directories(rsc_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(rsc_planner
    PUBLIC rsc::geometry
    PRIVATE fcl ccd ${OMPL_LIBRARIES} Boost::filesystem Boost::serialization Boost::system
            nlohmann_json::nlohmann_json spdlog::spdlog)
  if(TARGET rsc_cache)
    target_link_libraries(rsc_planner PUBLIC rsc::cache)
  endif()
  target_include_directories(rsc_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/rsc_plan.cpp)
    add_executable(rsc-plan app/rsc_plan.cpp)
    target_link_libraries(rsc-plan PRIVATE rsc::planner CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json)
  endif()
endif()
