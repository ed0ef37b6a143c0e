<?xml version="1.0"?>
<!-- Link c hangs from both a and b: not a tree. -->
<robot name="two_parents">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="ja" type="fixed"><parent link="base"/><child link="a"/></joint>
  <joint name="jb" type="fixed"><parent link="base"/><child link="b"/></joint>
  <joint name="jc_from_a" type="fixed"><parent link="a"/><child link="c"/></joint>
  <joint name="jc_from_b" type="fixed"><parent link="b"/><child link="c"/></joint>
</robot>
