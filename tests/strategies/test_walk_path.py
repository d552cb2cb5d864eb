"""The walk planner among known objects and walls (pure geometry, no simulator)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from csgc.control.footsteps import Footstep, StepLimits, foot_beside, plan_to_pose
from csgc.strategies.kinds import ObjectBelief
from csgc.strategies.walk_path import (
    BODY_CLEARANCE_M,
    TOLERANCE_M,
    WALL_CLEARANCE_M,
    WALLS,
    Obstacle,
    closing_obstacles,
    door_leaf,
    find_path,
    footprint_distance,
    footprint_obstacle,
    legs_clear,
    named_obstacles,
    plan_walk,
    room_walls,
    walk_steps,
    walk_targets,
    world_obstacles,
)

CART = {"kind": "cart", "size_m": [0.8, 0.5, 0.75], "deck_height_m": 0.75}
STAND = {"kind": "cart", "size_m": [0.8, 0.5, 0.8], "deck_height_m": 0.8}
SHELF = {"kind": "shelf", "size_m": [0.4, 0.8, 1.6]}
BASKET = {"kind": "basket", "size_m": [0.3, 0.3, 0.25]}
DOOR = {"kind": "door", "width_m": 0.9, "thickness_m": 0.04, "hinge_side": "left",
        "opens": "push", "max_open_deg": 100}
ROOM = SimpleNamespace(min_xy_m=(-1.0, -3.0), max_xy_m=(7.0, 3.0), wall_height_m=2.5)


def _sampled_min(path, obstacle, step=0.005):
    """The least distance of the polyline's points (sampled) to the obstacle."""
    best = math.inf
    for a, b in zip(path, path[1:]):
        a, b = np.asarray(a, float), np.asarray(b, float)
        n = max(2, int(np.linalg.norm(b - a) / step) + 1)
        for s in np.linspace(0.0, 1.0, n):
            best = min(best, obstacle.distance(a + s * (b - a)))
    return best


def _length(path):
    return sum(math.dist(p, q) for p, q in zip(path, path[1:]))


def test_footprint_distance():
    bel = ObjectBelief(1.0, 0.0, math.pi / 2)  # long side along world y
    assert footprint_distance(CART, bel, (1.0, 0.0)) == 0.0
    assert footprint_distance(CART, bel, (1.0 + 0.25 + 0.1, 0.0)) == pytest.approx(0.1)
    assert footprint_distance(CART, bel, (1.25 + 0.3, 0.4 + 0.4)) == pytest.approx(0.5)
    o = footprint_obstacle("cart", CART, bel)
    for xy in [(1.0, 0.0), (1.35, 0.0), (1.55, 0.8), (0.2, -1.3)]:
        assert o.distance(xy) == pytest.approx(footprint_distance(CART, bel, xy))


def test_the_segment_distance_is_exact():
    o = footprint_obstacle("shelf", SHELF, ObjectBelief(2.0, 1.0, math.radians(30)))
    rng = np.random.default_rng(3)
    from csgc.strategies.walk_path import _Arrays, _segment_distances

    for _ in range(50):
        a, b = rng.uniform(0.5, 3.5, 2), rng.uniform(0.5, 3.5, 2)
        exact = float(_segment_distances(a[None], b[None], _Arrays([o]))[0, 0])
        assert exact == pytest.approx(_sampled_min([a, b], o, step=0.001), abs=2e-3)


def test_a_clear_walk_goes_straight():
    # basket-carry.yaml: from the origin to the basket, stopping next to its stand
    stand, cart = ObjectBelief(1.03, 0.0, -math.pi / 2), ObjectBelief(1.05, -1.3, math.pi / 2)
    obs = [footprint_obstacle("stand", STAND, stand), footprint_obstacle("cart", CART, cart)]
    assert find_path((0.0, 0.0), (0.56, 0.0), obs) == [(0.0, 0.0), (0.56, 0.0)]
    plan = plan_walk((0.0, 0.0, 0.0), (0.56, 0.0, 0.0), obs)
    assert plan.targets == [(0.56, 0.0, 0.0)]
    assert find_path((0.0, 0.0), (0.56, 0.0), []) == [(0.0, 0.0), (0.56, 0.0)]


