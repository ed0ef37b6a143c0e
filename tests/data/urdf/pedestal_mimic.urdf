<?xml version="1.0"?>
<!-- A fixed base with a welded pedestal, a 2-joint arm (j1 about z, j2 about
     y), a wrist joint j3 that mimics j2 (0.5 * j2 + 0.1) on the way to the
     tool, a flap mimicking j1 (2 * j1 - 0.2) off the chain, a gripper slide
     with a mirrored finger (finger_b mimics slide: -1 * slide + 0.01), and a
     sensor panning off the chain on the pedestal. test_robot's mimic and
     movedByPlanning tests. -->
<robot name="pedestal_mimic">
  <link name="base"><collision><geometry><box size="0.4 0.4 0.1"/></geometry></collision></link>
  <link name="pedestal"><collision><geometry><cylinder radius="0.1" length="0.5"/></geometry></collision></link>
  <link name="sensor"><collision><geometry><sphere radius="0.03"/></geometry></collision></link>
  <link name="link1"><collision><geometry><box size="0.05 0.05 0.3"/></geometry></collision></link>
  <link name="flap"><collision><geometry><box size="0.1 0.01 0.05"/></geometry></collision></link>
  <link name="link2"><collision><geometry><box size="0.4 0.05 0.05"/></geometry></collision></link>
  <link name="link3"><collision><geometry><box size="0.2 0.04 0.04"/></geometry></collision></link>
  <link name="tool"/>
  <link name="finger_a"><collision><geometry><box size="0.01 0.01 0.04"/></geometry></collision></link>
  <link name="finger_b"><collision><geometry><box size="0.01 0.01 0.04"/></geometry></collision></link>
  <joint name="weld" type="fixed">
    <parent link="base"/><child link="pedestal"/><origin xyz="0 0 0.3"/>
  </joint>
  <joint name="pan" type="revolute">
    <parent link="pedestal"/><child link="sensor"/><origin xyz="0.15 0 0.2"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="pedestal"/><child link="link1"/><origin xyz="0 0 0.25"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="flap_joint" type="revolute">
    <parent link="link1"/><child link="flap"/><origin xyz="0.05 0 0.1"/>
    <axis xyz="1 0 0"/><limit lower="-7" upper="7" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="2" offset="-0.2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="link2"/><child link="link3"/><origin xyz="0.4 0 0"/>
    <axis xyz="0 0.6 0.8"/><limit lower="-2" upper="2" effort="1" velocity="1"/>
    <mimic joint="j2" multiplier="0.5" offset="0.1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/><child link="tool"/><origin xyz="0.2 0 0"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="link3"/><child link="finger_a"/><origin xyz="0.2 0 0"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/>
  </joint>
  <joint name="finger_b_joint" type="prismatic">
    <parent link="link3"/><child link="finger_b"/><origin xyz="0.2 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-0.04" upper="0.04" effort="1" velocity="1"/>
    <mimic joint="slide" multiplier="-1" offset="0.01"/>
  </joint>
</robot>
