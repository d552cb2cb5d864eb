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
      - {type: push-pull, arms: dual, priority: 1}
      - {type: pivot, arms: dual, priority: 2}
    objective:
      velocity: {vx_mps: 0.18, distance_m: 3.0}
