# rsc::raycast: Embree ray queries (grasp approach corridors).
rsc_geometry_library(raycast
  SOURCES rays.cpp
  PUBLIC rsc::mesh
  PRIVATE embree)
