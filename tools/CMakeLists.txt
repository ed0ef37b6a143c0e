# Tools, one folder each (scripts/ holds the shell entry points: install,
# build, tests, benchmarks, fuzzers, the local Slurm cluster):
#   validate/  rsc::validator, rsc-validate   the independent plan checker
#   view/      rsc::view, rsc-view             plan replay page and key frames
#   bench/     rsc::bench, rsc::motion_bench, rsc-bench
#   scenegen/  rsc::shapes, rsc::crowd, rsc-make-scene-meshes, rsc-make-clutter
#   python/    the Python module rsc (pybind11)
#   examples/  small programs and scripts that use the libraries (the example
#              planner of README "Adding a planner", sweep.py)
# Every program lands in BUILD/tools/ (scripts and tests find them there).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
foreach(area validate view scenegen bench examples)
  add_subdirectory(${area})
endforeach()
# In sanitizer builds the module's tests preload the sanitizer runtimes into
# the uninstrumented interpreter (tests/CMakeLists.txt).
if(RSC_PYTHON)
  add_subdirectory(python)
endif()
