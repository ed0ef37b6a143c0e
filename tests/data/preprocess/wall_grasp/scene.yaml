# test_preprocess: a box on a table with a wall 5-7 cm behind its -x face.
# Grasp 0 approaches along +x from the wall side (the 8 cm corridor runs
# through the wall: blocked); grasp 1 approaches along -x from the open side
# (clear). A slider moves only along x of its frame, over [0, 0.2].
name: wall_grasp
robot:
  urdf: ../robot/chain.urdf
  base_pose: {xyz: [-2, 0, 0], rpy: [0, 0, 0]}
  start: [0, 0, 0, 0]
  end_effector: tool
  gripper_links: [tool]
  approach: {axis: [1, 0, 0], length: 0.08, width: 0.04, height: 0.02}
static:
  - {name: table, mesh: ../meshes/table.obj, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - {name: wall, mesh: ../meshes/wall.obj, pose: {xyz: [-0.11, 0, 0.75], rpy: [0, 0, 0]}}
movable:
  - name: box
    mesh: ../meshes/box.obj
    pose: {xyz: [0, 0, 0.791], rpy: [0, 0, 0]}
    grasps:
      - {xyz: [-0.05, 0, 0], rpy: [0, 0, 0]}
      - {xyz: [0.05, 0, 0], rpy: [0, 0, 3.141592653589793]}
  - name: slider
    mesh: ../meshes/box.obj
    pose: {xyz: [0.3, 0.25, 0.791], rpy: [0, 0, 0]}
    grasps:
      - {xyz: [0.05, 0, 0], rpy: [0, 0, 3.141592653589793]}
    motion:
      frame: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
      free: [1, 0, 0, 0, 0, 0]
      lower: [0, 0, 0, 0, 0, 0]
      upper: [0.2, 0, 0, 0, 0, 0]
goal:
  object: box
  pose: {xyz: [0.3, 0, 0.791], rpy: [0, 0, 0]}
