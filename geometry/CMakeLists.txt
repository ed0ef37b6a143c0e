# rsc's geometry, one folder, several libraries by what they link, so that a
# program links only what it calls (rsc-plan: no CGAL, Embree, TBB or libpng):
#   rsc::core       errors, file helpers, numeric policy, poses, meshes (assimp), samplers,
#                   queries on support regions and hulls already built
#   rsc::model      robot model and kinematics (urdfdom), scene YAML (yaml-cpp), SRDF (tinyxml2),
#                   allowed collisions
#   rsc::collision  the FCL collision world, start-state checks, the scene sanity report,
#                   run-time hulls (Qhull), MPR on convex shapes (mpr.h: the one libccd user)
#   rsc::surfaces   exact hulls and support-surface extraction (CGAL)
#   rsc::raycast    Embree ray queries (grasp approach corridors)
#   rsc::render     Embree + libpng pictures
#   rsc::geometry   all of the above (tools and tests)
# Headers stay in include/rsc/geometry; third-party types stay in src/.
find_package(PNG REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(Qhull REQUIRED)

function(rsc_geometry_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(rsc_${name} STATIC ${L_SOURCES})
  add_library(rsc::${name} ALIAS rsc_${name})
  target_include_directories(rsc_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(rsc_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
endfunction()

rsc_geometry_library(core
  SOURCES src/error.cpp src/file_io.cpp src/numeric_policy.cpp src/pose.cpp src/mesh.cpp src/mesh_io.cpp src/sampler.cpp
          src/support_region.cpp src/hull_queries.cpp src/sphere_cover.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE assimp::assimp)
rsc_geometry_library(model
  SOURCES src/robot.cpp src/robot_urdf.cpp src/reach.cpp src/scene.cpp src/srdf.cpp src/allowed_collisions.cpp
          src/moveit_scene.cpp src/self_collision.cpp
  PUBLIC rsc::core
  PRIVATE ${urdfdom_LIBRARIES} yaml-cpp tinyxml2::tinyxml2)
target_include_directories(rsc_model PRIVATE ${urdfdom_INCLUDE_DIRS})
rsc_geometry_library(collision
  SOURCES src/collision.cpp src/mpr.cpp src/start_check.cpp src/fast_hull.cpp src/scene_sanity.cpp src/self_collision_sampling.cpp
  PUBLIC rsc::model
  PRIVATE fcl ccd Qhull::qhull_r)
rsc_geometry_library(surfaces
  SOURCES src/hull.cpp src/support.cpp
  PUBLIC rsc::core
  PRIVATE CGAL::CGAL)
rsc_geometry_library(raycast
  SOURCES src/rays.cpp
  PUBLIC rsc::core
  PRIVATE embree)
rsc_geometry_library(render
  SOURCES src/render.cpp
  PUBLIC rsc::model
  PRIVATE embree TBB::tbb PNG::PNG)

add_library(rsc_geometry INTERFACE)
add_library(rsc::geometry ALIAS rsc_geometry)
target_link_libraries(rsc_geometry INTERFACE rsc::core rsc::model rsc::collision rsc::surfaces rsc::raycast
                      rsc::render)

# Every source in src/ belongs to one library above.
file(GLOB RSC_GEOMETRY_SOURCES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
foreach(lib core model collision surfaces raycast render)
  get_target_property(srcs rsc_${lib} SOURCES)
  list(REMOVE_ITEM RSC_GEOMETRY_SOURCES ${srcs})
endforeach()
if(RSC_GEOMETRY_SOURCES)
  message(FATAL_ERROR "geometry/CMakeLists.txt: no library lists ${RSC_GEOMETRY_SOURCES}")
endif()
