# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# Push a heavy cart 0.6 m with the right hand alone (single-arm push-pull, priority 1);
# its resistance is more than one arm can hold: the arm's shoulder or elbow torque stays
# near its limit (robot.yaml joint_overload), the robot releases, steps back and switches
# to pushing with both hands (dual-arm push-pull, priority 2), which completes the push
# to the same goal. The summary lists the peak torque ratio of each primitive.
# World frame: z up; the robot starts at the origin facing +x.
csgc: 1
robot: hrp2box

objects:
  cart:
    kind: cart
    pose: {xyz: [1.0, 0.0, 0.0], yaw_deg: 0}
    size_m: [0.8, 0.5, 0.75]
    handle_height_m: 0.9
    sim: {mass_kg: 30.0, resistance_force_n: 65.0, resistance_moment_nm: 2.0}

tasks:
  - name: push-heavy-cart
    object: cart
    primitives:
      - {type: push-pull, arms: single, hand: right, priority: 1}
      - {type: push-pull, arms: dual, priority: 2}
    objective:
      move_by: {xyz: [0.6, 0.0, 0.0]}
      speed_mps: 0.1
      tolerance_m: 0.05
      time_limit_s: 150
