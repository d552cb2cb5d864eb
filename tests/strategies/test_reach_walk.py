"""The reach walks the planned path waypoint by waypoint and replans from the beliefs."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest

from csgc.strategies import motion
from csgc.strategies.kinds import ObjectBelief
from csgc.strategies.reach import Reach
from csgc.strategies.walk_path import legs_clear, world_obstacles

CART = {"kind": "cart", "size_m": [0.8, 0.5, 0.75], "deck_height_m": 0.75}
STAND = {"kind": "cart", "size_m": [0.8, 0.5, 0.8], "deck_height_m": 0.8}
BASKET = {"kind": "basket", "size_m": [0.3, 0.3, 0.25]}
SHELF = {"kind": "shelf", "size_m": [0.4, 0.8, 1.6]}
ROOM = SimpleNamespace(min_xy_m=(-1.0, -3.0), max_xy_m=(7.0, 3.0), wall_height_m=2.5)


@pytest.fixture
def walked(monkeypatch):
    """The walks the reach commands; the robot stands where the last one ended."""
    log = {"walks": [], "here": (1.8, 0.0, 0.0)}

    def walk_to(ctx, pose):
        log["walks"].append(tuple(pose))

    monkeypatch.setattr(motion, "walk_to", walk_to)
    monkeypatch.setattr(motion, "mid_feet_pose", lambda ctx: log["here"])
    return log


def _ctx():
    events = []
    ctx = SimpleNamespace(
        t=0.0, task=SimpleNamespace(name="carry"), object_name="basket", room=ROOM, odometry_map=None,
        objects={"basket": BASKET, "cart": CART, "stand": STAND, "shelf": SHELF},
        beliefs={"basket": ObjectBelief(2.5, -1.5, -math.pi / 2, 0.8),
                 "cart": ObjectBelief(2.5, 0.0, 0.0), "stand": ObjectBelief(2.5, -1.73, math.pi),
                 "shelf": ObjectBelief(5.0, 0.35, math.pi / 2)},
        port=SimpleNamespace(config=SimpleNamespace(limits=None)), emit=lambda t, type_, **f: events.append((type_, f)))
    return ctx, events


def _reach(stance):
    r = Reach()
    r.stance, r.blocked, r.walk_plan, r.walks_done = stance, False, None, 0
    return r


def test_the_reach_walks_the_waypoints_in_turn(walked):
    ctx, events = _ctx()
    stance = (2.5, -1.26, -math.pi / 2)
    r = _reach(stance)
    assert r._plan_walk(ctx, walked["here"], replan=False)
    r._start_next_walk(ctx)
    assert len(r.walk_plan.targets) >= 2  # round the cart
    while r.walks_done < len(r.walk_plan.targets):
        walked["here"] = walked["walks"][-1]
        assert r._next_walk(ctx) is None
    assert walked["walks"] == r.walk_plan.targets
    assert walked["walks"][-1] == pytest.approx(stance)
    kinds = [e for e, _ in events]
    assert kinds.count("walk_path") == 1 and kinds.count("walk_planned") == len(walked["walks"])


def test_a_belief_that_changes_on_the_way_replans_the_rest(walked):
    ctx, events = _ctx()
    r = _reach((2.5, -1.26, -math.pi / 2))
    r._plan_walk(ctx, walked["here"], replan=False)
    r._start_next_walk(ctx)
    walked["here"] = walked["walks"][-1]
    first = list(r.walk_plan.path)
    # the cart is now believed 0.2 m nearer the way (a relocalisation, say)
    ctx.beliefs["cart"] = ObjectBelief(2.5, -0.2, 0.0)
    assert not legs_clear(r.walk_plan.remaining(1, walked["here"]), world_obstacles(ctx))
    assert r._next_walk(ctx) is None
    replans = [f for e, f in events if e == "walk_path" and f["replan"]]
    assert len(replans) == 1 and r.walk_plan.path != first
    assert legs_clear(r.walk_plan.path, world_obstacles(ctx))


def test_a_belief_that_shuts_the_way_on_the_way_ends_the_walk(walked):
    ctx, events = _ctx()
    r = _reach((2.5, -1.26, -math.pi / 2))
    r._plan_walk(ctx, walked["here"], replan=False)
    r._start_next_walk(ctx)
    walked["here"] = walked["walks"][-1]
    n_walks = len(walked["walks"])
    # 0.35 m: 0.88 m left between the cart and the stand, the stance between them
    ctx.beliefs["cart"] = ObjectBelief(2.5, -0.35, 0.0)
    assert r._next_walk(ctx) == "way-blocked"
    assert len(walked["walks"]) == n_walks  # no further walk
    refused = [f for e, f in events if e == "walk_refused"]
    assert refused and refused[0]["replan"] and "cart" in refused[0]["blocked_by"]
    assert "stand" in refused[0]["blocked_by"]


def test_no_path_refuses_with_the_objects_that_close_the_way(walked):
    ctx, events = _ctx()
    # a shelf across the way between the cart and the stand, the cart and the stand
    # touching the walls' zones: the stance beyond is closed off
    ctx.room = SimpleNamespace(min_xy_m=(-1.0, -2.2), max_xy_m=(7.0, 0.8), wall_height_m=2.5)
    ctx.beliefs["shelf"] = ObjectBelief(2.5, -0.85, math.pi / 2)
    ctx.beliefs["stand"] = ObjectBelief(2.5, -1.73, math.pi)
    ctx.beliefs["basket"] = ObjectBelief(4.0, -1.5, -math.pi / 2, 0.8)
    r = _reach((4.0, -1.0, -math.pi / 2))
    walked["here"] = (1.0, -1.0, 0.0)
    assert not r._plan_walk(ctx, walked["here"], replan=False)
    assert r.blocked and walked["walks"] == []
    refused = [f for e, f in events if e == "walk_refused"]
    assert refused and "shelf" in refused[0]["blocked_by"]
    assert "'shelf'" in r.failure_reason and "close" in r.failure_reason
    assert "basket" not in refused[0]["blocked_by"]
