# A box tumbled onto its side: refused, no primitive runs on a box yet (the tumble is
# out of hrp2box's reach, bench/tumble_reach.py).
csgc: 1
robot: hrp2box
objects:
  box:
    kind: box
    pose: {xyz: [0.75, 0.0, 0.0], yaw_deg: 0}
    size_m: [0.4, 0.4, 0.6]
    bar_height_m: 0.55
    sim: {mass_kg: 20.0, com_m: [0.0, 0.0, 0.3], friction: 0.6}
tasks:
  - name: tumble-box
    object: box
    primitives: [{type: tumble, arms: dual}]
    objective:
      pose: {xyz: [0.95, 0.0, 0.2], yaw_deg: 0}
      tolerance_m: 0.05
