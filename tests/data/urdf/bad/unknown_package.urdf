<?xml version="1.0"?>
<robot name="unknown_package">
  <link name="base">
    <collision>
      <geometry><mesh filename="package://rsc_no_such_package_xyz/meshes/base.stl"/></geometry>
    </collision>
  </link>
</robot>
