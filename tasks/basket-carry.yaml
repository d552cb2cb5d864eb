# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# Lift a basket of unknown mass with both hands (dual-arm lift-up), carry it 1.5 m and
# put it on the cart. Rising is detected by the saturation of the object-environment
# reaction force; mass and COM are estimated once the basket is in the air.
# World frame: z up; the robot starts at the origin facing +x.
csgc: 1
robot: hrp2box

objects:
  basket:
    kind: basket
    pose: {xyz: [0.8, 0.0, 0.0], yaw_deg: 0}
    size_m: [0.4, 0.4, 0.25]
    handles: {spacing_m: 0.45, height_m: 0.25}
    sim: {mass_kg: 7.7, com_m: [0.03, 0.01, 0.10]}

  cart:
    kind: cart
    pose: {xyz: [0.8, -1.5, 0.0], yaw_deg: 90}
    size_m: [0.8, 0.5, 0.75]
    deck_height_m: 0.75
    sim: {mass_kg: 12.0, resistance_force_n: 7.5, resistance_moment_nm: 0.8}

tasks:
  - name: carry-basket
    object: basket
    primitives:
      - {type: lift-up, arms: dual}
    objective:
      place_on: {object: cart}
      speed_mps: 0.1
      time_limit_s: 120
