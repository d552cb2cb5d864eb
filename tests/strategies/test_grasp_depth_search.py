"""The search across the basket's bars: where the palms meet the bars moves the belief
along the approach axes (the odometry error the bar-search along the bars cannot see)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest

from csgc.robots import load_robot
from csgc.strategies.grasp import Grasp, depth_touch_m
from csgc.strategies.grasp_attempts import GraspAttempt
from csgc.strategies.kinds import ObjectBelief, behaviour_for

BASKET = {"kind": "basket", "size_m": [0.3, 0.3, 0.25],
          "handles": {"spacing_m": 0.35, "height_m": 0.25},
          "pose": {"xyz": [2.5, -1.5, 0.8], "yaw_deg": -90}}
HANDS = ("left_hand", "right_hand")


def _end_search(belief: ObjectBelief, touched: dict[str, float]) -> tuple[Grasp, list]:
    """Run the end of a depth search whose hands touched at ``touched`` (m beyond their
    grasp frames along their approach), with a fake context; returns the strategy and the
    emitted events."""
    kind = behaviour_for("basket")
    grasps = kind.grasp_frames(BASKET, belief, HANDS)
    events = []
    moves = []
    ctx = SimpleNamespace(object=BASKET, object_name="basket", beliefs={"basket": belief},
                          robot=load_robot("hrp2box"),
                          t=1.0, task=SimpleNamespace(name="t"),
                          emit=lambda t, type_, **f: events.append((type_, f)))
    g = Grasp()
    g.kind, g.hands, g.grasps = kind, HANDS, grasps
    g.depth_search_m = kind.depth_search_m
    g.motion = SimpleNamespace(move=lambda ctx, goals, **kw: moves.append(goals))
    g.search = SimpleNamespace(touched=touched,
                               dirs={h: grasps[h][:3, 0].copy() for h in HANDS})
    g.attempt = GraspAttempt(t=1.0, believed=belief.as_list(), handles_m={})
    g._end_depth_search(ctx)
    assert g.depth_searched and g.stage.is_("approach")
    # the search is part of the grasp's record (the evidence if the grasps keep failing)
    assert g.attempt.searches[-1].name == "across-bars"
    assert g.attempt.searches[-1].touched_m == touched
    assert set(moves[-1]) == set(HANDS)
    return g, events


def test_a_basket_displaced_across_its_bars_is_found_by_the_palms():
    # the paper experiment's case: the basket (yaw -90 deg, bars along world -y) is really
    # 2.3 cm towards world -x of the belief, i.e. 2.3 cm along the left hand's approach
    # (the basket's -y = world -x) and against the right hand's
    belief = ObjectBelief(2.5, -1.5, math.radians(-90.0), 0.8)
    touch = depth_touch_m(load_robot("hrp2box"))
    g, events = _end_search(belief, {"left_hand": touch + 0.023, "right_hand": touch - 0.023})
    assert belief.x == pytest.approx(2.5 - 0.023, abs=1e-9)
    assert belief.y == pytest.approx(-1.5, abs=1e-9)
    assert belief.yaw == pytest.approx(math.radians(-90.0))
    assert events[-1][0] == "belief_relocalised" and events[-1][1]["by"] == "depth-touch"
    # the corrected grasps put the left hand 2.3 cm further along world -x
    assert g.grasps["left_hand"][0, 3] == pytest.approx(2.5 + 0.175 - 0.023, abs=1e-9)


def test_a_centred_basket_is_left_where_it_is():
    belief = ObjectBelief(0.8, 0.0, 0.0, 0.8)
    touch = depth_touch_m(load_robot("hrp2box"))
    _end_search(belief, {"left_hand": touch, "right_hand": touch})
    assert (belief.x, belief.y) == pytest.approx((0.8, 0.0), abs=1e-12)


def test_one_touching_hand_alone_moves_the_belief():
    belief = ObjectBelief(0.8, 0.0, 0.0, 0.8)
    touch = depth_touch_m(load_robot("hrp2box"))
    _end_search(belief, {"right_hand": touch + 0.01})  # right approaches along +y
    assert (belief.x, belief.y) == pytest.approx((0.8, 0.01), abs=1e-12)


def test_no_touch_keeps_the_belief_and_says_so():
    belief = ObjectBelief(0.8, 0.0, 0.0, 0.8)
    _, events = _end_search(belief, {})
    assert (belief.x, belief.y) == (0.8, 0.0)
    assert events[-1][0] == "depth_touch_not_found"


def test_depth_touch_matches_the_hrp2box_hand():
    # the palm's face 48 mm behind the grasp point (robot.yaml, checked against the URDF
    # in tests/sim/test_robot_description.py); the reference bar of 32 mm meets it 32 mm on
    assert depth_touch_m(load_robot("hrp2box")) == pytest.approx(0.032)
    for kind in ("basket", "cart"):
        assert behaviour_for(kind).depth_search_m > 0.032 + 0.03
