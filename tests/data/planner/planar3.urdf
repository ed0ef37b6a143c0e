<?xml version="1.0"?>
<!-- Planar 3R arm for the IK tests: joints about z (j2's axis points down, so
     its angle counts the other way), links 0.4 / 0.3 / 0.2 m, the last one up
     to the fixed tool frame; the plane is at height 0.1. j3 is continuous. -->
<robot name="planar3_ik">
  <link name="base">
    <collision>
      <origin xyz="0 0 0.05"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="link1">
    <collision>
      <origin xyz="0.2 0 0"/>
      <geometry><box size="0.4 0.04 0.04"/></geometry>
    </collision>
  </link>
  <link name="link2">
    <collision>
      <origin xyz="0.15 0 0"/>
      <geometry><box size="0.3 0.04 0.04"/></geometry>
    </collision>
  </link>
  <link name="link3">
    <collision>
      <origin xyz="0.1 0 0"/>
      <geometry><box size="0.2 0.03 0.03"/></geometry>
    </collision>
  </link>
  <link name="tool"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="10" velocity="1.5"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.4 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.6" upper="2.6" effort="10" velocity="1.5"/>
  </joint>
  <joint name="j3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="0.2 0 0"/>
  </joint>
</robot>
