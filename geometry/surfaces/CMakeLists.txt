# rsc::surfaces: the offline stage's exact geometry (CGAL): hulls, support surfaces.
rsc_library(surfaces
  SOURCES hull.cpp support.cpp
  PUBLIC rsc::mesh
  PRIVATE CGAL::CGAL)
