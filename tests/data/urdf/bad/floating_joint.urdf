<?xml version="1.0"?>
<robot name="floating_joint">
  <link name="base"/>
  <link name="tip"/>
  <!-- urdfdom accepts this type; rsc does not plan for it -->
  <joint name="free_joint" type="floating">
    <parent link="base"/>
    <child link="tip"/>
  </joint>
</robot>