def test_the_path_goes_round_an_object_keeping_its_clearance_and_is_shortest():
    shelf = footprint_obstacle("shelf", SHELF, ObjectBelief(2.0, 0.0, 0.0))  # 0.4 x 0.8
    start, goal = (0.0, 0.1), (4.0, 0.1)
    path = find_path(start, goal, [shelf])
    assert path is not None and len(path) > 2
    assert _sampled_min(path, shelf) >= BODY_CLEARANCE_M - TOLERANCE_M - 1e-6
    # the true shortest way keeps the clearance round the rectangle's two upper corners
    # (tangents and arcs); a lower bound: the polyline over the corners moved straight up
    # by the clearance, an upper one the same over the octagon's vertices
    r, y_top = BODY_CLEARANCE_M, 0.4
    lower = 2 * math.hypot(1.8, y_top + r * math.tan(math.pi / 8) - 0.1) + 0.4 - 0.3
    assert all(p[1] > y_top for p in path[1:-1])  # over the top: the start is above centre
    assert _length(path) <= 2 * math.dist(start, (1.8 - r * math.tan(math.pi / 8) - 0.05,
                                                y_top + r + 0.05)) + 0.4 + 2 * (r + 0.05)
    assert _length(path) >= lower
    # no path over the visibility graph's nodes is shorter (A* against Dijkstra by brute
    # force over the same nodes is the planner's own business; here: shorter than the
    # path round the far side)
    below = find_path(start, goal, [shelf, Obstacle("lid", 2.0, 1.0, 0.0, 0.2, 0.6, 0.45)])
    assert below is not None and _length(below) > _length(path)


def test_the_path_takes_the_shorter_side():
    shelf = footprint_obstacle("shelf", SHELF, ObjectBelief(2.0, 0.2, 0.0))  # off centre up
    path = find_path((0.0, 0.0), (4.0, 0.0), [shelf])
    assert all(p[1] < 0.0 for p in path[1:-1])  # below: the short way round


def test_a_closed_corridor_is_blocked_and_named():
    # a corridor between two shelves 0.6 m apart: the mid-feet point needs 0.9 m
    a = footprint_obstacle("left_shelf", SHELF, ObjectBelief(2.0, 0.7, 0.0))
    b = footprint_obstacle("right_shelf", SHELF, ObjectBelief(2.0, -0.7, 0.0))
    walls = room_walls(SimpleNamespace(min_xy_m=(-1.0, -1.6), max_xy_m=(5.0, 1.6),
                                       wall_height_m=2.5))
    obs = walls + [a, b]
    assert find_path((0.0, 0.0), (4.0, 0.0), obs) is None
    names = closing_obstacles((0.0, 0.0), (4.0, 0.0), obs)
    # the shelves close the corridor; each shelf and its wall close a side
    assert names == ["left_shelf", "right_shelf", WALLS]
    plan = plan_walk((0.0, 0.0, 0.0), (4.0, 0.0, 0.0), obs)
    assert plan.blocked and plan.targets == [] and set(plan.blocked_by) == set(names)
    # 1.3 m apart the corridor is open (1.3 - 0.8 = 0.5 > 2 x 0.45 is false: still shut),
    # 2.0 m apart (gap 1.2 m) it is open
    a2 = footprint_obstacle("left_shelf", SHELF, ObjectBelief(2.0, 1.0, 0.0))
    b2 = footprint_obstacle("right_shelf", SHELF, ObjectBelief(2.0, -1.0, 0.0))
    assert find_path((0.0, 0.0), (4.0, 0.0), walls + [a2, b2]) is not None


