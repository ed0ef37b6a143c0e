# The test suites (GoogleTest, pytest), each registered with CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

set(RSC_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(RSC_FIXTURES_DIR ${RSC_SOURCE_DIR}/../shared/fixtures)

# One GoogleTest executable per test_*.cpp, in folders that mirror the
# sources (geometry/, cache/, preprocess/, planner/, tools/) plus
# integration/ (whole programs and scenes); each folder's CMakeLists.txt
# registers its tests with rsc_test(NAME LABEL LIBRARIES...), naming the
# libraries the test exercises.
#
# Labels: unit (one library, in-process, seconds), integration (runs the
# programs or plans whole scenes), slow (plans many whole scenes: the longest
# integration tests), slurm (needs a cluster: tools/scripts/run-tests.sh runs them
# through tools/scripts/slurm-local.sh, after the rest). `ctest -L unit` is the
# fast loop.
set(RSC_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(RSC_REGISTERED_TESTS "" CACHE INTERNAL "")
function(rsc_test name label)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${RSC_TESTS_DIR})
  target_compile_definitions(${name} PRIVATE
    RSC_TEST_DATA_DIR="${RSC_TEST_DATA_DIR}"
    RSC_FIXTURES_DIR="${RSC_FIXTURES_DIR}"
    RSC_SCENES_DIR="${RSC_SOURCE_DIR}/scenes"
    RSC_BINARY_DIR="${CMAKE_BINARY_DIR}")
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  if(label STREQUAL "slurm" OR label STREQUAL "slow")
    set(timeout 900)
  elseif(label STREQUAL "integration")
    set(timeout 600)
  elseif(label STREQUAL "unit")
    set(timeout 300)
  else()
    message(FATAL_ERROR "rsc_test(${name}): label '${label}' is not unit, integration, slow or slurm")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout} LABELS ${label})
  set(RSC_REGISTERED_TESTS ${RSC_REGISTERED_TESTS} ${src} CACHE INTERNAL "")
endfunction()

foreach(folder geometry cache preprocess planner tools integration)
  add_subdirectory(${folder})
endforeach()

# Every test source is registered (a file left out would silently not run).
file(GLOB_RECURSE RSC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM RSC_TEST_SOURCES ${RSC_REGISTERED_TESTS})
if(RSC_TEST_SOURCES)
  message(FATAL_ERROR "tests: no rsc_test() registers ${RSC_TEST_SOURCES}")
endif()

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
target_sources(test_fuzz_regressions PRIVATE ${RSC_TESTS_DIR}/fuzz/fuzz_common.cpp ${RSC_TESTS_DIR}/fuzz/entry_geometry.cpp
               ${RSC_TESTS_DIR}/fuzz/entry_cache.cpp ${RSC_TESTS_DIR}/fuzz/entry_plan.cpp)
target_include_directories(test_fuzz_regressions PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
target_compile_definitions(test_fuzz_regressions PRIVATE RSC_FUZZ_SOURCE_DIR="${RSC_SOURCE_DIR}")
target_link_libraries(test_fuzz_regressions PRIVATE rsc::model rsc::cache rsc::plan)

if(RSC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
