<?xml version="1.0"?>
<robot name="malformed_package_uri">
  <link name="base">
    <collision>
      <geometry><mesh filename="package://only_a_name"/></geometry>
    </collision>
  </link>
</robot>
