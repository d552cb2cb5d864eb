csgc: 1
robot: hrp2box
objects:
  cart:
    kind: cart
    pose:
      xyz: 1.0
tasks:
  - name: push-cart
    object: cart
    primitives:
      - {type: push-pull, arms: dual}
    objective:
      move_by: {xyz: [1.5, 0.0, 0.0]}
