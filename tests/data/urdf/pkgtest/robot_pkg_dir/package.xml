<?xml version="1.0"?>
<package format="3">
  <!-- <name>not_this_one</name> -->
  <name>rsc_test_robot</name>
  <version>0.0.1</version>
  <description>package:// fixture whose folder name differs from its package name</description>
  <license>BSD</license>
</package>
