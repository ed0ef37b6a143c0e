<?xml version="1.0"?>
<robot name="capsule_collision">
  <link name="base">
    <collision>
      <geometry><capsule radius="0.1" length="0.5"/></geometry>
    </collision>
  </link>
</robot>
