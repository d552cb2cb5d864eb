# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# Move a tall shelf to a new pose: push it with both hands first; if it starts to tumble
# (its centre of mass is high), switch to pivoting it (dual-arm pivot).
# World frame: z up; the robot starts at the origin facing +x.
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
