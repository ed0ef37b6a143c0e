# rsc's geometry: one folder per library, each library linking only what it
# calls (rsc-plan: no CGAL, Embree, TBB or libpng). Headers live in
# <lib>/include/rsc/<lib>/, so an include names its library:
#   common/     rsc::common     errors, file helpers, numeric policy, poses, the seeded
#                               shuffle, rigid-transform kernels, CLI11 validators (header)
#   mesh/       rsc::mesh       triangle meshes (assimp), support regions as data, placement
#                               samplers, queries on hulls already built, sphere covers
#   model/      rsc::model      robot model and kinematics (urdfdom), scene YAML (yaml-cpp),
#                               SRDF (tinyxml2), allowed collisions, the self-collision matrix
#   proximity/  rsc::proximity  the FCL collision world, start-state checks, the scene sanity
#                               report, run-time hulls (Qhull), the matrix's sampling
#   surfaces/   rsc::surfaces   exact hulls and support-surface extraction (CGAL)
#   raycast/    rsc::raycast    Embree ray queries (grasp approach corridors)
#   render/     rsc::render     Embree + libpng pictures
#   rsc::geometry               all of the above (tools and tests)
# Third-party types stay in src/.
function(rsc_geometry_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  list(TRANSFORM L_SOURCES PREPEND src/)
  add_library(rsc_${name} STATIC ${L_SOURCES})
  add_library(rsc::${name} ALIAS rsc_${name})
  target_include_directories(rsc_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(rsc_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  # Every source in src/ belongs to the library.
  file(GLOB all RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  list(REMOVE_ITEM all ${L_SOURCES})
  if(all)
    message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt: the library does not list ${all}")
  endif()
endfunction()

foreach(lib common mesh model proximity surfaces raycast render)
  add_subdirectory(${lib})
endforeach()

add_library(rsc_geometry INTERFACE)
add_library(rsc::geometry ALIAS rsc_geometry)
target_link_libraries(rsc_geometry INTERFACE rsc::common rsc::mesh rsc::model rsc::proximity
                      rsc::surfaces rsc::raycast rsc::render)
