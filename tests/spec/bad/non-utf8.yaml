csgc: 1
robot: hrp2box
objects:
  cart:
    kind: cart
    pose: {xyz: [1.0, 0.0, 0.0]}
    size_m: [0.8, 0.5, 0.75]  # 0.8 m ± 1 cm
tasks:
  - name: push-cart
    object: cart
    primitives:
      - {type: push-pull, arms: dual}
    objective:
      move_by: {xyz: [1.5, 0.0, 0.0]}
