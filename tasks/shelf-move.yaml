# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# Move a tall shelf to a new pose: push it with both hands first; if it starts to tumble
# (its centre of mass is high), switch to pivoting it (dual-arm pivot).
# World frame: z up; the robot starts at the origin facing +x.
#
# Status (seed 0, 15 kg): succeeds. The push tips the shelf, the detector fires at 1.0 deg,
# the hands let go (it stands upright), the robot retreats, switches to the pivot,
# re-grasps and pivots it step after step; between steps it re-grips (opens, hands off,
# walks to the new stance, hands back on the bars, closes) instead of walking with the
# hands welded to the shelf. The shelf is re-located from the closed hands after every
# grasp and step, and the goal is followed in the odometry frame through the IMU's
# heading drift. Measured: truth 2.2 cm / 0.04 deg from the goal, 9 steps, 210 s sim.
# tests/scenarios/test_shelf_move.py runs it.

csgc: 1
robot: hrp2box

objects:
  shelf:
    kind: shelf
    pose: {xyz: [1.0, 0.0, 0.0], yaw_deg: 0}
    size_m: [0.4, 0.8, 1.6]
    grasp_height_m: 1.0
    sim: {mass_kg: 15.0, friction: 0.6, com_m: [0.0, 0.0, 0.95]}

tasks:
  - name: move-shelf
    object: shelf
    primitives:
      - {type: push-pull, arms: dual, priority: 1}
      - {type: pivot, arms: dual, priority: 2}
    objective:
      pose: {xyz: [1.25, -0.04, 0.0], yaw_deg: 20}
      tolerance_m: 0.05
      tolerance_deg: 5
      time_limit_s: 240
