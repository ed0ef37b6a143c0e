# One GoogleTest executable per tests/test_*.cpp, each registered with CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

set(RSC_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(RSC_FIXTURES_DIR ${RSC_SOURCE_DIR}/../shared/fixtures)

# Every library target that exists so far.
set(RSC_TEST_LIBS rsc::geometry)
foreach(lib cache preprocess pipeline planner validator shapes view)
  if(TARGET rsc_${lib})
    list(APPEND RSC_TEST_LIBS rsc::${lib})
  endif()
endforeach()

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
  # Tests may reach into third-party libraries to build independent references.
  target_link_libraries(${name} PRIVATE ${RSC_TEST_LIBS} GTest::gtest GTest::gtest_main
                        fcl assimp::assimp CGAL::CGAL embree yaml-cpp nlohmann_json::nlohmann_json)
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

if(RSC_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
