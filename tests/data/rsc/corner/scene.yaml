# The straight line from the start to the nearest grasp rounds a corner of the
# box: it touches the box near another of its grasps, which only the union of
# the four grasps' touch allowances permits. PlanGrasp must plan again for the
# grasp it reached, with that grasp's allowance alone.
name: corner
robot:
  urdf: ../../../../scenes/planar_cubicle/robot/planar3.urdf
  start: [-1.2, 0.5, 0.5]
  end_effector: tool
  gripper_links: [link3, tool]
  approach: {axis: [1, 0, 0], length: 0.06, width: 0.03, height: 0.03}
static:
  - {name: table, mesh: ../../../../scenes/planar_cubicle/meshes/table.stl, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
movable:
  - name: goal_box
    mesh: ../../../../scenes/planar_cubicle/meshes/box.stl
    pose: {xyz: [-0.550, 0.450, 0.051], rpy: [0, 0, 0.500]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
goal:
  object: goal_box
  pose: {xyz: [0.050, 0.750, 0.051], rpy: [0, 0, 1.5708]}
