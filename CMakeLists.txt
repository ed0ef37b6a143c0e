cmake_minimum_required(VERSION 3.22)
project(rsc VERSION 0.1.0 LANGUAGES CXX)

# Manipulation planning among movable obstacles (Stilman et al., ICRA 2007).
# Dependency rules live here and nowhere else:
#   geometry <- cache <- preprocess
#   geometry <- cache <- planner      (the planner never links preprocess)
#   everything <- tools, tests

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Debian's default Release flags are -O3; the project builds with -O2.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")

find_program(RSC_CCACHE ccache)
if(RSC_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${RSC_CCACHE})
endif()

option(RSC_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RSC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(RSC_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; tools/scripts/run-fuzzers.sh)" OFF)
option(RSC_PYTHON "Build the Python module rsc (pybind11)" ON)
# The sanitizer build has the module too: its tests run python3 with the
# compiler's libasan and libubsan preloaded (tests/CMakeLists.txt). The fuzzer
# build (clang, libFuzzer) has none.
if(RSC_FUZZ AND RSC_PYTHON)
  message(STATUS "Fuzzer build: the Python module is not built")
  set(RSC_PYTHON OFF)
endif()
if(RSC_PYTHON)
  # The static libraries go into the Python extension module too.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
option(RSC_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks (target: benchmarks)" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# tools/scripts/build.sh (and so the README's commands and CI) turns warnings into errors.
option(RSC_WERROR "Treat compiler warnings as errors" OFF)
if(RSC_WERROR)
  add_compile_options(-Werror)
endif()
if(RSC_SANITIZE)
  # vptr is off: CGAL's arrangement iterators (Boolean_set_operations_2) trip
  # UBSan's dynamic-type check on a downcast that is valid by construction.
  # GCC 12's -Wmaybe-uninitialized misfires on the sanitizers' instrumentation
  # (std::pair inside CGAL's Epic_converter, with -Werror a failed build): off here
  # only; the Release build keeps it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

if(RSC_FUZZ)
  # Coverage and sanitizers in every rsc library; the targets add the
  # libFuzzer main (tests/fuzz/CMakeLists.txt). vptr off as for RSC_SANITIZE.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- third-party packages (all from Debian 12) -------------------------------
# Eigen must be found in config mode before FCL (and before CGAL's modules can shadow it).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(CGAL REQUIRED)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS filesystem serialization system)
find_package(Threads REQUIRED)

set(RSC_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# rsc_library(NAME SOURCES a.cpp ... PUBLIC libs... PRIVATE libs...): the
# static library rsc::NAME of the current folder, from src/ (every source in
# src/ must be listed), with its headers in include/ (include/rsc/NAME/...).
function(rsc_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  list(TRANSFORM L_SOURCES PREPEND src/)
  add_library(rsc_${name} STATIC ${L_SOURCES})
  add_library(rsc::${name} ALIAS rsc_${name})
  target_include_directories(rsc_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(rsc_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  # Every source in src/ belongs to the library.
  file(GLOB all RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  list(REMOVE_ITEM all ${L_SOURCES})
  if(all)
    message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt: the library does not list ${all}")
  endif()
endfunction()

add_subdirectory(geometry)
add_subdirectory(cache)
add_subdirectory(preprocess)
add_subdirectory(planner)
add_subdirectory(tools)

if(RSC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RSC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
