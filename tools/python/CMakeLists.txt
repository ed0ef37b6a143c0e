# The Python module `rsc` (pybind11 from Debian's pybind11-dev): a package in
# BUILD/python/rsc (PYTHONPATH=BUILD/python). Built for Debian's python3
# (/usr/bin/python3, where python3-numpy is) unless Python_EXECUTABLE is given.
set(PYBIND11_FINDPYTHON ON)
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation or stripping (the static libraries are
# large; a thin link keeps the build short).
pybind11_add_module(_rsc MODULE NO_EXTRAS rsc_module.cpp)
target_link_libraries(_rsc PRIVATE rsc::pipeline rsc::planner rsc::validator rsc::view)
set(RSC_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "PYTHONPATH of the built rsc module")
set_target_properties(_rsc PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${RSC_PYTHON_DIR}/rsc)
configure_file(rsc/__init__.py ${RSC_PYTHON_DIR}/rsc/__init__.py COPYONLY)
set(RSC_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the Python the rsc module is built for")
