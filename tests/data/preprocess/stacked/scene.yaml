# test_preprocess: `top` rests on `bottom` (1 mm gap) on the table; `side`
# stands beside `bottom` on the table; `hover` is 5 cm above `side`, touching
# nothing; `offset` is at `top`'s height but beside it, over nothing.
name: stacked
robot:
  urdf: ../robot/chain.urdf
  base_pose: {xyz: [-2, 0, 0], rpy: [0, 0, 0]}
  start: [0, 0, 0, 0]
  end_effector: tool
  gripper_links: [tool]
static:
  - {name: table, mesh: ../meshes/table.obj, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
movable:
  - name: bottom
    mesh: ../meshes/box.obj
    pose: {xyz: [0, 0, 0.791], rpy: [0, 0, 0]}
    grasps:
      - {xyz: [-0.05, 0, 0], rpy: [0, 0, 0]}
  - name: top
    mesh: ../meshes/box.obj
    pose: {xyz: [0.01, 0.005, 0.872], rpy: [0, 0, 0.3]}
    grasps:
      - {xyz: [-0.05, 0, 0], rpy: [0, 0, 0]}
  - name: side
    mesh: ../meshes/box.obj
    pose: {xyz: [0.3, 0, 0.791], rpy: [0, 0, 0]}
    grasps:
      - {xyz: [-0.05, 0, 0], rpy: [0, 0, 0]}
  - name: hover
    mesh: ../meshes/box.obj
    pose: {xyz: [0.3, 0, 0.921], rpy: [0, 0, 0]}
    grasps:
      - {xyz: [-0.05, 0, 0], rpy: [0, 0, 0]}
  - name: offset
    mesh: ../meshes/box.obj
    pose: {xyz: [-0.3, 0, 0.872], rpy: [0, 0, 0]}
    grasps:
      - {xyz: [-0.05, 0, 0], rpy: [0, 0, 0]}
goal:
  object: top
  pose: {xyz: [0.3, 0.2, 0.791], rpy: [0, 0, 0]}
