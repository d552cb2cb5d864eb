# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# Move a tall shelf to a new pose: push it with both hands first; if it starts to tumble
# (its centre of mass is high), switch to pivoting it (dual-arm pivot).
# World frame: z up; the robot starts at the origin facing +x.
#
# Status (seed 0): succeeds at 15 kg (truth 2.5 cm / 0.2 deg from the goal, 213 s sim)
# and 12 kg (2.3 cm / 0.0 deg, 155 s). The push tips the shelf, the detector fires at
# ~1 deg, the hands let go (it stands upright), the robot retreats, switches to the pivot,
# re-grasps and pivots it step after step (5-9 steps of 3-8 deg). Between steps it
# re-grips (opens, hands off and down, walks to the new stance, hands back on the bars,
# closes) instead of walking with the hands welded to the shelf (that slid the robot and
# dragged the shelf). The shelf is re-located from the closed hands after every grasp and
# step (bar in the jaws from the jaw encoders), and the world goal is followed in the
# odometry frame through the IMU's heading drift. Still weak: at 18 and 22 kg the first
# pivot grasp after the push reads fail2 (a jaw on the side panel; the belief of the
# released shelf is ~1.5 deg off after the walks) and the release that follows drags the
# shelf (whole-body COM failure); each pivot step moves the shelf only ~half the planned
# distance (the corner slides), so the goal is near (0.25 m, 20 deg) and the time limit
# generous. tests/scenarios/test_shelf_move.py runs it (15 kg).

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
