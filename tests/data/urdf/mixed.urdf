<?xml version="1.0"?>
<!-- A prismatic rail, a fixed mount turned 90 degrees about z, a continuous
     spin about z, a revolute elbow about y and a fixed tool; plus a side
     branch declared last whose name sorts first (document order must win).
     Tool position, with alpha = pi/2 + spin:
       (rail + 0.4 cos(elbow) cos(alpha), 0.1 + 0.4 cos(elbow) sin(alpha),
        0.55 - 0.4 sin(elbow)). -->
<robot name="mixed">
  <link name="world"/>
  <link name="cart">
    <collision>
      <geometry><box size="0.3 0.2 0.1"/></geometry>
    </collision>
  </link>
  <link name="mount">
    <visual>
      <geometry><box size="0.1 0.1 0.2"/></geometry>
    </visual>
  </link>
  <link name="rotor">
    <collision>
      <origin xyz="0 0 0.15"/>
      <geometry><cylinder radius="0.05" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="arm">
    <collision>
      <origin xyz="0.2 0 0"/>
      <geometry><mesh filename="meshes/unit_box.obj" scale="0.4 0.1 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.3 0 0"/>
      <geometry><mesh filename="file://meshes/unit_box.obj" scale="0.4 0.1 0.05"/></geometry>
    </collision>
  </link>
  <link name="tool"/>
  <link name="side">
    <collision>
      <geometry><mesh filename="meshes/unit_box.obj"/></geometry>
    </collision>
  </link>
  <joint name="rail" type="prismatic">
    <parent link="world"/>
    <child link="cart"/>
    <origin xyz="0 0 0.05"/>
    <axis xyz="2 0 0"/>
    <limit lower="-0.5" upper="1.0" effort="100" velocity="0.5"/>
  </joint>
  <joint name="mount_fixed" type="fixed">
    <parent link="cart"/>
    <child link="mount"/>
    <origin xyz="0 0 0.2" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="mount"/>
    <child link="rotor"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="3.0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="rotor"/>
    <child link="arm"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="1.0"/>
  </joint>
  <joint name="tool_fixed" type="fixed">
    <parent link="arm"/>
    <child link="tool"/>
    <origin xyz="0.4 0 0"/>
  </joint>
  <joint name="a_side_joint" type="revolute">
    <parent link="world"/>
    <child link="side"/>
    <origin xyz="0 1 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.2" upper="1.0" effort="10" velocity="1.0"/>
  </joint>
</robot>
