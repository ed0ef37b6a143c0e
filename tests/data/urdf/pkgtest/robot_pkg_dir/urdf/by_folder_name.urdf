<?xml version="1.0"?>
<robot name="by_folder_name">
  <link name="base">
    <collision>
      <geometry><mesh filename="package://rsc_folder_pkg/meshes/part.obj"/></geometry>
    </collision>
  </link>
</robot>
