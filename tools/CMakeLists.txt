# Tools: scene generators, rsc-validate, rsc-bench, viewer export.
add_executable(rsc-make-scene-meshes src/make_scene_meshes.cpp)
target_link_libraries(rsc-make-scene-meshes PRIVATE rsc::geometry CLI11::CLI11)
