csgc: 1
robot: hrp2box
objects:
  cart:
    kind: cart
    pose: {xyz: [1.0, 0.0, 0.0]}
tasks:
  - name: push-cart
    object: cart
    primitives:
      - {type: pivot, arms: single, hand: left}
    objective:
      pose: {xyz: [2.0, 0.0, 0.0], yaw_deg: 45}
