"""The detour around an estimated obstacle: it backs off, passes on the nearer side, keeps
the footprint (object and robot) clear of the planner's obstacle by the margin, and ends
at the goal; the planner's obstacle holds any box up to the assumed size that touches
the contact point."""

import math

import numpy as np
import pytest

from csgc.strategies.detour import (
    ASSUMED_OBSTACLE_SIZE_M,
    BACK_OFF_M,
    MARGIN_M,
    Rect,
    footprint_clearance,
    obstacle_box,
    plan_detour,
)
from csgc.strategies.obstacle_location import ObstacleContact

FOOT = (-1.08, 0.4, -0.3, 0.3)  # the cart (0.8 x 0.5) and the robot 0.83 m behind it


def _contact(xy, bound=0.05):
    return ObstacleContact(np.asarray(xy, float), np.array([1.0, 0.0]), np.array([0.0, 1.0]),
                           float(xy[1]), bound, 0.03, np.array([-40.0, 0.0]))


def test_rect_distance_and_boundary():
    r = Rect(np.array([1.0, 0.0]), math.pi / 2, np.array([0.2, 0.1]))  # 0.2 m along world y
    assert r.distance((1.0, 0.5)) == pytest.approx(0.3)
    assert r.distance((1.3, 0.0)) == pytest.approx(0.2)
    assert r.distance((1.0, 0.0)) == pytest.approx(-0.1)
    pts = r.boundary(0.02)
    assert np.allclose(np.abs(r.distances(pts)), 0.0, atol=1e-12)
    assert np.max(np.linalg.norm(np.diff(pts, axis=0), axis=1)) <= 0.02 + 1e-12


def test_footprint_clearance_of_two_rectangles():
    ob = Rect(np.array([2.0, 0.0]), 0.0, np.array([0.1, 0.1]))
    foot = (-0.4, 0.4, -0.25, 0.25)
    assert footprint_clearance((1.0, 0.0, 0.0), foot, [ob]) == pytest.approx(0.5)
    assert footprint_clearance((1.0, 0.0, math.pi / 2), foot, [ob]) == pytest.approx(0.65)
    assert footprint_clearance((1.95, 0.0, 0.0), foot, [ob]) < 0
    # a cross: no corner of either inside the other, yet they overlap
    thin = Rect(np.array([1.0, 0.0]), 0.0, np.array([0.02, 1.0]))
    assert footprint_clearance((1.0, 0.0, 0.0), (-0.5, 0.5, -0.05, 0.05), [thin]) < 0


@pytest.mark.parametrize("lateral, side", [(0.1, "right"), (-0.12, "left"), (0.0, "left")])
def test_the_detour_passes_on_the_nearer_side_and_keeps_the_margin(lateral, side):
    start = np.array([1.53, 0.0, 0.0])
    goal = np.array([3.5, 0.0, 0.0])
    c = _contact((1.93, lateral))
    d = plan_detour(start, goal, c.normal, [obstacle_box(c)], FOOT)
    assert d.side == side  # a centred contact: towards the goal's side (ties: left)
    w = d.waypoints
    assert np.allclose(w[0], (start[0] - BACK_OFF_M, 0.0, 0.0))
    assert w[1][0] == pytest.approx(w[0][0]) and (w[1][1] < 0) == (side == "right")
    assert np.allclose(w[-1], goal)
    assert d.min_clearance_m >= MARGIN_M - 1e-6


def test_a_goal_behind_the_obstacle_is_reached_by_passing_and_coming_back():
    start = np.array([1.53, 0.0, 0.0])
    goal = np.array([2.98, 0.0, 0.0])  # the robot would stand in the obstacle on the way
    c = _contact((1.93, 0.1))
    d = plan_detour(start, goal, c.normal, [obstacle_box(c)], FOOT)
    assert d.waypoints[2][0] > goal[0] and np.allclose(d.waypoints[-1], goal)
    # the goal itself puts the robot in the planner's obstacle: the clearance says so
    assert d.min_clearance_m < 0


def test_two_contacts_widen_the_detour():
    start = np.array([1.53, 0.0, 0.0])
    goal = np.array([3.6, 0.0, 0.0])
    a, b = _contact((1.93, 0.1)), _contact((1.93, -0.15))
    one = plan_detour(start, goal, a.normal, [obstacle_box(a)], FOOT)
    two = plan_detour(start, goal, a.normal, [obstacle_box(a), obstacle_box(b)],
                      FOOT)
    assert abs(two.waypoints[1][1]) > abs(one.waypoints[1][1])
    assert two.min_clearance_m >= MARGIN_M - 1e-6


def test_the_planner_obstacle_holds_any_box_up_to_the_assumed_size_at_the_contact():
    """A box of sides up to the assumed size, beyond the face, with the (true) contact
    point anywhere on its near side or corner, lies inside the planner's box; the
    estimate being off by up to its bounds included."""
    rng = np.random.default_rng(5)
    S = ASSUMED_OBSTACLE_SIZE_M
    for _ in range(300):
        true = np.array([1.93, rng.uniform(-0.2, 0.2)])
        err = np.array([rng.uniform(-0.03, 0.03), rng.uniform(-0.06, 0.06)])
        c = _contact(true + err, bound=0.06)
        box = obstacle_box(c)
        depth, width = rng.uniform(0.05, S), rng.uniform(0.05, S)
        y0 = true[1] - rng.uniform(0.0, width)  # the near side spans [y0, y0 + width]
        corners = [(true[0] + a, y0 + b) for a in (0.0, depth) for b in (0.0, width)]
        assert max(box.distance(p) for p in corners) <= 1e-9
