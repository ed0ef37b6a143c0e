<?xml version="1.0"?>
<!-- base -> a -> b -> a: a has two parent joints. -->
<robot name="root_cycle">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="j0" type="fixed"><parent link="base"/><child link="a"/></joint>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>
</robot>
