# yaml-language-server: $schema=../schema/csgc-task.schema.json
#
# The experiment of Nozawa et al., Sec. VI: a humanoid manipulates four objects in one
# room without knowing their masses or the forces they need.
#   1. push the empty cart                      (dual-arm push-pull)
#   2. carry the basket onto the cart           (dual-arm lift-up)
#   3. move the shelf out of the cart's way     (dual-arm push-pull, on tumbling: pivot)
#   4. open the door, recovering a failed grasp (single-arm push-pull, right hand)
#   5. push the cart with the basket out        (dual-arm push-pull, commanded velocity)
#
# World frame: z up, floor at z = 0; the robot starts at the origin facing +x.
# The room is 8 m x 6 m; the door is in its +x wall (x = 7 m), centred on y = 0.
# Each task is needed by the next: task 1 leaves the cart at (2.5, 0); its way out
# through the doorway is the corridor |y| <= 0.35 m (the cart's 0.5 m width + 0.2 m),
# and the shelf stands across it (footprint y in [0.15, 0.55] m at x in [4.6, 5.4]);
# the door is closed; outside it the floor goes on.
# Everything under `sim:` is ground truth for the simulator; the robot never reads it.
csgc: 1
robot: hrp2box

room:
  min_xy_m: [-1.0, -3.0]
  max_xy_m: [7.0, 3.0]
  wall_height_m: 2.5

objects:
  cart:
    kind: cart
    pose: {xyz: [1.0, 0.0, 0.0], yaw_deg: 0}
    size_m: [0.8, 0.5, 0.75]
    handle_height_m: 0.9
    handle_width_m: 0.5
    deck_height_m: 0.75
    # rolling resistance of the empty cart; it grows with the weight on the wheels, so
    # with the basket on board (task 5) it is 7.5 x 19.7 / 12 = 12.3 N (and 1.31 N m)
    sim: {mass_kg: 12.0, resistance_force_n: 7.5, resistance_moment_nm: 0.8,
          resistance_scales_with_load: true}

  # The basket waits on a stand (a heavy cart used as a table, deck at 0.8 m), as in
  # basket-carry.yaml: hrp2box keeps its trunk upright and reaches handles between about
  # 0.85 and 1.05 m; a basket on the floor is out of its reach.
  basket:
    kind: basket
    pose: {xyz: [2.5, -1.5, 0.80], yaw_deg: -90}
    size_m: [0.3, 0.3, 0.25]
    handles: {spacing_m: 0.35, height_m: 0.25}
    sim: {mass_kg: 7.7, com_m: [0.03, 0.01, 0.10]}

  stand:
    kind: cart
    pose: {xyz: [2.5, -1.73, 0.0], yaw_deg: 180}
    size_m: [0.8, 0.5, 0.80]
    deck_height_m: 0.80
    sim: {mass_kg: 30.0, resistance_force_n: 30.0, resistance_moment_nm: 10.0}

  # The shelf faces -y (its front, where the robot grips it, looks at the corridor's
  # south side): the robot pushes and pivots it north, away from itself.
  shelf:
    kind: shelf
    pose: {xyz: [5.0, 0.35, 0.0], yaw_deg: 90}
    size_m: [0.4, 0.8, 1.6]
    grasp_height_m: 1.0
    sim: {mass_kg: 15.0, friction: 0.6, com_m: [0.0, 0.0, 0.95]}

  door:
    kind: door
    pose: {xyz: [7.0, 0.0, 0.0], yaw_deg: 0}
    width_m: 0.9
    height_m: 2.0
    thickness_m: 0.04
    hinge_side: left
    opens: push
    knob_height_m: 0.9
    knob_offset_m: 0.07
    max_open_deg: 100
    sim: {mass_kg: 10.0, hinge_damping: 2.0, hinge_friction_nm: 1.0}

tasks:
  - name: push-empty-cart
    object: cart
    primitives:
      - {type: push-pull, arms: dual}
    objective:
      move_by: {xyz: [1.5, 0.0, 0.0]}
      speed_mps: 0.1
      tolerance_m: 0.05
      time_limit_s: 60

  - name: carry-basket-onto-cart
    object: basket
    primitives:
      - {type: lift-up, arms: dual}
    objective:
      place_on: {object: cart, offset_xyz: [0.0, -0.05, 0.0], yaw_deg: 90}
      speed_mps: 0.1
      time_limit_s: 160

  - name: move-shelf
    object: shelf
    primitives:
      - {type: push-pull, arms: dual, priority: 1}
      - {type: pivot, arms: dual, priority: 2}
    # 0.45 m north, out of the corridor: at (5.0, 0.80) the footprint's south edge is at
    # y = 0.60 m; anywhere within the tolerances (0.1 m, 10 deg) it stays at or above
    # y = 0.43 m, clear of the corridor's edge at 0.35 m. The robot's way to the door
    # runs south of the corridor's centre line and never came near it.
    # 360 s: the task's time includes the ~50 s walk from the cart and any failed first
    # grasp (~20 s each); the pivot takes 7-9 steps of up to 13 deg, 5-7 s each, or
    # 14-16 s with a re-grip (the task took 147 s at seed 0). Yoshida et al.'s pivoting
    # (the paper's ref. [5]) steps while holding the object; this robot lets go to
    # re-place its feet (docs/benchmarks.md, "Pivoting").
    objective:
      pose: {xyz: [5.0, 0.80, 0.0], yaw_deg: 90}
      tolerance_m: 0.1
      tolerance_deg: 10
      time_limit_s: 360

  - name: open-door
    object: door
    primitives:
      - {type: push-pull, arms: single, hand: right}
    objective:
      hinge_deg: 70
      tolerance_deg: 5
      time_limit_s: 150   # with the walk from the shelf (~25 s); the door alone ~80 s

  - name: push-cart-out
    object: cart
    primitives:
      - {type: push-pull, arms: dual}
    # 0.18 m/s as the paper's joystick command; 5.4 m takes the cart's centre from 2.5
    # to 7.9 m: its footprint (x in [7.5, 8.3]) 0.45 m outside the room's wall (outer
    # face 7.05 m; with 5 m the margin was 5 cm, and a run at seed 1 stopped 1 cm short).
    # The open door leaf (70 deg, hinge at y = +0.45) reaches into the cart's way from
    # x = 7.55 m (its free edge at y = +0.14 m): a cart that keeps to y = 0 touches it
    # with its front-left corner over the last 0.75 m and swings it further open.
    objective:
      velocity: {vx_mps: 0.18, frame: world, distance_m: 5.4}
      tolerance_m: 0.1
      time_limit_s: 180   # with the walk back to the cart, around it (~70 s)

faults:
  # The paper commanded the grasp too early so the first knob grasp fails (Fig. 8 (9)).
  - {task: open-door, phase: "sep1->dbl-f", kind: early-grasp}

run:
  control_hz: 500
  physics_dt_s: 0.002
  seed: 0
