# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# Lift a basket of unknown mass with both hands (dual-arm lift-up) from a stand, carry it
# to the cart and put it on the cart's deck. Rising is detected by the saturation of the
# object-environment reaction force; mass and COM are estimated once the basket is in
# the air and added to the robot's whole-body model for the walk.
# The basket starts on a stand (a second, heavy cart used as a table, deck at 0.8 m):
# hrp2box keeps its trunk upright while walking and reaches handles between about 0.85
# and 1.05 m; a basket on the floor is out of its reach.
# World frame: z up; the robot starts at the origin facing +x.
csgc: 1
robot: hrp2box

objects:
  basket:
    kind: basket
    pose: {xyz: [0.8, 0.0, 0.80], yaw_deg: 0}
    size_m: [0.3, 0.3, 0.25]
    handles: {spacing_m: 0.35, height_m: 0.25}
    sim: {mass_kg: 7.7, com_m: [0.03, 0.01, 0.10]}

  stand:
    kind: cart
    pose: {xyz: [1.03, 0.0, 0.0], yaw_deg: -90}
    size_m: [0.8, 0.5, 0.80]
    deck_height_m: 0.80
    sim: {mass_kg: 30.0, resistance_force_n: 30.0, resistance_moment_nm: 10.0}

  cart:
    kind: cart
    pose: {xyz: [1.05, -1.3, 0.0], yaw_deg: 90}
    size_m: [0.8, 0.5, 0.80]
    deck_height_m: 0.80
    sim: {mass_kg: 12.0, resistance_force_n: 7.5, resistance_moment_nm: 0.8}

tasks:
  - name: carry-basket
    object: basket
    primitives:
      - {type: lift-up, arms: dual}
    objective:
      place_on: {object: cart, offset_xyz: [0.0, 0.2, 0.0], yaw_deg: -90}
      speed_mps: 0.1
      time_limit_s: 120
