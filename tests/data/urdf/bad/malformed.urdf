<?xml version="1.0"?>
<robot name="malformed">
  <link name="base">
    <collision>
      <geometry><box size="1 1 1"/></geometry>
    </collision>
  </link>
  <link name="tip">
</robot>
