# Tools: scene generators, rsc-validate, rsc-bench, viewer export.
add_executable(rsc-make-scene-meshes src/make_scene_meshes.cpp)
target_link_libraries(rsc-make-scene-meshes PRIVATE rsc::geometry rsc::shapes CLI11::CLI11)

# The independent plan validator: a small library (for the tests) and its app.
add_library(rsc_validator STATIC src/validator.cpp)
add_library(rsc::validator ALIAS rsc_validator)
target_include_directories(rsc_validator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_validator PUBLIC rsc::geometry rsc::planner)

add_executable(rsc-validate src/rsc_validate.cpp)
target_link_libraries(rsc-validate PRIVATE rsc::validator CLI11::CLI11)

# Procedural meshes of the shipped 3D scenes (gear, pulley, hammer, drill, fan,
# door, furniture) and their building blocks; CGAL stays inside shapes.cpp.
add_library(rsc_shapes STATIC src/shapes.cpp)
add_library(rsc::shapes ALIAS rsc_shapes)
target_include_directories(rsc_shapes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_shapes PUBLIC rsc::geometry PRIVATE CGAL::CGAL)
