<?xml version="1.0"?>
<!-- a and b hang from each other (a loop with one parent each), apart from the root. -->
<robot name="joint_cycle">
  <link name="base"/>
  <link name="arm"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="j0" type="fixed"><parent link="base"/><child link="arm"/></joint>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>
</robot>
