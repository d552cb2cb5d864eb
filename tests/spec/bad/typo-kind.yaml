csgc: 1
robot: hrp2box
objects:
  basket:
    kind: bascket
    pose: {xyz: [1.0, 0.0, 0.0]}
tasks:
  - name: push-cart
    object: basket
    primitives:
      - {type: push-pull, arms: dual}
    objective:
      move_by: {xyz: [1.5, 0.0, 0.0]}
