# rsc::geometry — meshes, poses, robot model and kinematics, scene, collision,
# support surfaces, hulls, samplers, ray queries. Third-party types stay in src/.
# libpng writes and reads the rendered pictures (render.cpp); tinyxml2 reads
# MoveIt SRDF files (srdf.cpp).
find_package(PNG REQUIRED)
find_package(tinyxml2 REQUIRED)
file(GLOB RSC_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rsc_geometry STATIC ${RSC_GEOMETRY_SOURCES})
add_library(rsc::geometry ALIAS rsc_geometry)
target_include_directories(rsc_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_geometry
  PUBLIC Eigen3::Eigen
  PRIVATE fcl assimp::assimp ${urdfdom_LIBRARIES} yaml-cpp spdlog::spdlog
          CGAL::CGAL embree TBB::tbb PNG::PNG ccd tinyxml2::tinyxml2)
target_include_directories(rsc_geometry PRIVATE ${urdfdom_INCLUDE_DIRS})
