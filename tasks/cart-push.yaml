# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# Push an empty cart 1.5 m forward with both hands (dual-arm push-pull); the robot
# estimates the cart's resistance force and moment while pushing.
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
      time_limit_s: 60
