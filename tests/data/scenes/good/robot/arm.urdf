<?xml version="1.0"?>
<!-- Three planning joints (revolute z, revolute y, prismatic x) and a fixed tool
     with one finger; link1 uses a mesh so that the scene's input files include it. -->
<robot name="tiny_arm">
  <link name="base">
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.1"/></geometry>
    </collision>
  </link>
  <link name="link1">
    <collision>
      <geometry><mesh filename="link1.obj"/></geometry>
    </collision>
  </link>
  <link name="link2">
    <collision>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="link3">
    <collision>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.04 0.04"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <collision>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <link name="finger">
    <collision>
      <geometry><box size="0.04 0.01 0.01"/></geometry>
    </collision>
  </link>

  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="10" velocity="0.5"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="finger_joint" type="fixed">
    <parent link="tool"/>
    <child link="finger"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/>
  </joint>
</robot>
