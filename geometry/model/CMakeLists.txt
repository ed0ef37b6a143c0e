# rsc::model: robots (URDF, SRDF, kinematics) and scenes (YAML).
find_package(tinyxml2 REQUIRED)
rsc_library(model
  SOURCES robot.cpp robot_urdf.cpp reach.cpp scene.cpp srdf.cpp allowed_collisions.cpp moveit_scene.cpp
          self_collision.cpp
  PUBLIC rsc::mesh
  PRIVATE ${urdfdom_LIBRARIES} yaml-cpp tinyxml2::tinyxml2)
target_include_directories(rsc_model PRIVATE ${urdfdom_INCLUDE_DIRS})
