<?xml version="1.0"?>
<robot name="spherical_joint">
  <link name="base"/>
  <link name="tip"/>
  <joint name="ball_joint" type="spherical">
    <parent link="base"/>
    <child link="tip"/>
  </joint>
</robot>
