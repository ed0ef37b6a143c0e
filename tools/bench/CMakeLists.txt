# rsc-bench (issue 6): trials as independent rsc-plan / rsc-validate processes,
# the paper's Tables I and II beside ours, ablations, the scaling plot, Slurm
# sweeps; and --motion (issue 26): MotionBenchMaker problems through rsc's
# RRT-Connect and through plain OMPL RRT-Connect with an FCL checker of its own.
add_library(rsc_bench STATIC src/bench.cpp src/bench_slurm.cpp)
add_library(rsc::bench ALIAS rsc_bench)
target_include_directories(rsc_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The planner registry (planner:NAME modes) and the option table (the modes'
# rsc-plan flags) are rsc::planner's.
target_link_libraries(rsc_bench PUBLIC rsc::model rsc::plan PRIVATE rsc::planner nlohmann_json::nlohmann_json yaml-cpp)

add_library(rsc_motion_bench STATIC src/motion_bench.cpp)
add_library(rsc::motion_bench ALIAS rsc_motion_bench)
target_include_directories(rsc_motion_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(rsc_motion_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(rsc_motion_bench PUBLIC rsc::model
  PRIVATE rsc::bench rsc::planner rsc::preprocess fcl ccd ${OMPL_LIBRARIES} nlohmann_json::nlohmann_json)

add_executable(rsc-bench src/rsc_bench.cpp)
target_link_libraries(rsc-bench PRIVATE rsc::bench rsc::motion_bench CLI11::CLI11)
target_compile_definitions(rsc-bench PRIVATE
  RSC_PANDA_URDF="${RSC_SOURCE_DIR}/scenes/common/panda_description/urdf/panda.urdf")
# The trials run these; build them with rsc-bench.
add_dependencies(rsc-bench rsc-plan rsc-preprocess rsc-validate)

# rsc-sphere-check (issue 26, point 3): the sphere filter against the exact
# check on random states of scenes; the library is the ctest's too.
add_library(rsc_sphere_check STATIC src/sphere_check.cpp)
add_library(rsc::sphere_check ALIAS rsc_sphere_check)
target_include_directories(rsc_sphere_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_sphere_check PUBLIC rsc::model PRIVATE rsc::proximity)
add_executable(rsc-sphere-check app/rsc_sphere_check.cpp)
target_link_libraries(rsc-sphere-check PRIVATE rsc::sphere_check rsc::model CLI11::CLI11)
