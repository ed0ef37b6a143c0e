# Scene for test_collision: the test arm, a non-convex static bench within reach
# and two movables (a cube and a wedge) floating where the arm can sweep through them.
name: collision_test
robot:
  urdf: robot.urdf
  base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
  start: [0, 0, 0, 0]
  end_effector: tool
  gripper_links: [tool, finger_l, finger_r]
  # The forearm can fold onto the base; this pair is skipped on purpose.
  disable_collisions: [[base_link, forearm]]
static:
  - {name: bench, mesh: meshes/bench.obj, pose: {xyz: [0.45, 0, 0], rpy: [0, 0, 0]}}
movable:
  - name: block
    mesh: meshes/block.obj
    pose: {xyz: [-0.3, 0.35, 0.25], rpy: [0.3, 0.2, 0.1]}
    grasps:
      - {xyz: [-0.075, 0, 0], rpy: [0, 0, 0]}
  - name: wedge
    mesh: meshes/wedge.obj
    pose: {xyz: [0.0, -0.45, 0.3], rpy: [0, 0.4, 0.7]}
    grasps:
      - {xyz: [0.03, 0, 0.02], rpy: [0, 0, 0]}
goal:
  object: block
  pose: {xyz: [-0.3, -0.35, 0.25], rpy: [0, 0, 0]}
