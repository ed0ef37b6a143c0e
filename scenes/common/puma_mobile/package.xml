<?xml version="1.0"?>
<package format="2">
  <name>puma_mobile</name>
  <version>0.1.0</version>
  <description>
    An 8-DOF mobile manipulator for the rsc scenes: a box platform on two
    prismatic joints (x, y) carrying a PUMA 560 arm with the standard PUMA 560
    kinematics (Corke and Armstrong-Helouvry 1994, standard DH: a2 = 0.4318,
    a3 = 0.0203, d3 = 0.15005, d4 = 0.4318) and a fixed parallel-jaw gripper.
    Collision geometry is made of primitives.
  </description>
  <maintainer email="rsc@example.org">rsc</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>urdf</exec_depend>
</package>
