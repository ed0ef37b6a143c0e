# Validator fixture: a gantry (x, y, z, yaw, roll) over the planar_cubicle table
# (x -1..1.4, y -1.2..1.2, top at z = 0) carries a 10 cm box from above.
# tests/tools/test_validator.cpp writes valid and broken plans for it by hand.
name: gantry
robot:
  urdf: gantry.urdf
  start: [0, 0, 0.3, 0, 0]
  end_effector: tool
  gripper_links: [tool]
  approach: {axis: [0, 0, -1], length: 0.05, width: 0.04, height: 0.04}
static:
  - {name: table, mesh: ../../../../scenes/planar_cubicle/meshes/table.stl, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
movable:
  - name: box
    mesh: ../../../../scenes/planar_cubicle/meshes/box.stl
    pose: {xyz: [0.5, 0.0, 0.051], rpy: [0, 0, 0]}
    grasps:
      - {xyz: [0, 0, 0.08], rpy: [0, 0, 0]}
      - {xyz: [0, 0, 0.08], rpy: [0, 0, 1.570796]}
  - name: crate
    mesh: ../../../../scenes/planar_cubicle/meshes/box.stl
    pose: {xyz: [0.0, -0.6, 0.051], rpy: [0, 0, 0]}
    grasps:
      - {xyz: [0, 0, 0.08], rpy: [0, 0, 0]}
goal:
  object: box
  pose: {xyz: [-0.3, 0.5, 0.051], rpy: [0, 0, 0.5]}
