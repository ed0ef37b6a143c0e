# rsc::cache — the cache file format: versioned, fingerprinted, checksummed,
# written atomically, loaded fast. Depends on rsc::model only (InputError,
# Pose, TriangleMesh); xxHash stays private to src/.
find_path(RSC_XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
find_library(RSC_XXHASH_LIBRARY NAMES xxhash REQUIRED)

file(GLOB RSC_CACHE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rsc_cache STATIC ${RSC_CACHE_SOURCES})
add_library(rsc::cache ALIAS rsc_cache)
target_include_directories(rsc_cache PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(rsc_cache PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${RSC_XXHASH_INCLUDE_DIR})
target_link_libraries(rsc_cache PUBLIC rsc::model PRIVATE ${RSC_XXHASH_LIBRARY})
