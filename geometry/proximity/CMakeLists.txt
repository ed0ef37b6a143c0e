# rsc::proximity: collision and distance queries (FCL; libccd only in mpr.cpp, behind
# mpr.h), run-time hulls (Qhull).
find_package(Qhull REQUIRED)
rsc_library(proximity
  SOURCES collision.cpp start_check.cpp fast_hull.cpp scene_sanity.cpp self_collision_sampling.cpp mpr.cpp sphere_filter.cpp
  PUBLIC rsc::model
  PRIVATE fcl ccd Qhull::qhull_r)
