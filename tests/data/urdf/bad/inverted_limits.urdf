<?xml version="1.0"?>
<robot name="inverted_limits">
  <link name="base"/>
  <link name="tip"/>
  <joint name="backwards" type="prismatic">
    <parent link="base"/>
    <child link="tip"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.5" upper="-0.5" effort="1" velocity="1"/>
  </joint>
</robot>
