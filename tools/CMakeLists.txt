# Tools: scene generators, rsc-validate, rsc-bench, viewer export.
add_executable(rsc-make-scene-meshes src/make_scene_meshes.cpp)
target_link_libraries(rsc-make-scene-meshes PRIVATE rsc::geometry rsc::shapes CLI11::CLI11)

# The independent plan validator: a small library (for the tests) and its app.
add_library(rsc_validator STATIC src/validator.cpp)
add_library(rsc::validator ALIAS rsc_validator)
add_library(rsc::validate ALIAS rsc_validator)
target_include_directories(rsc_validator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_validator PUBLIC rsc::collision rsc::plan)

add_executable(rsc-validate src/rsc_validate.cpp)
target_link_libraries(rsc-validate PRIVATE rsc::validator CLI11::CLI11)

# Plan replay, rsc-view: one self-contained HTML file (three.js inlined) and
# PNG key frames (geometry/render.h). The page's script is
# tools/viewer/src/viewer.js bundled with three.js (npm, pinned by
# tools/viewer/package-lock.json, installed by tools/install-deps.sh) into one
# minified file by esbuild; rsc-view reads it when it writes a page.
set(RSC_VIEWER_DIR ${CMAKE_CURRENT_SOURCE_DIR}/viewer)
set(RSC_VIEWER_JS ${CMAKE_CURRENT_BINARY_DIR}/rsc-viewer.js)
add_custom_command(OUTPUT ${RSC_VIEWER_JS}
  COMMAND ${CMAKE_COMMAND} -DVIEWER_DIR=${RSC_VIEWER_DIR} -DOUT=${RSC_VIEWER_JS}
          -P ${RSC_VIEWER_DIR}/bundle.cmake
  DEPENDS ${RSC_VIEWER_DIR}/src/viewer.js ${RSC_VIEWER_DIR}/package-lock.json
          ${RSC_VIEWER_DIR}/bundle.cmake
  COMMENT "Bundling the rsc-view page script (three.js + tools/viewer/src/viewer.js)"
  VERBATIM)
add_custom_target(rsc-viewer-js ALL DEPENDS ${RSC_VIEWER_JS})

add_library(rsc_view STATIC src/view.cpp)
add_library(rsc::view ALIAS rsc_view)
target_include_directories(rsc_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_view PUBLIC rsc::geometry rsc::plan PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(rsc_view PRIVATE RSC_VIEWER_JS_DEFAULT="${RSC_VIEWER_JS}")
add_dependencies(rsc_view rsc-viewer-js)

add_executable(rsc-view src/rsc_view.cpp)
target_link_libraries(rsc-view PRIVATE rsc::view CLI11::CLI11)

# Procedural meshes of the shipped 3D scenes (gear, pulley, hammer, drill, fan,
# door, furniture) and their building blocks; CGAL stays inside shapes.cpp.
add_library(rsc_shapes STATIC src/shapes.cpp src/top_grasps.cpp)
add_library(rsc::shapes ALIAS rsc_shapes)
target_include_directories(rsc_shapes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_shapes PUBLIC rsc::geometry PRIVATE CGAL::CGAL)

# rsc-bench (issue 6): trials as independent rsc-plan / rsc-validate processes,
# the paper's Tables I and II beside ours, ablations and the scaling plot.
add_library(rsc_bench STATIC src/bench.cpp src/bench_slurm.cpp)
add_library(rsc::bench ALIAS rsc_bench)
target_include_directories(rsc_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The planner registry (planner:NAME modes) and the option table (the modes'
# rsc-plan flags) are rsc::planner's.
target_link_libraries(rsc_bench PUBLIC rsc::model rsc::plan PRIVATE rsc::planner nlohmann_json::nlohmann_json yaml-cpp)

add_executable(rsc-bench src/rsc_bench.cpp)
target_link_libraries(rsc-bench PRIVATE rsc::bench CLI11::CLI11)
# The trials run these; build them with rsc-bench.
add_dependencies(rsc-bench rsc-plan rsc-preprocess rsc-validate)

# The example planner of README "Adding a planner" (registered and run by
# tests/test_planner_registry.cpp), built so that it keeps compiling.
add_library(rsc_example_planner STATIC examples/stay_planner.cpp)
add_library(rsc::example_planner ALIAS rsc_example_planner)
target_include_directories(rsc_example_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/examples)
target_link_libraries(rsc_example_planner PUBLIC rsc::planner)

# Seeded clutter scenes for the scaling study (planar arm of scenes/planar_cubicle).
# Its crowd family (issue 25): the Panda on a table, a can in a crowd.
add_library(rsc_crowd STATIC src/crowd.cpp)
add_library(rsc::crowd ALIAS rsc_crowd)
target_include_directories(rsc_crowd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_crowd PUBLIC rsc::collision PRIVATE rsc::shapes)
add_executable(rsc-make-clutter src/make_clutter.cpp)
target_link_libraries(rsc-make-clutter PRIVATE rsc::geometry rsc::shapes rsc::crowd CLI11::CLI11)
target_compile_definitions(rsc-make-clutter PRIVATE
  RSC_PLANAR_URDF="${RSC_SOURCE_DIR}/scenes/planar_cubicle/robot/planar3.urdf"
  RSC_PANDA_DIR="${RSC_SOURCE_DIR}/scenes/common/panda_description")

# The Python module (issue 16); in sanitizer builds its tests preload the
# sanitizer runtimes into the uninstrumented interpreter.
if(RSC_PYTHON)
  add_subdirectory(python)
endif()

# rsc-bench --motion (issue 26): MotionBenchMaker problems through rsc's
# RRT-Connect and through plain OMPL RRT-Connect with an FCL checker of its own.
add_library(rsc_motion_bench STATIC src/motion_bench.cpp)
add_library(rsc::motion_bench ALIAS rsc_motion_bench)
target_include_directories(rsc_motion_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(rsc_motion_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(rsc_motion_bench PUBLIC rsc::model
  PRIVATE rsc::bench rsc::planner rsc::preprocess fcl ccd ${OMPL_LIBRARIES} nlohmann_json::nlohmann_json)
target_link_libraries(rsc-bench PRIVATE rsc::motion_bench)
target_compile_definitions(rsc-bench PRIVATE
  RSC_PANDA_URDF="${RSC_SOURCE_DIR}/scenes/common/panda_description/urdf/panda.urdf")
