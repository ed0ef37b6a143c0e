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
# Third-party types stay in src/. Each folder declares its library with
# rsc_library (the top-level CMakeLists.txt).
foreach(lib common mesh model proximity surfaces raycast render)
  add_subdirectory(${lib})
endforeach()

add_library(rsc_geometry INTERFACE)
add_library(rsc::geometry ALIAS rsc_geometry)
target_link_libraries(rsc_geometry INTERFACE rsc::common rsc::mesh rsc::model rsc::proximity
                      rsc::surfaces rsc::raycast rsc::render)
