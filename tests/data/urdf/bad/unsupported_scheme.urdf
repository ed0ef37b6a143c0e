<?xml version="1.0"?>
<robot name="unsupported_scheme">
  <link name="base">
    <collision>
      <geometry><mesh filename="http://example.invalid/base.stl"/></geometry>
    </collision>
  </link>
</robot>
