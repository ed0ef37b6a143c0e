# Minimal scene for test_scene: one table, two blocks, a three-joint arm.
name: tiny
robot:
  urdf: robot/arm.urdf
  base_pose: {xyz: [0, 0, 0.5], rpy: [0, 0, 1.5707963267948966]}
  start: [0.1, -0.2, 0.05]
  end_effector: tool
  gripper_links: [tool, finger]
  disable_collisions: [[base, link2]]
  approach: {axis: [2, 0, 0], length: 0.1, width: 0.05, height: 0.03}
static:
  - {name: table, mesh: meshes/table.obj, pose: {xyz: [1, 0, 0.4], rpy: [0, 0, 0]}}
movable:
  - name: block
    mesh: meshes/block.obj
    pose: {xyz: [0.9, 0.1, 0.45], rpy: [0.1, 0.2, 0.3]}
    grasps:
      - {xyz: [0.1, 0.05, 0.35], rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.1, 0.05, 0.35], quat: [1, 0, 0, 0]}
  - name: lid
    mesh: ./meshes/block.obj
    scale: [2, 1, 1]
    # quat is normalized: [0, 0, 1, 1] is a 90 degree yaw.
    pose: {xyz: [1.2, -0.1, 0.45], quat: [0, 0, 1, 1]}
    cog: [0.2, 0.05, 0.1]
    grasps: [{xyz: [0.2, 0.05, 0.2]}]
    motion:
      frame: {xyz: [0.4, 0, 0], rpy: [0, 0, 0]}
      free: [0, 0, 0, 0, 0, 1]
      lower: [0, 0, 0, 0, 0, -0.5]
      upper: [0, 0, 0, 0, 0, 1.6]
goal:
  object: block
  pose: {xyz: [1.1, 0.2, 0.45], rpy: [0, 0, 1.57]}
planner:
  padding: 0.01
  x-note: extension keys are skipped
preprocess:
  support: {normal_tolerance_deg: 5, enabled: true}
x-comment: keys starting with x- are user extensions
