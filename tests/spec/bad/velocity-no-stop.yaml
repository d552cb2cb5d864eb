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
      - {type: push-pull, arms: dual}
    objective:
      velocity: {vx_mps: 0.18}
