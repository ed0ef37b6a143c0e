# One GoogleTest executable per tests/test_*.cpp, each registered with CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

set(RSC_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(RSC_FIXTURES_DIR ${RSC_SOURCE_DIR}/../shared/fixtures)

# Each test links only what it tests: the libraries of the rsc headers it
# includes (and the third-party ones it includes itself).
set(RSC_HEADER_LIBS
  "geometry/(error|file_io|numeric_policy|cli_checks|pose|mesh|sampler|sphere_cover)=rsc::core"
  "geometry/(robot|scene|srdf|allowed_collisions|moveit_scene)=rsc::model"
  "geometry/(collision|collision_types|start_check|fast_hull|scene_sanity|self_collision)=rsc::collision"
  "geometry/(hull|support)=rsc::surfaces"
  "geometry/rays=rsc::raycast"
  "geometry/render=rsc::render"
  "cache/[a-z_]+=rsc::cache"
  "preprocess/[a-z_]+=rsc::preprocess"
  "pipeline/[a-z_]+=rsc::pipeline"
  "planner/(plan|option_table)=rsc::plan"
  "planner/(ik|motion_planner|rsc|swept_volume|feasibility|search|planner|blocking_graph|options)=rsc::planner"
  "tools/validator=rsc::validator"
  "tools/view=rsc::view"
  "tools/(shapes|top_grasps)=rsc::shapes"
  "tools/crowd=rsc::crowd"
  "tools/bench[a-z_]*=rsc::bench"
  "tools/motion_bench=rsc::motion_bench")
set(RSC_THIRD_PARTY_LIBS "CLI=CLI11::CLI11" "CGAL=CGAL::CGAL" "fcl=fcl" "nlohmann=nlohmann_json::nlohmann_json" "yaml-cpp=yaml-cpp")
function(rsc_test_libraries src out)
  file(STRINGS ${src} includes REGEX "^#include [<\"]")
  set(libs rsc::core)
  foreach(entry ${RSC_HEADER_LIBS})
    string(REPLACE "=" ";" kv "${entry}")
    list(GET kv 0 pattern)
    list(GET kv 1 lib)
    if(includes MATCHES "#include \"rsc/${pattern}\\.h\"")
      list(APPEND libs ${lib})
    endif()
  endforeach()
  foreach(entry ${RSC_THIRD_PARTY_LIBS})
    string(REPLACE "=" ";" kv "${entry}")
    list(GET kv 0 dir)
    list(GET kv 1 lib)
    if(includes MATCHES "#include <${dir}/")
      list(APPEND libs ${lib})
    endif()
  endforeach()
  if(includes MATCHES "#include <console_bridge/")
    list(APPEND libs ${urdfdom_LIBRARIES})
  endif()
  set(${out} ${libs} PARENT_SCOPE)
endfunction()

set(RSC_SLURM_TESTS test_slurm)
set(RSC_SLOW_TESTS test_scenes3d test_real_scene test_robot_scenes)
set(RSC_INTEGRATION_TESTS test_bench test_cli test_hostile_inputs test_pipeline test_scene_sanity
    test_start_check test_view test_preview_frames test_rsc test_panda_grasp test_ik_puma)

file(GLOB RSC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${RSC_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    RSC_TEST_DATA_DIR="${RSC_TEST_DATA_DIR}"
    RSC_FIXTURES_DIR="${RSC_FIXTURES_DIR}"
    RSC_SCENES_DIR="${RSC_SOURCE_DIR}/scenes"
    RSC_BINARY_DIR="${CMAKE_BINARY_DIR}")
  rsc_test_libraries(${src} libs)
  target_link_libraries(${name} PRIVATE ${libs} GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  # Labels: unit (one library, in-process, seconds), integration (runs the
  # programs or plans whole scenes), slow (plans many whole scenes: the
  # longest integration tests), slurm (needs a cluster: tools/run-tests.sh runs them through
  # tools/slurm-local.sh, after the rest). `ctest -L unit` is the fast loop.
  if(name IN_LIST RSC_SLURM_TESTS)
    set(labels slurm)
    set(timeout 900)
  elseif(name IN_LIST RSC_SLOW_TESTS)
    set(labels slow)
    set(timeout 900)
  elseif(name IN_LIST RSC_INTEGRATION_TESTS)
    set(labels integration)
    set(timeout 600)
  else()
    set(labels unit)
    set(timeout 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout} LABELS ${labels})
endforeach()

# The Python module's tests (pytest from Debian's python3-pytest), one CTest
# test per test file.
if(RSC_PYTHON)
  # Sanitizer build: the instrumented module loads into an uninstrumented
  # python3 only with the runtimes preloaded; the interpreter's own
  # allocations at exit are not ours to report (detect_leaks=0).
  set(RSC_PY_SANITIZER_ENV "")
  if(RSC_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE rsc_libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
                    OUTPUT_VARIABLE rsc_libubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT IS_ABSOLUTE "${rsc_libasan}" OR NOT IS_ABSOLUTE "${rsc_libubsan}")
      message(FATAL_ERROR "RSC_SANITIZE: ${CMAKE_CXX_COMPILER} names no libasan.so / libubsan.so to preload "
                        "into python3 for the Python tests (configure with -DRSC_PYTHON=OFF to build without them)")
    endif()
    get_filename_component(rsc_libasan ${rsc_libasan} REALPATH)
    get_filename_component(rsc_libubsan ${rsc_libubsan} REALPATH)
    set(RSC_PY_SANITIZER_ENV "LD_PRELOAD=${rsc_libasan}:${rsc_libubsan};ASAN_OPTIONS=detect_leaks=0:abort_on_error=0;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1;RSC_SANITIZED=1")
  endif()
  file(GLOB RSC_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(py ${RSC_PY_TESTS})
    get_filename_component(name ${py} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${RSC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${py})
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 900 LABELS "integration;python"
      ENVIRONMENT "PYTHONPATH=${RSC_PYTHON_DIR};RSC_BINARY_DIR=${CMAKE_BINARY_DIR};RSC_SCENES_DIR=${RSC_SOURCE_DIR}/scenes;RSC_TEST_DATA_DIR=${RSC_TEST_DATA_DIR};RSC_SOURCE_DIR=${RSC_SOURCE_DIR};${RSC_PY_SANITIZER_ENV}")
  endforeach()
endif()

# The fuzz targets' entries (tests/fuzz), replaying their kept crash inputs.
target_sources(test_fuzz_regressions PRIVATE fuzz/fuzz_common.cpp fuzz/entry_geometry.cpp
               fuzz/entry_cache.cpp fuzz/entry_plan.cpp)
target_include_directories(test_fuzz_regressions PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
target_compile_definitions(test_fuzz_regressions PRIVATE RSC_FUZZ_SOURCE_DIR="${RSC_SOURCE_DIR}")
target_link_libraries(test_fuzz_regressions PRIVATE rsc::model rsc::cache rsc::plan)

if(RSC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
