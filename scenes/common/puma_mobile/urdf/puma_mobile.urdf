<?xml version="1.0"?>
<!--
  8-DOF mobile PUMA 560 (issue 5, item 1).

  Planning chain: odom -base_x-> base_x_link -base_y-> base_link -j1-> link1
  -j2-> link2 -j3-> link3 -j4-> link4 -j5-> link5 -j6-> link6 (flange)
  -> gripper -> tool0; finger_l and finger_r are fixed to the gripper.

  Kinematics are the standard-DH PUMA 560 of Corke's Robotics Toolbox
  (alpha = [pi/2, 0, -pi/2, pi/2, -pi/2, 0], a2 = 0.4318, a3 = 0.0203,
  d3 = 0.15005, d4 = 0.4318), with the same zero and the same joint ranges
  (degrees: j1 +-160, j2 -45..225, j3 -225..45, j4 -110..170, j5 +-100,
  j6 +-266). Every link frame is parallel to base_link at q = 0, so joint
  axes carry the DH directions: z_0 = +z, z_1 = z_2 = z_4 = -y, z_3 = z_5 = +z.
  At q = 0 the upper arm points along +x, the forearm and the wrist point up.

  Heights (floor at z = 0): platform 0.6 x 0.6 x 0.35 m, pedestal adapter
  0.15 m, PUMA trunk 0.40 m: the shoulder (j2 axis) is at 0.90 m.
  Wrist centre at q = 0: (0.4521, -0.15005, 1.3318) in base_link. The flange
  is 0.056 m beyond the wrist centre; tool0, the grasp centre between the
  finger pads, 0.075 m beyond the flange (0.131 m from the wrist centre),
  +z is the approach direction (out of the gripper), +x the jaw opening.
  Fingers are fixed with an 0.08 m opening between their inner faces.
