# rsc::mesh: triangle meshes and what the run-time stages ask of offline
# results (support regions, hulls) without CGAL.
rsc_library(mesh
  SOURCES mesh.cpp mesh_io.cpp sampler.cpp support_region.cpp hull_queries.cpp sphere_cover.cpp
  PUBLIC rsc::common
  PRIVATE assimp::assimp)
