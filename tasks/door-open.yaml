# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# Open a door by 70 degrees with the right hand (single-arm push-pull). The first grasp
# is made to fail (early-grasp fault): the robot detects it from its hand joint angles,
# releases, and grasps again.
# World frame: z up; the robot starts at the origin facing +x; the door is in the wall
# at x = 1.5 m and swings away from the robot.
csgc: 1
robot: hrp2box

room:
  min_xy_m: [-1.0, -2.0]
  max_xy_m: [1.5, 2.0]
  wall_height_m: 2.5

objects:
  door:
    kind: door
    pose: {xyz: [1.5, 0.0, 0.0], yaw_deg: 0}
    width_m: 0.9
    height_m: 2.0
    hinge_side: left
    opens: push
    knob_height_m: 0.9
    knob_offset_m: 0.07
    sim: {mass_kg: 10.0, hinge_damping: 2.0, hinge_friction_nm: 1.0}

tasks:
  - name: open-door
    object: door
    primitives:
      - {type: push-pull, arms: single, hand: right}
    objective:
      hinge_deg: 70
      tolerance_deg: 5
      time_limit_s: 90

faults:
  - {task: open-door, phase: "sep1->dbl-f", kind: early-grasp}
