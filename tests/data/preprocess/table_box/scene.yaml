# test_preprocess: one movable box on a box table whose top (1.2 x 0.8 m at
# z = 0.75) is turned by 0.5 rad about z; the box's centre of gravity is off
# its centre. Expect one support region of area 0.96 m^2 at height 0.75.
name: table_box
robot:
  urdf: ../robot/chain.urdf
  base_pose: {xyz: [-2, 0, 0], rpy: [0, 0, 0]}
  start: [0, 0, 0, 0]
  end_effector: tool
  gripper_links: [tool]
  approach: {axis: [1, 0, 0], length: 0.08, width: 0.04, height: 0.02}
static:
  - {name: table, mesh: ../meshes/table.obj, pose: {xyz: [0.3, -0.2, 0], rpy: [0, 0, 0.5]}}
movable:
  - name: box
    mesh: ../meshes/box.obj
    pose: {xyz: [0.3, -0.2, 0.791], rpy: [0, 0, 0.2]}
    cog: [0.02, -0.01, -0.01]
    grasps:
      - {xyz: [-0.05, 0, 0], rpy: [0, 0, 0]}
goal:
  object: box
  pose: {xyz: [0.5, -0.2, 0.791], rpy: [0, 0, 0]}
