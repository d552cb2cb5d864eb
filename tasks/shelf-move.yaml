# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# Move a tall shelf to a new pose: push it with both hands first; if it starts to tumble
# (its centre of mass is high), switch to pivoting it (dual-arm pivot).
# World frame: z up; the robot starts at the origin facing +x.
#
# Status (seed 0, bench/run_tasks.py): succeeds at 12 / 15 / 18 / 22 kg (truth 1.7 / 1.5 /
# 1.6 / 3.2 cm from the goal, 0.4 / 1.7 / 2.2 / 1.9 deg; 152 / 100 / 103 / 108 s sim). The
# push tips the shelf, the detector fires at ~1 deg, the hands let go (it stands upright),
# the robot retreats, switches to the pivot, re-grasps and pivots it step after step.
# Between steps it re-grips (opens, hands off and down, walks to the new stance, hands
# back on the bars, closes) instead of walking with the hands welded to the shelf (that
# slid the robot and dragged the shelf); the re-grip follows the IMU's heading drift (the
# robot twists on its soles as the jaws open). The shelf is re-located from the closed
# hands after every grasp and step (bar in the jaws from the jaw encoders), and the world
# goal is followed in the odometry frame through the IMU's heading drift. The tilt axis is
# skewed 28 deg and the hands' heights follow the measured error, so both far corners
# clear the floor and each step moves about the planned distance. Still weak: turns come
# up 0.4-1.6 deg short (the next steps make it up); at 25 kg the far hand reaches its IK
# limit (4.0 cm from the goal). tests/scenarios/test_shelf_move.py runs it at 15, 18 and
# 22 kg.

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
      time_limit_s: 300
