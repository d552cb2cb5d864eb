csgc: 1
robot: hrp2box
objects:
  cart:
    kind: cart
    pose: {xyz: [1.0, 0.0, 0.0]}
  basket:
    kind: basket
    pose: {xyz: [1.0, 1.0, 0.0]}
tasks:
  - name: carry-basket
    object: basket
    primitives:
      - {type: push-pull, arms: dual}
    objective:
      place_on: {object: cart}
