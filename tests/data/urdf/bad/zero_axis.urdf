<?xml version="1.0"?>
<robot name="zero_axis">
  <link name="base"/>
  <link name="tip"/>
  <joint name="no_axis" type="continuous">
    <parent link="base"/>
    <child link="tip"/>
    <axis xyz="0 0 0"/>
  </joint>
</robot>
