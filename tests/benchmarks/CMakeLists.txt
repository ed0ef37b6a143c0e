# Google Benchmark micro-benchmarks of the kernels (STYLE.md, "Build and
# habits"): collision and motion checks, swept hulls, placement filtering
# against C_V, Embree ray bundles, the two placement samplers, and the offline
# stage per shipped scene with its cache load. Built by the `benchmarks`
# target; never registered with CTest (timings are not pass/fail).
find_package(benchmark REQUIRED)

file(GLOB RSC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rsc-benchmarks ${RSC_BENCH_SOURCES})
target_include_directories(rsc-benchmarks PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rsc-benchmarks PRIVATE
  RSC_SCENES_DIR="${RSC_SOURCE_DIR}/scenes"
  RSC_FIXTURES_DIR="${RSC_SOURCE_DIR}/../shared/fixtures")
target_link_libraries(rsc-benchmarks PRIVATE
  rsc::planner rsc::preprocess rsc::cache rsc::geometry rsc::motion_bench benchmark::benchmark)

add_custom_target(benchmarks DEPENDS rsc-benchmarks)
