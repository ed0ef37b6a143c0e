<?xml version="1.0"?>
<robot name="two_roots">
  <link name="a"/>
  <link name="b"/>
</robot>
