"""The reach rises first when the straight way to the pre-grasp poses crosses a table."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from csgc.control.port import ControllerPort
from csgc.strategies.kinds import ObjectBelief
from csgc.strategies.reach import REACH_VIA_FRACTION, reach_vias

STAND = {"kind": "cart", "size_m": [0.8, 0.5, 0.8], "deck_height_m": 0.8}
BASKET = {"kind": "basket", "size_m": [0.3, 0.3, 0.25]}


def _T(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def _ctx(hands: dict, stand_x: float):
    wb = SimpleNamespace(T_world=lambda frame: hands[frame])
    ctl = SimpleNamespace(wb=wb, frames={h: h for h in hands}, estimated=None)
    return SimpleNamespace(port=ControllerPort(ctl), object_name="basket",
                           objects={"basket": BASKET, "stand": STAND},
                           beliefs={"basket": ObjectBelief(stand_x, 0.0, 0.0, 0.8),
                                    "stand": ObjectBelief(stand_x, 0.0, 0.0)})


def test_hands_below_the_deck_rise_before_they_go_over_it():
    # standing hands 0.6 m up, 15 cm before the deck's edge (x = 0.6); handles over it
    hands = {"right_hand": _T(0.45, -0.29, 0.61)}
    goals = {"right_hand": _T(1.0, -0.25, 1.05)}
    vias = reach_vias(_ctx(hands, stand_x=1.0), goals)
    via = vias["right_hand"]
    assert via[2, 3] == pytest.approx(1.05)  # at the pre-grasp height
    assert via[:2, 3] == pytest.approx([0.45 + REACH_VIA_FRACTION * 0.55, -0.29 + 0.01])
    # the way start -> via -> goal never goes through the deck (x >= 0.6 at z < 0.8)
    a, v, g = hands["right_hand"][:3, 3], via[:3, 3], goals["right_hand"][:3, 3]
    for p, q in ((a, v), (v, g)):
        for s in np.linspace(0.0, 1.0, 101):
            x, _, z = p + s * (q - p)
            assert x < 0.6 or z >= 0.8


def test_a_clear_way_and_the_task_object_itself_need_no_via():
    hands = {"right_hand": _T(0.45, -0.29, 0.61)}
    far = {"right_hand": _T(0.7, -0.25, 1.05)}
    assert reach_vias(_ctx(hands, stand_x=3.0), far) == {}  # nothing on the way
    ctx = _ctx(hands, stand_x=1.0)
    ctx.objects = {"basket": BASKET}  # only the object to grasp: its approach is the grasp's
    assert reach_vias(ctx, {"right_hand": _T(1.0, -0.25, 1.05)}) == {}
