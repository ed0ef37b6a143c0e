# One GoogleTest executable per tests/test_*.cpp, each registered with CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

set(RSC_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(RSC_FIXTURES_DIR ${RSC_SOURCE_DIR}/../shared/fixtures)

# Every library target that exists so far.
set(RSC_TEST_LIBS rsc::geometry)
foreach(lib cache preprocess planner validator shapes view)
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
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# The fuzz targets' entries (tests/fuzz), replaying their kept crash inputs.
target_sources(test_fuzz_regressions PRIVATE fuzz/fuzz_common.cpp fuzz/entry_geometry.cpp
               fuzz/entry_cache.cpp fuzz/entry_plan.cpp)
target_include_directories(test_fuzz_regressions PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
target_compile_definitions(test_fuzz_regressions PRIVATE RSC_FUZZ_SOURCE_DIR="${RSC_SOURCE_DIR}")

if(RSC_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
