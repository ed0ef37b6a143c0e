<?xml version="1.0"?>
<robot name="bad_mesh">
  <link name="base">
    <collision>
      <geometry><mesh filename="not_a_mesh.stl"/></geometry>
    </collision>
  </link>
</robot>
