# rsc::preprocess — scene -> cache (support regions, placements, hulls, grasp
# approach flags), plus the rsc-preprocess application.
file(GLOB RSC_PREPROCESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rsc_preprocess STATIC ${RSC_PREPROCESS_SOURCES})
add_library(rsc::preprocess ALIAS rsc_preprocess)
target_include_directories(rsc_preprocess PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_preprocess PUBLIC rsc::geometry rsc::cache PRIVATE rsc::plan)

add_executable(rsc-preprocess app/rsc_preprocess.cpp)
target_link_libraries(rsc-preprocess PRIVATE rsc::preprocess CLI11::CLI11 nlohmann_json::nlohmann_json)

# The pipeline as a library (load or build the cache in-process): for the
# Python module and C++ programs that plan many times in one process.
add_library(rsc_pipeline STATIC pipeline/src/pipeline.cpp)
add_library(rsc::pipeline ALIAS rsc_pipeline)
target_include_directories(rsc_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/include)
target_link_libraries(rsc_pipeline PUBLIC rsc::preprocess rsc::cache)
