# The paper's Fig. 7: a three-link planar arm must retrieve the goal box from a
# cubicle that is open towards the robot; five boxes stand in the way.
# Objects rest 1 mm above the table (z of their lowest point = 0.001).
name: planar_cubicle
robot:
  urdf: robot/planar3.urdf
  base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
  start: [1.9, -1.2, -1.0]
  end_effector: tool
  gripper_links: [link3, tool]
  approach: {axis: [1, 0, 0], length: 0.06, width: 0.03, height: 0.03}
static:
  - {name: table, mesh: meshes/table.obj, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - {name: cubicle, mesh: meshes/cubicle.obj, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
movable:
  - name: goal_box
    mesh: meshes/box.obj
    pose: {xyz: [0.950, 0.000, 0.051], rpy: [0, 0, 0.000]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
  - name: box1
    mesh: meshes/box.obj
    pose: {xyz: [0.620, 0.000, 0.051], rpy: [0, 0, 0.000]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
  - name: box2
    mesh: meshes/box.obj
    pose: {xyz: [0.470, 0.190, 0.051], rpy: [0, 0, 0.300]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
  - name: box3
    mesh: meshes/box.obj
    pose: {xyz: [0.250, -0.220, 0.051], rpy: [0, 0, 0.000]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
  - name: box4
    mesh: meshes/box.obj
    pose: {xyz: [0.620, -0.170, 0.051], rpy: [0, 0, 0.000]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
  - name: box5
    mesh: meshes/box.obj
    pose: {xyz: [0.780, 0.270, 0.051], rpy: [0, 0, 0.000]}
    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}
      - {xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
      - {xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}
goal:
  object: goal_box
  pose: {xyz: [0.05, 0.75, 0.051], rpy: [0, 0, 1.5708]}
