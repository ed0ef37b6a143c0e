<?xml version="1.0"?>
<!-- A toy robot with known self-collision pairs (tests/geometry/test_self_collision.cpp):
     base, with 'disc' and 'stop' welded to it and 'flag' on a joint off the
     planning chain (held); the chain j1 (about z) -> hub, j2 (sliding along -x)
     -> piston, j3 (about z) -> paddle.
       Adjacent:     parent/child pairs (base-disc, base-stop, base-flag, base-hub,
                     hub-piston, piston-paddle), and disc-hub, stop-hub (MoveIt merges
                     fixed joints: disc and stop are the base's body)
       NeverMoving:  disc-stop (welded), disc-flag, stop-flag (held joint)
       Always:       disc-piston: the piston crosses the disc's rim once j2 > 1.3 cm
                     (of 1 m), whatever j1 (the disc is round)
       Default:      stop-paddle: at q = 0 the paddle reaches into the stop, rarely else
       Never:        the rest (the flag is 2 m away, the hub 1 m up, the base 1 m down) -->
<robot name="toy">
  <link name="base">
    <collision><origin xyz="0 0 -1"/><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
  </link>
  <link name="disc">
    <collision><geometry><cylinder radius="0.5" length="0.1"/></geometry></collision>
  </link>
  <joint name="disc_weld" type="fixed"><parent link="base"/><child link="disc"/></joint>
  <link name="stop">
    <collision><geometry><box size="0.1 0.1 0.2"/></geometry></collision>
  </link>
  <joint name="stop_weld" type="fixed"><parent link="base"/><child link="stop"/><origin xyz="0.9 0 0"/></joint>
  <link name="flag">
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="flag_joint" type="revolute">
    <parent link="base"/><child link="flag"/><origin xyz="-2 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="hub">
    <collision><origin xyz="0 0 1"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="hub"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <link name="piston">
    <collision><geometry><box size="0.04 0.04 0.4"/></geometry></collision>
  </link>
  <joint name="j2" type="prismatic">
    <parent link="hub"/><child link="piston"/><origin xyz="0.53 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="paddle">
    <collision><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.04 0.04"/></geometry></collision>
  </link>
  <joint name="j3" type="revolute">
    <parent link="piston"/><child link="paddle"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
</robot>
