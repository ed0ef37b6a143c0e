# Scene generators: the procedural meshes of the shipped 3D scenes (gear,
# pulley, hammer, drill, fan, door, furniture; CGAL stays inside shapes.cpp),
# top-down grasps, rsc-make-scene-meshes, and the seeded clutter families of
# rsc-make-clutter (the planar arm of scenes/planar_cubicle; the crowd: the
# Panda on a table, a can in a crowd, issue 25).
add_library(rsc_shapes STATIC src/shapes.cpp src/top_grasps.cpp)
add_library(rsc::shapes ALIAS rsc_shapes)
target_include_directories(rsc_shapes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_shapes PUBLIC rsc::geometry PRIVATE CGAL::CGAL)

add_executable(rsc-make-scene-meshes src/make_scene_meshes.cpp)
target_link_libraries(rsc-make-scene-meshes PRIVATE rsc::geometry rsc::shapes CLI11::CLI11)

add_library(rsc_crowd STATIC src/crowd.cpp)
add_library(rsc::crowd ALIAS rsc_crowd)
target_include_directories(rsc_crowd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_crowd PUBLIC rsc::proximity PRIVATE rsc::shapes)
add_executable(rsc-make-clutter src/make_clutter.cpp)
target_link_libraries(rsc-make-clutter PRIVATE rsc::geometry rsc::shapes rsc::crowd CLI11::CLI11)
target_compile_definitions(rsc-make-clutter PRIVATE
  RSC_PLANAR_URDF="${RSC_SOURCE_DIR}/scenes/planar_cubicle/robot/planar3.urdf"
  RSC_PANDA_DIR="${RSC_SOURCE_DIR}/scenes/common/panda_description")
