<?xml version="1.0"?>
<robot name="unquoted">
  <link name="base"/>
  <link name=tip/>
</robot>
