<?xml version="1.0"?>
<robot name="planar_joint">
  <link name="base"/>
  <link name="tip"/>
  <joint name="slide_plane" type="planar">
    <parent link="base"/>
    <child link="tip"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
