# rsc::raycast: Embree ray queries (grasp approach corridors).
rsc_library(raycast
  SOURCES rays.cpp
  PUBLIC rsc::mesh
  PRIVATE embree)
