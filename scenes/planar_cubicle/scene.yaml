# The paper's Fig. 7: a three-link planar arm must retrieve the goal box from a
# cubicle that is open towards the robot; five boxes stand in the way. Boxes
# rest 1 mm above the table; the arm moves in their plane (z = 0.03..0.07 m).
# Meshes: rsc-make-scene-meshes scenes --scene planar_cubicle
name: planar_cubicle
robot:
  urdf: robot/planar3.urdf
  base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
  start: [-1.2, 0.5, 0.5]
  end_effector: tool
  gripper_links: [link3, tool]
  approach: {axis: [1, 0, 0], length: 0.06, width: 0.03, height: 0.03}
static:
  - {name: table, mesh: meshes/table.stl, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - {name: cubicle, mesh: meshes/cubicle.stl, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
movable:
  - name: goal_box
    mesh: meshes/box.stl
    pose: {xyz: [0.950, 0.000, 0.051], rpy: [0, 0, 0.000]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
  - name: box1
    mesh: meshes/box.stl
    pose: {xyz: [0.640, 0.000, 0.051], rpy: [0, 0, 0.000]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
  - name: box2
    mesh: meshes/box.stl
    pose: {xyz: [0.450, 0.200, 0.051], rpy: [0, 0, 0.300]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
  - name: box3
    mesh: meshes/box.stl
    pose: {xyz: [0.450, -0.220, 0.051], rpy: [0, 0, -0.200]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
  - name: box4
    mesh: meshes/box.stl
    pose: {xyz: [-0.550, 0.450, 0.051], rpy: [0, 0, 0.500]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
  - name: box5
    mesh: meshes/box.stl
    pose: {xyz: [-0.600, -0.500, 0.051], rpy: [0, 0, 0.200]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
goal:
  object: goal_box
  pose: {xyz: [0.050, 0.750, 0.051], rpy: [0, 0, 1.5708]}
