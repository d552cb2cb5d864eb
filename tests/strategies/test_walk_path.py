"""Walks that would pass too close to another known object go by a via pose."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from csgc.strategies.kinds import ObjectBelief
from csgc.strategies.walk_path import (
    BODY_CLEARANCE_M,
    blocked_walk,
    footprint_distance,
    obstacles,
    walk_via,
)

CART = {"kind": "cart", "size_m": [0.8, 0.5, 0.75], "deck_height_m": 0.75}
STAND = {"kind": "cart", "size_m": [0.8, 0.5, 0.8], "deck_height_m": 0.8}


def _min_distance(a, b, model, belief, n=200):
    a, b = np.asarray(a[:2], float), np.asarray(b[:2], float)
    return min(footprint_distance(model, belief, a + s * (b - a)) for s in np.linspace(0, 1, n))


def test_footprint_distance():
    bel = ObjectBelief(1.0, 0.0, math.pi / 2)  # long side along world y
    assert footprint_distance(CART, bel, (1.0, 0.0)) == 0.0
    assert footprint_distance(CART, bel, (1.0 + 0.25 + 0.1, 0.0)) == pytest.approx(0.1)
    assert footprint_distance(CART, bel, (1.25 + 0.3, 0.4 + 0.4)) == pytest.approx(0.5)


def test_the_walk_from_the_pushed_cart_to_the_basket_goes_round_the_cart():
    # paper experiment, task 2: the robot stands behind the cart it pushed, the basket's
    # stance is beyond the cart's right front corner, next to the stand
    cart, stand = ObjectBelief(2.48, 0.0, 0.0), ObjectBelief(2.5, -1.73, math.pi)
    start, stance = (1.65, -0.09, 0.0), (2.5, -1.26, -math.pi / 2)
    obs = [(CART, cart), (STAND, stand)]
    assert _min_distance(start, stance, CART, cart) < 0.3  # the straight walk clips it
    via = walk_via(start, stance, obs)
    assert via is not None
    assert via[2] == 0.0  # no turning beside the cart
    limit = min(BODY_CLEARANCE_M, footprint_distance(CART, cart, start[:2])) - 0.011
    assert _min_distance(start, via, CART, cart) >= limit
    assert _min_distance(via, stance, CART, cart) >= limit
    # the stand next to the stance is approached no closer than the stance itself
    assert _min_distance(via, stance, STAND, stand) >= \
        footprint_distance(STAND, stand, stance[:2]) - 0.011


def test_a_clear_walk_and_a_walk_up_to_an_adjacent_table_go_straight():
    # basket-carry.yaml: from the origin to the basket, stopping next to its stand
    stand, cart = ObjectBelief(1.03, 0.0, -math.pi / 2), ObjectBelief(1.05, -1.3, math.pi / 2)
    assert walk_via((0.0, 0.0, 0.0), (0.56, 0.0, 0.0), [(STAND, stand), (CART, cart)]) is None
    assert walk_via((0.0, 0.0, 0.0), (0.56, 0.0, 0.0), []) is None


def test_obstacles_skip_the_task_object_and_objects_without_a_footprint():
    ctx = SimpleNamespace(
        object_name="basket",
        objects={"basket": {"kind": "basket", "size_m": [0.3, 0.3, 0.25]}, "cart": CART,
                 "door": {"kind": "door", "width_m": 0.9}},
        beliefs={"basket": ObjectBelief(0, 0, 0), "cart": ObjectBelief(1, 0, 0),
                 "door": ObjectBelief(7, 0, 0)})
    obs = obstacles(ctx)
    assert [m for m, _ in obs] == [CART]


SHELF = {"kind": "shelf", "size_m": [0.4, 0.8, 1.6]}


def test_a_walk_through_a_shelf_between_two_stances_next_to_it_is_blocked():
    # paper experiment, task 3 -> 4 (seed 0): the pivot left the shelf believed at
    # (6.03, -0.08), 20.5 deg, the robot at its last stance before it; the door's stance
    # is 0.2 m behind the shelf. Walked straight, the robot ran into it and fell.
    shelf = ObjectBelief(6.03, -0.084, math.radians(20.5))
    start, stance = (5.35, -0.472, 0.477), (6.554, -0.196, -0.0466)
    obs = [(SHELF, shelf)]
    assert footprint_distance(SHELF, shelf, stance[:2]) < 0.3  # 0.25 m
    assert walk_via(start, stance, obs) is None  # no via keeps the walk's own limits
    index, nearest = blocked_walk(start, stance, obs)
    assert index == 0 and nearest == 0.0


def test_walks_ending_next_to_an_object_or_passing_it_are_not_blocked():
    stand = ObjectBelief(2.5, -1.73, math.pi)
    # the basket's stance next to its stand: nearest at the end of the walk
    assert blocked_walk((0.0, 0.0, 0.0), (2.5, -1.26, -math.pi / 2), [(STAND, stand)]) is None
    # passing 0.3 m beside the shelf
    shelf = ObjectBelief(6.0, 0.0, 0.0)
    assert blocked_walk((5.0, 0.7, 0.0), (7.0, 0.7, 0.0), [(SHELF, shelf)]) is None
    # passing 0.1 m beside it is
    assert blocked_walk((5.0, 0.5, 0.0), (7.0, 0.5, 0.0), [(SHELF, shelf)])[0] == 0

