# The independent plan validator: a small library (for the tests and the
# Python module) and its app, rsc-validate.
add_library(rsc_validator STATIC src/validator.cpp)
add_library(rsc::validator ALIAS rsc_validator)
target_include_directories(rsc_validator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_validator PUBLIC rsc::proximity rsc::plan)

add_executable(rsc-validate src/rsc_validate.cpp)
target_link_libraries(rsc-validate PRIVATE rsc::validator CLI11::CLI11)
