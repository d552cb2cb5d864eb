csgc: 1
robot: hrp2box
objects:
  cart:
    kind: cart
tasks:
  - name: push-cart
    object: cart
    primitives:
      - {type: push-pull, arms: dual}
