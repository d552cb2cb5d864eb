# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# Move a tall shelf to a new pose: push it with both hands first; if it starts to tumble
# (its centre of mass is high), switch to pivoting it (dual-arm pivot).
# World frame: z up; the robot starts at the origin facing +x.
#
# Status (seed 0): the push tips the shelf, the detector fires at 0.9 deg, the hands
# let go without shoving it (it stands upright), the robot retreats, switches to the
# pivot, re-grasps and pivots step after step (8 deg each). The goal below is not
# reached: (1) it is ~31 pivot steps away; (2) between steps the robot re-places its
# feet while holding the shelf, and in that walk its feet slip (true base moved 14 cm
# in one step, later over 1 m, while odometry stood still), dragging the shelf; the
# run ends in a whole-body COM failure after 3-9 steps (70-131 s); (3) when pivoting
# starts, the robot's belief of the shelf (odometry frame) is already 21 cm / 13 deg
# off the truth after the turning push walk, more than the tolerance.
# tests/scenarios/test_shelf_move.py checks the part that works.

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
      pose: {xyz: [2.0, 1.0, 0.0], yaw_deg: 90}
      tolerance_m: 0.1
      tolerance_deg: 10
      time_limit_s: 180