def test_only_the_objects_that_close_the_way_are_named():
    # a shelf touching the south wall, a cart touching it and the north wall: the way
    # east is shut by the shelf and the cart (and the walls); the far stand is not to blame
    room = SimpleNamespace(min_xy_m=(-1.0, -1.5), max_xy_m=(6.0, 1.5), wall_height_m=2.5)
    shelf = footprint_obstacle("shelf", SHELF, ObjectBelief(2.5, -0.9, 0.0))
    cart = footprint_obstacle("cart", CART, ObjectBelief(2.5, 0.6, math.pi / 2))
    stand = footprint_obstacle("stand", STAND, ObjectBelief(0.5, -1.0, 0.0))
    obs = room_walls(room) + [shelf, cart, stand]
    names = closing_obstacles((0.0, 0.0), (5.0, 0.0), obs)
    assert names == ["shelf", "cart", WALLS]  # not the stand


def test_a_start_and_a_goal_inside_inflated_zones():
    # paper experiment, task 2: behind the pushed cart (0.3 m from it) to the basket's
    # stance next to its stand (0.22 m): the legs come no closer than the ends
    cart = footprint_obstacle("cart", CART, ObjectBelief(2.5, 0.0, 0.0))
    stand = footprint_obstacle("stand", STAND, ObjectBelief(2.5, -1.73, math.pi))
    start, goal = (1.8, 0.0, 0.0), (2.5, -1.26, -math.pi / 2)
    assert cart.distance(start[:2]) < 0.31 and stand.distance(goal[:2]) < 0.23
    assert not legs_clear([start, goal], [cart, stand])  # the straight walk clips the cart
    path = find_path(start, goal, [cart, stand])
    assert path is not None and len(path) >= 3
    assert _sampled_min(path, cart) >= cart.distance(start[:2]) - TOLERANCE_M - 1e-6
    assert _sampled_min(path[1:], cart) >= BODY_CLEARANCE_M - TOLERANCE_M - 1e-6
    assert _sampled_min(path, stand) >= stand.distance(goal[:2]) - TOLERANCE_M - 1e-6
    # the short leg round the cart keeps the start's heading; the last one turns
    targets = plan_walk(start, goal, [cart, stand]).targets
    assert targets[0][2] == pytest.approx(0.0)
    assert targets[-1] == pytest.approx(goal)
    # a start right inside a footprint (belief error) still gets out
    assert find_path((2.3, 0.0), (0.0, 0.0), [cart]) is not None


def test_walls_keep_their_clearance():
    walls = room_walls(ROOM)
    assert {o.name for o in walls} == {"wall_south", "wall_east", "wall_north", "wall_west"}
    assert all(o.clearance == WALL_CLEARANCE_M for o in walls)
    # a walk along the north wall 0.3 m from its face is pushed out to the clearance
    start, goal = (0.0, 2.0, 0.0), (5.0, 2.0, 0.0)
    shelf = footprint_obstacle("shelf", SHELF, ObjectBelief(2.5, 1.2, 0.0))  # y 0.8..1.6
    path = find_path(start, goal, walls + [shelf])
    assert path is not None and len(path) > 2
    assert all(p[1] <= 2.95 - WALL_CLEARANCE_M + 1e-6 for p in path)
    assert min(_sampled_min(path, w) for w in walls) >= WALL_CLEARANCE_M - TOLERANCE_M - 1e-6


def test_a_gap_narrower_than_both_clearances_closes_the_way():
    walls = room_walls(ROOM)
    shelf = Obstacle("long_shelf", 3.0, -0.3, 0.0, 0.2, 2.7, BODY_CLEARANCE_M)
    path = find_path((1.0, 0.0), (5.0, 0.0), walls + [shelf])
    # the gap between the shelf's end (y = 2.4) and the north wall's face (2.95) is 0.55 m;
    # the mid-feet point needs 0.45 from the shelf and 0.40 from the wall: 0.85 m
    assert path is None
    names = closing_obstacles((1.0, 0.0), (5.0, 0.0), walls + [shelf])
    assert names == ["long_shelf", WALLS]
    # walls of no height are no obstacles
    assert room_walls(SimpleNamespace(min_xy_m=(-1, -3), max_xy_m=(7, 3), wall_height_m=0)) == []
    assert room_walls(None) == []


