<?xml version="1.0"?>
<!-- Fixed-base PUMA 560 for the IK tests, written in standard-DH link frames
     (link i is DH frame i-1 rotated by theta_i; each joint origin is the
     previous link's Tz(d) Tx(a) Rx(alpha)), unlike the world-aligned frames of
     scenes/common/puma_mobile: the closed form must not depend on the
     convention. Corke's parameters and ranges; j6 continuous; the shoulder
     0.6718 m above the root (the standard pedestal); a tool 0.2 m beyond the
     wrist centre, turned 0.4 rad about its axis. No collision geometry. -->
<robot name="puma560_dh">
  <link name="base"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="link4"/>
  <link name="link5"/>
  <link name="link6"/>
  <link name="tool"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.6718" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792527" upper="2.792527" effort="10" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="3.926991" effort="10" velocity="1"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.926991" upper="0.785398" effort="10" velocity="1"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0203 0 0.15005" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.919862" upper="2.967060" effort="10" velocity="1"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.4318" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.745329" upper="1.745329" effort="10" velocity="1"/>
  </joint>
  <joint name="j6" type="continuous">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link6"/>
    <child link="tool"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.4"/>
  </joint>
</robot>
