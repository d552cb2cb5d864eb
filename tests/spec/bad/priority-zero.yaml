csgc: 1
robot: hrp2box
objects:
  shelf:
    kind: shelf
    pose: {xyz: [1.0, 0.0, 0.0]}
tasks:
  - name: move-shelf
    object: shelf
    primitives:
      - {type: push-pull, arms: dual, priority: 0}
      - {type: pivot, arms: dual, priority: 1}
    objective:
      pose: {xyz: [2.0, 1.0, 0.0], yaw_deg: 90}
