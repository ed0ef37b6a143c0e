# Two boxes on the open table must trade places: box_a goes to box_b's pose
# and box_b to box_a's. Each stands on the other's goal, so no plan moves each
# box once (monotone planning fails, exit 3); a plan parks one box elsewhere
# on the table first and moves it again. Boxes rest exactly on the table
# (zero gap); the planar arm's plane is z = 0.05, the boxes' centres.
name: swap
robot:
  urdf: ../../../../scenes/planar_cubicle/robot/planar3.urdf
  start: [-1.2, 0.5, 0.5]
  end_effector: tool
  gripper_links: [link3, tool]
  approach: {axis: [1, 0, 0], length: 0.06, width: 0.03, height: 0.03}
static:
  - {name: table, mesh: ../../../../scenes/planar_cubicle/meshes/table.stl, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
movable:
  - name: box_a
    mesh: ../../../../scenes/planar_cubicle/meshes/box.stl
    pose: {xyz: [0.700, 0.000, 0.050], rpy: [0, 0, 0]}
    grasps:
      - {xyz: [-0.0600, 0.0000, 0.0], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, 0.0], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, 0.0], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, 0.0], rpy: [0, 0, -1.570796]}
  - name: box_b
    mesh: ../../../../scenes/planar_cubicle/meshes/box.stl
    pose: {xyz: [0.000, 0.700, 0.050], rpy: [0, 0, 1.5708]}
    grasps:
      - {xyz: [-0.0600, 0.0000, 0.0], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, 0.0], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, 0.0], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, 0.0], rpy: [0, 0, -1.570796]}
goals:
  - {object: box_a, pose: {xyz: [0.000, 0.700, 0.050], rpy: [0, 0, 1.5708]}}
  - {object: box_b, pose: {xyz: [0.700, 0.000, 0.050], rpy: [0, 0, 0]}}
