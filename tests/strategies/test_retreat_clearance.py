"""The retreat steps back before lowering hands that would land over a known object."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from csgc.strategies.context import TaskMemory
from csgc.strategies.kinds import ObjectBelief
from csgc.strategies.release import step_back_distance as _step_back_distance

CART = {"kind": "cart", "size_m": [0.8, 0.5, 0.75], "deck_height_m": 0.75}


def _ctx(feet_y: float, yaw: float, objects: dict, beliefs: dict):
    foot = SimpleNamespace(x=2.48, y=feet_y, yaw=yaw)
    return SimpleNamespace(port=SimpleNamespace(placed_feet=lambda: {"left": foot, "right": foot}),
                           objects=objects, beliefs=beliefs)


def step_back_distance(ctx, standing, from_z: float = 1.0) -> float:
    """The hands come down from ``from_z`` (m): above the deck, at a basket's handles."""
    current = {h: _hand(*T[:2, 3], from_z) for h, T in standing.items()}
    return _step_back_distance(ctx, standing, current)


def _hand(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def test_hands_at_the_deck_edge_below_its_top_step_back_until_clear():
    # the robot faces +y against a cart's long side (deck edge at y = -0.25); its
    # standing hands are beside its hips, 0.6 m up, right at the edge
    ctx = _ctx(-0.32, math.pi / 2, {"cart": CART}, {"cart": ObjectBelief(2.48, 0.0, 0.0)})
    standing = {"left_hand": _hand(2.19, -0.25, 0.61), "right_hand": _hand(2.77, -0.25, 0.61)}
    # clear means 8 cm outside the footprint: y < -0.33, reached after 0.10 m
    assert step_back_distance(ctx, standing) == pytest.approx(0.10)


def test_hands_clear_of_every_footprint_or_above_its_top_do_not_step_back():
    beliefs = {"cart": ObjectBelief(2.48, 0.0, 0.0)}
    ctx = _ctx(-0.6, math.pi / 2, {"cart": CART}, beliefs)
    away = {"left_hand": _hand(2.19, -0.53, 0.61), "right_hand": _hand(2.77, -0.53, 0.61)}
    assert step_back_distance(ctx, away) == 0.0
    above = {"left_hand": _hand(2.4, -0.1, 0.85)}  # over the deck but above its top
    assert step_back_distance(ctx, above) == 0.0
    door = {"kind": "door", "width_m": 0.9}  # no footprint in the model: ignored
    ctx = _ctx(-0.32, math.pi / 2, {"door": door}, {"door": ObjectBelief(2.48, 0.0, 0.0)})
    assert step_back_distance(ctx, {"left_hand": _hand(2.48, 0.0, 0.6)}) == 0.0
    shelf = {"kind": "shelf", "size_m": [0.4, 0.8, 1.6]}  # hands beside it, not above
    ctx = _ctx(-0.32, math.pi / 2, {"shelf": shelf}, {"shelf": ObjectBelief(2.48, 0.0, 0.0)})
    assert step_back_distance(ctx, {"left_hand": _hand(2.48, -0.25, 0.61)}) == 0.0


def test_the_belief_is_what_counts_and_the_step_back_is_bounded():
    standing = {"left_hand": _hand(2.48, -0.25, 0.61)}
    turned = {"cart": ObjectBelief(2.48, 0.0, math.pi / 2)}  # now 0.8 m deep along y
    ctx = _ctx(-0.32, math.pi / 2, {"cart": CART}, turned)
    assert step_back_distance(ctx, standing) == pytest.approx(0.25)  # y < -0.48
    ctx = _ctx(-0.32, math.pi / 2, {"cart": {**CART, "size_m": [3.0, 3.0, 0.75]}}, turned)
    assert step_back_distance(ctx, standing) == pytest.approx(0.4)


def test_a_failed_grasp_draws_back_closed_only_when_every_hand_closed_on_air():
    from csgc.strategies.release import _closed_on_nothing

    def ctx(reason, labels):
        return SimpleNamespace(memory=TaskMemory(release_reason=reason),
                               estimates={"grasp_state": labels},
                               phase=SimpleNamespace(arms="dual"))

    both_air = {"left_hand": "fail1", "right_hand": "fail1"}
    one_on_bar = {"left_hand": "fail2", "right_hand": "success"}
    assert _closed_on_nothing(ctx("grasp-failed", both_air))
    assert not _closed_on_nothing(ctx("grasp-failed", one_on_bar))  # jaws round a bar: open first
    assert not _closed_on_nothing(ctx("contact-lost", both_air))
    assert not _closed_on_nothing(ctx(None, both_air))


def test_the_step_back_clears_the_straight_way_down_from_the_raised_hands():
    # after putting a basket on the cart: the opened hands raised straight up above the
    # handles, 1.1 m up and 24 cm in front of the feet (over the deck), palms still facing
    # each other; the step back itself draws them back, far enough for the straight way
    # down to the standing poses (beside the hips) to pass clear of the deck's edge
    from csgc.strategies.release import way_down_step_back

    ctx = _ctx(-0.32, math.pi / 2, {"cart": CART}, {"cart": ObjectBelief(2.487, 0.0, 0.0)})
    raised = {"left_hand": _hand(2.19, -0.08, 1.14), "right_hand": _hand(2.72, -0.08, 1.11)}
    standing = {"left_hand": _hand(2.17, -0.237, 0.61), "right_hand": _hand(2.75, -0.232, 0.61)}
    assert step_back_distance(ctx, standing) == pytest.approx(0.10)  # the standing poses alone
    d = way_down_step_back(ctx, raised, standing)
    # the right hand's way comes below the deck's top + 5 cm (0.80 m) 62% of the way down,
    # at y = -0.174: 8 cm outside the deck (y < -0.33) needs more than 0.15 m (the paper
    # run stepped back these 0.20 m)
    assert d == pytest.approx(0.20)
    assert way_down_step_back(ctx, {h: _hand(T[0, 3], T[1, 3] - 0.3, T[2, 3])
                                    for h, T in raised.items()},
                              {h: _hand(T[0, 3], T[1, 3] - 0.3, T[2, 3])
                               for h, T in standing.items()}) == 0.0
