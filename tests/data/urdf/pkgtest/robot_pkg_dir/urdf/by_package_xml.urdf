<?xml version="1.0"?>
<robot name="by_package_xml">
  <link name="base">
    <collision>
      <geometry><mesh filename="package://rsc_test_robot/meshes/part.obj" scale="1 2 3"/></geometry>
    </collision>
  </link>
</robot>
