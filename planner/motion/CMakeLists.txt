# rsc::motion: inverse kinematics, motion planning (OMPL RRT-Connect) and swept
# volumes over the collision world.
rsc_library(motion
  SOURCES ik.cpp ik_puma.cpp motion_planner.cpp swept_volume.cpp
  PUBLIC rsc::proximity rsc::cache
  PRIVATE ${OMPL_LIBRARIES} Boost::filesystem Boost::serialization Boost::system)
target_include_directories(rsc_motion SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
