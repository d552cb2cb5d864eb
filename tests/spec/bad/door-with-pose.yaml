csgc: 1
robot: hrp2box
objects:
  door:
    kind: door
    pose: {xyz: [1.5, 0.0, 0.0]}
    max_open_deg: 90
tasks:
  - name: open-door
    object: door
    primitives:
      - {type: push-pull, arms: single, hand: right}
    objective:
      pose: {xyz: [1.5, 0.5, 0.0]}