def _door_ctx(hinge_deg, own="cart"):
    bel = {"door": ObjectBelief(7.0, 0.0, 0.0, hinge_rad=math.radians(hinge_deg)),
           "cart": ObjectBelief(1.0, 0.0, 0.0)}
    return SimpleNamespace(objects={"door": DOOR, "cart": CART}, beliefs=bel, object_name=own,
                           room=ROOM, odometry_map=None)


def test_the_doorway_is_cut_in_its_wall_and_closed_by_the_leaf():
    obs = world_obstacles(_door_ctx(0.0))
    east = [o for o in obs if o.name == "wall_east"]
    assert len(east) == 2  # the wall either side of the doorway
    # the wall pieces end at the jambs' outer faces: 0.45 + 0.01 + 0.05 from the door
    ends = sorted(abs(o.y) - o.half_u for o in east)
    assert ends == pytest.approx([0.51, 0.51])
    inside, outside = (6.3, 0.0, 0.0), (7.8, 0.0, 0.0)
    assert find_path(inside, outside, obs) is None  # the leaf is shut
    assert closing_obstacles(inside, outside, obs) == ["door", WALLS]
    # a goal outside a room without a doorway: the walls alone
    walls = room_walls(ROOM)
    assert closing_obstacles(inside, outside, walls) == [WALLS]
    # opened 95 deg (leaf along +x from its hinge at y = +0.45): the doorway is passable
    open_obs = world_obstacles(_door_ctx(95.0))
    path = find_path(inside, outside, open_obs)
    assert path is not None
    for o in open_obs:
        assert _sampled_min(path, o) >= min(o.clearance, o.distance(inside[:2]),
                                            o.distance(outside[:2])) - TOLERANCE_M - 1e-6
    # and it goes through the doorway, not round the room (there is no other way)
    assert _length(path) < 2.0


def test_the_door_leaf_follows_the_believed_hinge_angle():
    closed = door_leaf("door", DOOR, ObjectBelief(7.0, 0.0, 0.0))
    assert (closed.x, closed.y) == pytest.approx((7.0, 0.0))
    assert closed.distance((7.0, 0.44)) == 0.0 and closed.distance((7.1, 0.0)) > 0.07
    opened = door_leaf("door", DOOR, ObjectBelief(7.0, 0.0, 0.0, hinge_rad=math.pi / 2))
    assert (opened.x, opened.y) == pytest.approx((7.45, 0.45))  # pushed open: along +x
    right = dict(DOOR, hinge_side="right")
    o = door_leaf("door", right, ObjectBelief(7.0, 0.0, 0.0, hinge_rad=math.pi / 2))
    assert (o.x, o.y) == pytest.approx((7.45, -0.45))


def test_a_stance_in_front_of_the_door_is_reached_along_the_wall():
    # paper room: from beside the shelf to the door's stance 0.6 m in front of the wall
    ctx = _door_ctx(0.0, own="door")
    ctx.objects = dict(ctx.objects, shelf=SHELF)
    ctx.beliefs = dict(ctx.beliefs, shelf=ObjectBelief(5.0, 0.35, math.pi / 2))
    obs = world_obstacles(ctx)
    plan = plan_walk((5.0, -0.3, math.pi / 2), (6.4, -0.4, 0.0), obs)
    assert not plan.blocked
    assert plan.targets[-1] == pytest.approx((6.4, -0.4, 0.0))
    assert legs_clear(plan.path, obs)


def test_every_known_object_is_an_obstacle_the_tasks_own_too():
    ctx = SimpleNamespace(objects={"basket": BASKET, "cart": CART, "door": DOOR},
                          beliefs={"basket": ObjectBelief(0, 0, 0), "cart": ObjectBelief(1, 0, 0),
                                   "door": ObjectBelief(7, 0, 0)},
                          object_name="basket", room=None, odometry_map=None)
    names = [o.name for o in world_obstacles(ctx)]
    assert sorted(names) == ["basket", "cart", "door", "door frame", "door frame"]
    # named_obstacles (footprints but the task's own) is unchanged
    assert list(named_obstacles(ctx)) == ["cart"]


