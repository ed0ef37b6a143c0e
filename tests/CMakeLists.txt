# One GoogleTest executable per tests/test_*.cpp, each registered with CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

set(RSC_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(RSC_FIXTURES_DIR ${RSC_SOURCE_DIR}/../shared/fixtures)

# Each test links only what it tests: the libraries of the rsc headers it
# includes (and the third-party ones it includes itself).
set(RSC_HEADER_LIBS
  "geometry/(error|file_io|numeric_policy|cli_checks|pose|mesh|sampler)=rsc::core"
  "geometry/(robot|scene|srdf|allowed_collisions)=rsc::model"
  "geometry/(collision|collision_types|start_check|fast_hull|scene_sanity)=rsc::collision"
  "geometry/(hull|support)=rsc::surfaces"
  "geometry/rays=rsc::raycast"
  "geometry/render=rsc::render"
  "cache/[a-z_]+=rsc::cache"
  "preprocess/[a-z_]+=rsc::preprocess"
  "pipeline/[a-z_]+=rsc::pipeline"
  "planner/plan=rsc::plan"
  "planner/(ik|motion_planner|rsc|swept_volume|feasibility|search|planner|blocking_graph)=rsc::planner"
  "tools/validator=rsc::validator"
  "tools/view=rsc::view"
  "tools/(shapes|top_grasps)=rsc::shapes"
  "tools/crowd=rsc::crowd"
  "tools/bench[a-z_]*=rsc::bench")
set(RSC_THIRD_PARTY_LIBS "CLI=CLI11::CLI11" "CGAL=CGAL::CGAL" "fcl=fcl" "nlohmann=nlohmann_json::nlohmann_json" "yaml-cpp=yaml-cpp")
function(rsc_test_libraries src out)
  file(STRINGS ${src} includes REGEX "^#include [<\"]")
  set(libs rsc::core)
  foreach(entry ${RSC_HEADER_LIBS})
    string(REPLACE "=" ";" kv "${entry}")
    list(GET kv 0 pattern)
    list(GET kv 1 lib)
    if(includes MATCHES "#include \"rsc/${pattern}\\.h\"" AND TARGET ${lib})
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
  # The Slurm tests need a cluster: tools/run-tests.sh runs them (label slurm)
  # through tools/slurm-local.sh, after the rest.
  set(labels unit)
  if(name STREQUAL "test_slurm")
    set(labels slurm)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${labels})
endforeach()

# The Python module's tests (pytest from Debian's python3-pytest), one CTest
# test per test file.
if(TARGET _rsc)
  file(GLOB RSC_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(py ${RSC_PY_TESTS})
    get_filename_component(name ${py} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${RSC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${py})
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 900 LABELS python
      ENVIRONMENT "PYTHONPATH=${RSC_PYTHON_DIR};RSC_BINARY_DIR=${CMAKE_BINARY_DIR};RSC_SCENES_DIR=${RSC_SOURCE_DIR}/scenes;RSC_TEST_DATA_DIR=${RSC_TEST_DATA_DIR};RSC_SOURCE_DIR=${RSC_SOURCE_DIR}")
  endforeach()
endif()

# The fuzz targets' entries (tests/fuzz), replaying their kept crash inputs.
target_sources(test_fuzz_regressions PRIVATE fuzz/fuzz_common.cpp fuzz/entry_geometry.cpp
               fuzz/entry_cache.cpp fuzz/entry_plan.cpp)
target_include_directories(test_fuzz_regressions PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
target_compile_definitions(test_fuzz_regressions PRIVATE RSC_FUZZ_SOURCE_DIR="${RSC_SOURCE_DIR}")
target_link_libraries(test_fuzz_regressions PRIVATE rsc::model rsc::cache rsc::plan)

if(RSC_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