-->
<robot name="puma_mobile">
  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>
  <material name="cream"><color rgba="0.9 0.88 0.8 1"/></material>
  <material name="dark"><color rgba="0.2 0.2 0.2 1"/></material>

  <!-- Fixed frame the base drives in (the scene's base_pose places it). -->
  <link name="odom"/>

  <joint name="base_x" type="prismatic">
    <parent link="odom"/>
    <child link="base_x_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-4.0" upper="4.0" effort="1000" velocity="0.5"/>
  </joint>
  <link name="base_x_link"/>

  <joint name="base_y" type="prismatic">
    <parent link="base_x_link"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-4.0" upper="4.0" effort="1000" velocity="0.5"/>
  </joint>

  <!-- Mobile platform with the arm's pedestal adapter on top. -->
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.175" rpy="0 0 0"/>
      <geometry><box size="0.6 0.6 0.35"/></geometry>
      <material name="dark"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.425" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.15"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.175" rpy="0 0 0"/>
      <geometry><box size="0.6 0.6 0.35"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.425" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.15"/></geometry>
    </collision>
  </link>

  <!-- Waist: DH theta1 about z_0. -->
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792527" upper="2.792527" effort="97.6" velocity="1.5"/>
  </joint>
  <!-- Trunk with the shoulder housing on the upper arm's side. -->
  <link name="link1">
    <visual>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.4"/></geometry>
      <material name="cream"/>
    </visual>
    <visual>
      <origin xyz="0 -0.07 0.4" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.14"/></geometry>
      <material name="cream"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.4"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.07 0.4" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.14"/></geometry>
    </collision>
  </link>

  <!-- Shoulder: DH theta2 about z_1 = -y. -->
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.785398" upper="3.926991" effort="186.4" velocity="1.5"/>
  </joint>
  <!-- Upper arm (a2 = 0.4318) in the plane y = -0.2435, outside the trunk. -->
  <link name="link2">
    <visual>
      <origin xyz="0 -0.22 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="0.14"/></geometry>
      <material name="cream"/>
    </visual>
    <visual>
      <origin xyz="0.2159 -0.2435 0" rpy="0 0 0"/>
      <geometry><box size="0.4318 0.07 0.12"/></geometry>
      <material name="cream"/>
    </visual>
    <visual>
      <origin xyz="0.4318 -0.24 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.09"/></geometry>
      <material name="cream"/>
    </visual>
    <collision>
      <origin xyz="0 -0.22 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="0.14"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.2159 -0.2435 0" rpy="0 0 0"/>
      <geometry><box size="0.4318 0.07 0.12"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.4318 -0.24 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.09"/></geometry>
    </collision>
  </link>

  <!-- Elbow: DH theta3 about z_2 = -y. -->
  <joint name="j3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.926991" upper="0.785398" effort="89.4" velocity="1.5"/>
  </joint>
  <!-- Forearm in the plane y = -0.15005 (d3), its axis a3 = 0.0203 ahead of the elbow. -->
  <link name="link3">
    <visual>
      <origin xyz="0 -0.15005 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.09"/></geometry>
      <material name="cream"/>
    </visual>
    <visual>
      <origin xyz="0.0203 -0.15005 0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.34"/></geometry>
      <material name="cream"/>
    </visual>
    <collision>
      <origin xyz="0 -0.15005 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.09"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0203 -0.15005 0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.34"/></geometry>
    </collision>
  </link>

  <!-- Wrist roll: DH theta4 about z_3 = +z (the forearm axis); the frame sits
       where the wrist housing starts, 0.1518 below the wrist centre (d4 = 0.4318). -->
  <joint name="j4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0203 -0.15005 0.28" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.919862" upper="2.967060" effort="24.2" velocity="2.0"/>
  </joint>
  <link name="link4">
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
    </collision>
  </link>

  <!-- Wrist bend at the wrist centre: DH theta5 about z_4 = -y. -->
  <joint name="j5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.1518" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.745329" upper="1.745329" effort="20.1" velocity="2.0"/>
  </joint>
  <link name="link5">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.09"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.09"/></geometry>
    </collision>
  </link>

  <!-- Flange roll: DH theta6 about z_5 = +z, through the wrist centre. -->
  <joint name="j6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642576" upper="4.642576" effort="21.3" velocity="2.0"/>
  </joint>
  <link name="link6">
    <visual>
      <origin xyz="0 0 0.0375" rpy="0 0 0"/>
      <geometry><cylinder radius="0.031" length="0.037"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0375" rpy="0 0 0"/>
      <geometry><cylinder radius="0.031" length="0.037"/></geometry>
    </collision>
  </link>

  <!-- Parallel-jaw gripper on the flange (0.056 m from the wrist centre). -->
  <joint name="gripper_joint" type="fixed">
    <parent link="link6"/>
    <child link="gripper"/>
    <origin xyz="0 0 0.056" rpy="0 0 0"/>
  </joint>
  <link name="gripper">
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.13 0.05 0.04"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.13 0.05 0.04"/></geometry>
    </collision>
  </link>

  <!-- Grasp centre between the finger pads; first child, so it is also the
       default end effector. -->
  <joint name="tool0_joint" type="fixed">
    <parent link="gripper"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.075" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>

  <!-- Fingers from the palm face (z = 0.04) to the tips (z = 0.11); inner
       faces at x = +-0.04. -->
  <joint name="finger_l_joint" type="fixed">
    <parent link="gripper"/>
    <child link="finger_l"/>
    <origin xyz="0.0475 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="finger_l">
    <visual>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.015 0.025 0.07"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.015 0.025 0.07"/></geometry>
    </collision>
  </link>

  <joint name="finger_r_joint" type="fixed">
    <parent link="gripper"/>
    <child link="finger_r"/>
    <origin xyz="-0.0475 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="finger_r">
    <visual>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.015 0.025 0.07"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.015 0.025 0.07"/></geometry>
    </collision>
  </link>
</robot>
