<?xml version="1.0"?>
<!-- Small spatial chain for test_preprocess: revolute z, revolute y (tilted
     joint frame), prismatic x, continuous x, a fixed tool, and a sensor on a
     side branch (off the planning chain). Offset, rotated collision shapes so
     that lever-arm bounds are not trivially tight. -->
<robot name="chain">
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.1"/></geometry>
    </collision>
  </link>
  <link name="link1">
    <collision>
      <origin xyz="0.02 0 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="sensor">
    <collision>
      <origin xyz="0 0.03 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <link name="link2">
    <collision>
      <origin xyz="0.2 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.4 0.05 0.05"/></geometry>
    </collision>
  </link>
  <link name="link3">
    <collision>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.04 0.04"/></geometry>
    </collision>
  </link>
  <link name="link4">
    <collision>
      <origin xyz="0.05 0.02 0" rpy="0 0 0.3"/>
      <geometry><box size="0.1 0.08 0.03"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <collision>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.1 0.02"/></geometry>
    </collision>
  </link>

  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="10" velocity="1"/>
  </joint>
  <joint name="sensor_joint" type="fixed">
    <parent link="link1"/><child link="sensor"/>
    <origin xyz="0.05 0 0.2" rpy="0 0 0"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.3" rpy="0.2 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.15" effort="10" velocity="1"/>
  </joint>
  <joint name="j4" type="continuous">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link4"/><child link="tool"/>
    <origin xyz="0.12 0 0" rpy="0 0.1 0"/>
  </joint>
</robot>
