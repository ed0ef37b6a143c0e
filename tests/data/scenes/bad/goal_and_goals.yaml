# both goal (one) and goals (a list)
robot:
  urdf: ../good/robot/arm.urdf
  start: [0.1, -0.2, 0.05]
  end_effector: tool
  disable_collisions: [[base, link2]]
static:
  - {name: table, mesh: ../good/meshes/table.obj, pose: {xyz: [1, 0, 0.4]}}
movable:
  - name: block
    mesh: ../good/meshes/block.obj
    pose: {xyz: [0.9, 0.1, 0.45], rpy: [0, 0, 0]}
    grasps:
      - {xyz: [0.1, 0.05, 0.35], rpy: [3.14159, 0, 0]}
  - name: box
    mesh: ../good/meshes/block.obj
    pose: {xyz: [1.2, -0.1, 0.45], quat: [0, 0, 0, 1]}
    grasps: [{xyz: [0.1, 0.05, 0.35]}]
goal:
  object: block
  pose: {xyz: [1.1, 0.2, 0.45], rpy: [0, 0, 1.57]}
goals:
  - {object: box, pose: {xyz: [1.0, 0.3, 0.45]}}
