# rsc::proximity: collision and distance queries (FCL; libccd only in mpr.cpp, behind
# mpr.h), run-time hulls (Qhull).
find_package(Qhull REQUIRED)
find_path(RSC_XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
find_library(RSC_XXHASH_LIBRARY NAMES xxhash REQUIRED)
rsc_library(proximity
  SOURCES collision.cpp start_check.cpp fast_hull.cpp scene_sanity.cpp self_collision_sampling.cpp mpr.cpp sphere_filter.cpp surface_cover.cpp
          triangle_tree.cpp
  PUBLIC rsc::model
  PRIVATE fcl ccd Qhull::qhull_r ${RSC_XXHASH_LIBRARY})
target_include_directories(rsc_proximity PRIVATE ${RSC_XXHASH_INCLUDE_DIR})
