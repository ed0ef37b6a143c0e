<?xml version="1.0"?>
<robot name="missing_limits">
  <link name="base"/>
  <link name="tip"/>
  <joint name="unlimited" type="revolute">
    <parent link="base"/>
    <child link="tip"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
