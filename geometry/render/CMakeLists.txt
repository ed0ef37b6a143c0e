# rsc::render: pictures of a scene (Embree rays, TBB, libpng).
find_package(PNG REQUIRED)
rsc_library(render
  SOURCES render.cpp
  PUBLIC rsc::model
  PRIVATE embree TBB::tbb PNG::PNG)
