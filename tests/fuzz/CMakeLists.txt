# libFuzzer targets (issue #18): one per loader, each linking only what its
# loader needs. Configured with -DRSC_FUZZ=ON and clang (tools/scripts/run-fuzzers.sh
# builds them in build-fuzz); every rsc library is then compiled with
# -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt).
# Seed corpora are copied from tests/data and scenes/ at configure time into
# ${CMAKE_BINARY_DIR}/fuzz-corpus/<target>/seeds; fuzz_cache and fuzz_plan
# write theirs (tests/data has no such files).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RSC_FUZZ=ON needs clang (configure with CXX=clang++): libFuzzer comes with it")
endif()

add_library(rsc_fuzz_common STATIC fuzz_common.cpp)
target_compile_definitions(rsc_fuzz_common PUBLIC RSC_FUZZ_SOURCE_DIR="${RSC_SOURCE_DIR}")
target_include_directories(rsc_fuzz_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rsc_fuzz_common PUBLIC rsc::common)  # InputError

# rsc_fuzz_target(NAME ENTRY [SEED fn] SOURCES ... LIBS ...)
function(rsc_fuzz_target name entry)
  cmake_parse_arguments(F "" "SEED" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} fuzz_target.cpp ${F_SOURCES})
  target_compile_definitions(${name} PRIVATE RSC_FUZZ_ENTRY=${entry})
  if(F_SEED)
    target_compile_definitions(${name} PRIVATE RSC_FUZZ_SEED=${F_SEED})
  endif()
  target_link_libraries(${name} PRIVATE rsc_fuzz_common ${F_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY RSC_FUZZ_TARGETS ${name})
endfunction()

rsc_fuzz_target(fuzz_scene fuzzScene SOURCES entry_geometry.cpp LIBS rsc::model)
rsc_fuzz_target(fuzz_urdf fuzzUrdf SOURCES entry_geometry.cpp LIBS rsc::model)
rsc_fuzz_target(fuzz_mesh fuzzMesh SOURCES entry_geometry.cpp LIBS rsc::model)
rsc_fuzz_target(fuzz_cache fuzzCache SEED writeCacheSeed SOURCES entry_cache.cpp LIBS rsc::cache)
# The plan reader is one file of the planner; compiled here so that the fuzz
# build does not build the search and OMPL for it.
rsc_fuzz_target(fuzz_plan fuzzPlan SEED writePlanSeed SOURCES entry_plan.cpp LIBS rsc::plan)

get_property(targets GLOBAL PROPERTY RSC_FUZZ_TARGETS)
add_custom_target(fuzzers DEPENDS ${targets})

# Seed corpora: each file under its path with '/' as '_' (many are scene.yaml).
function(rsc_fuzz_seeds target)
  set(dir ${CMAKE_BINARY_DIR}/fuzz-corpus/${target}/seeds)
  file(REMOVE_RECURSE ${dir})
  file(MAKE_DIRECTORY ${dir})
  foreach(f ${ARGN})
    file(SIZE ${f} size)
    if(size GREATER 65536)
      continue()  # beyond the fuzzers' -max_len; large meshes slow every execution
    endif()
    file(RELATIVE_PATH rel ${RSC_SOURCE_DIR} ${f})
    string(REPLACE "/" "_" flat ${rel})
    configure_file(${f} ${dir}/${flat} COPYONLY)
  endforeach()
endfunction()
file(GLOB_RECURSE scene_seeds ${RSC_SOURCE_DIR}/tests/data/scene.yaml ${RSC_SOURCE_DIR}/tests/data/*.yaml
     ${RSC_SOURCE_DIR}/scenes/*.yaml)
file(GLOB_RECURSE urdf_seeds ${RSC_SOURCE_DIR}/tests/data/*.urdf ${RSC_SOURCE_DIR}/scenes/*.urdf)
file(GLOB_RECURSE mesh_seeds ${RSC_SOURCE_DIR}/tests/data/*.stl ${RSC_SOURCE_DIR}/tests/data/*.STL
     ${RSC_SOURCE_DIR}/tests/data/*.obj ${RSC_SOURCE_DIR}/tests/data/*.ply ${RSC_SOURCE_DIR}/scenes/*.stl
     ${RSC_SOURCE_DIR}/scenes/*.obj)
file(GLOB_RECURSE plan_seeds ${RSC_SOURCE_DIR}/tests/data/*.json)
rsc_fuzz_seeds(fuzz_scene ${scene_seeds})
rsc_fuzz_seeds(fuzz_urdf ${urdf_seeds})
rsc_fuzz_seeds(fuzz_mesh ${mesh_seeds})
rsc_fuzz_seeds(fuzz_cache)
rsc_fuzz_seeds(fuzz_plan ${plan_seeds})
