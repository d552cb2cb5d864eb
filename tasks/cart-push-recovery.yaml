# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# The cart push of cart-push.yaml with an error to recover from: 8 s into the push the
# left hand's grip is pried open (`grasp-slip` fault, simulator side). The robot notices
# it from its hand encoders (the fingers leave the success posture: `contact-lost`),
# stops walking, releases, and takes the recovery arcs of the graph: sep2-manip ->
# `retry` -> reach -> grasp again -> the push resumes to the same goal (move_by counts
# from where the first push started).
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
  - name: push-cart
    object: cart
    primitives:
      - {type: push-pull, arms: dual}
    objective:
      move_by: {xyz: [1.5, 0.0, 0.0]}
      speed_mps: 0.1
      tolerance_m: 0.05
      time_limit_s: 120

faults:
  - {task: push-cart, phase: dbl-f-manip, at_s: 8.0, kind: grasp-slip, hand: left}
