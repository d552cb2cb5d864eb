csgc: 1
robot: hrp2box
objects: !!python/object/apply:os.system ["echo pwned"]
tasks:
  - name: push-cart
    object: cart
    primitives:
      - {type: push-pull, arms: dual}
    objective:
      move_by: {xyz: [1.5, 0.0, 0.0]}
