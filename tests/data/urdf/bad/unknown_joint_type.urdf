<?xml version="1.0"?>
<robot name="unknown_joint_type">
  <link name="base"/>
  <link name="tip"/>
  <joint name="banana_joint" type="banana">
    <parent link="base"/>
    <child link="tip"/>
  </joint>
</robot>
