# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# Push an empty cart 2.4 m forward with both hands (dual-arm push-pull), with a box on
# its way that the task's objects do not know: the `obstacle` fault puts a 0.3 m box
# (held fixed by the simulator) 0.35 m ahead of the cart's front face, off the cart's
# centre line. The robot notices the collision from its wrist forces (the push well above
# the estimated resistance, the cart not advancing), stops without letting go, estimates
# where the obstacle is from where the cart's front met it, re-plans the Objective Motion
# around it (back off, sidestep, pass it, back to the line) and goes on to the same goal
# in the same phase (paper Sec. V-C (b-1)).
# World frame: z up; the robot starts at the origin facing +x.
csgc: 1
robot: hrp2box

objects:
  cart:
    kind: cart
    pose: {xyz: [1.0, 0.0, 0.0], yaw_deg: 0}
    size_m: [0.8, 0.5, 0.75]
    handle_height_m: 0.9
    sim: {mass_kg: 12.0, resistance_force_n: 7.5, resistance_moment_nm: 0.8}

tasks:
  - name: push-cart-around
    object: cart
    primitives:
      - {type: push-pull, arms: dual}
    objective:
      move_by: {xyz: [2.4, 0.0, 0.0]}
      speed_mps: 0.1
      tolerance_m: 0.05
      time_limit_s: 120

faults:
  - {task: push-cart-around, phase: dbl-f-manip, at_s: 0.0, kind: obstacle,
     pose: {xyz: [1.9, 0.1, 0.0]}, size_m: [0.3, 0.3, 0.5]}
