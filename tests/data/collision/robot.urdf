<?xml version="1.0"?>
<!-- Test arm for test_collision: four planning joints, box / cylinder / mesh links,
     a two-shape base, and a tool with two fingers on fixed joints (the gripper).
     At q = 0 the arm points along +x at z = 0.4, clear of everything. -->
<robot name="collision_arm">
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.3 0.3 0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.1 0.1 0.125" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.05"/></geometry>
    </collision>
  </link>
  <link name="column">
    <collision>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="upper_arm">
    <collision>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.06 0.06"/></geometry>
    </collision>
  </link>
  <link name="forearm">
    <collision>
      <geometry><mesh filename="meshes/forearm.obj"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <collision>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.1 0.04"/></geometry>
    </collision>
  </link>
  <link name="finger_l">
    <collision>
      <geometry><box size="0.06 0.01 0.03"/></geometry>
    </collision>
  </link>
  <link name="finger_r">
    <collision>
      <geometry><box size="0.06 0.01 0.03"/></geometry>
    </collision>
  </link>

  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="column"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="column"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="10" velocity="1"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="forearm"/>
    <child link="tool"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="1"/>
  </joint>
  <joint name="finger_l_joint" type="fixed">
    <parent link="tool"/>
    <child link="finger_l"/>
    <origin xyz="0.07 0.04 0" rpy="0 0 0"/>
  </joint>
  <joint name="finger_r_joint" type="fixed">
    <parent link="tool"/>
    <child link="finger_r"/>
    <origin xyz="0.07 -0.04 0" rpy="0 0 0"/>
  </joint>
</robot>