def test_walk_steps_count_like_the_footstep_planner():
    lim = StepLimits()
    rng = np.random.default_rng(0)
    for _ in range(30):
        a = np.array([*rng.uniform(-1, 1, 2), rng.uniform(-3, 3)])
        b = np.array([*rng.uniform(-2, 2, 2), rng.uniform(-3, 3)])
        left, right = foot_beside(a, "left", lim.foot_spacing_m), foot_beside(a, "right", lim.foot_spacing_m)
        assert isinstance(left, Footstep)
        assert walk_steps(a, b, lim) == len(plan_to_pose(left, right, b, lim))


def test_headings_face_the_way_on_long_legs_and_keep_it_on_short_ones():
    # a 4 m walk along -x from a clear point ending facing +x: the robot does not walk 4 m
    # backwards if turning is cheaper (it is not: 0.08 m back per step vs 16 steps to
    # turn twice), so compare with the footstep counts directly
    start, goal = (5.0, 0.0, 0.0), (1.0, 0.0, 0.0)
    targets = walk_targets(start, goal, [start[:2], goal[:2]])
    total = sum(walk_steps(p, q) for p, q in zip([start] + [t[:3] for t in targets],
                                                  [t[:3] for t in targets]))
    assert total <= walk_steps(start, goal) + 2
    # a long sideways walk (4 m to the robot's left) faces its way instead
    start, goal = (0.0, 0.0, 0.0), (0.0, 4.0, 0.0)
    targets = walk_targets(start, goal, [start[:2], goal[:2]])
    assert any(abs(math.remainder(t[2] - math.pi / 2, math.tau)) < 1e-6 for t in targets)
    total = sum(walk_steps(p, q) for p, q in zip([start] + [t[:3] for t in targets],
                                                  [t[:3] for t in targets]))
    assert total < walk_steps(start, goal)  # 68 steps sideways
    assert targets[-1][:3] == pytest.approx(goal)


def test_the_remaining_path_is_rechecked_from_the_current_beliefs():
    cart_bel = ObjectBelief(2.5, 0.0, 0.0)
    stand_bel = ObjectBelief(2.5, -1.73, math.pi)
    obs = [footprint_obstacle("cart", CART, cart_bel), footprint_obstacle("stand", STAND, stand_bel)]
    start, goal = (1.8, 0.0, 0.0), (2.5, -1.26, -math.pi / 2)
    plan = plan_walk(start, goal, obs)
    rest = plan.remaining(1, plan.targets[0])
    assert rest[0] == pytest.approx(plan.targets[0][:2]) and rest[-1] == pytest.approx(goal[:2])
    assert legs_clear(rest, obs)
    # the cart believed moved 0.4 m towards the way: the rest no longer keeps clear
    moved = [footprint_obstacle("cart", CART, ObjectBelief(2.5, -0.4, 0.0)), obs[1]]
    assert not legs_clear(rest, moved)


def test_near_a_stance_the_leg_may_be_as_close_only_while_arriving():
    # a stance 0.25 m beside a long shelf's side: arriving head-on is allowed, walking
    # along the side at 0.25 m to it is not (the hands sweep the object, as measured)
    shelf = Obstacle("shelf", 0.0, 0.0, 0.0, 1.5, 0.2, BODY_CLEARANCE_M)  # y -0.2..0.2
    goal = (0.0, -0.45)
    assert legs_clear([(0.0, -1.5), goal], [shelf])  # head-on from 1.05 m out
    assert not legs_clear([(-2.0, -0.45), goal], [shelf])  # 2 m along the side
    assert legs_clear([(-1.2, -0.45), goal], [shelf])  # 1.2 m: near one end or the other
    assert legs_clear([(-0.5, -0.45), goal], [shelf])  # the last 0.5 m along it
    path = find_path((-2.5, -0.45), goal, [shelf])
    far = [p for p in path if math.dist(p, goal) > 0.6 + 1e-6]
    assert all(shelf.distance(p) >= BODY_CLEARANCE_M - TOLERANCE_M for p in far)
    assert _sampled_min(path, shelf) >= 0.25 - TOLERANCE_M - 1e-6
