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
      - {type: push-pull, arms: single}
    objective:
      move_by: {xyz: [1.5, 0.0, 0.0]}
  - name: push-cart
    object: cart
    colour: red
    primitives:
      - {type: push-pull, arms: dual}
    objective:
      hinge_deg: 45
faults:
  - {task: nothing, phase: x, kind: obstacle}
