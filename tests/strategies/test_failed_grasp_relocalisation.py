"""A failed shelf grasp re-locates the shelf from the hand that did close on its bar (bar
centre from the hand's pose and its two jaw encoders), so the re-grasp goes to where the
bars are rather than repeating the same miss."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from csgc.control.port import ControllerPort
from csgc.robots import load_robot
from csgc.strategies import motion
from csgc.strategies.grasp import relocalise_from_closed_hands
from csgc.strategies.kinds import ObjectBelief, behaviour_for
from csgc.strategies.kinds.shelf import handle_in_hand

SHELF = {"kind": "shelf", "size_m": [0.4, 0.8, 1.6], "grasp_height_m": 1.0,
         "pose": {"xyz": [5.8, 0.0, 0.0], "yaw_deg": 0}}
HANDS = ("left_hand", "right_hand")


def _jaws_for(geometry, radius: float, dx: float, dz: float) -> tuple[float, float]:
    """(thumb, fingers) angles of two jaws closed on a bar centred ``dx`` beyond the grasp
    point along the approach and ``dz`` along the closing axis (the planar jaw model of
    :func:`handle_in_hand`, inverted)."""
    d, a = float(geometry.hinge_offset_m), float(geometry.hinge_to_grasp_m) + dx
    rho = radius + float(geometry.finger_radius_m)
    thumb = math.acos(rho / math.hypot(a, d - dz)) - math.atan2(a, d - dz)
    fingers = math.acos(rho / math.hypot(a, d + dz)) - math.atan2(a, d + dz)
    return thumb, fingers


def _ctx(belief: ObjectBelief, true_pose: tuple[float, float, float], monkeypatch):
    """A fake context whose hands went to the grasp frames of ``belief`` (their measured
    poses) and closed on the bars of a shelf really at ``true_pose``."""
    robot = load_robot("hrp2box")
    kind = behaviour_for("shelf")
    radius = 0.5 * float(robot.handle_diameter_m)
    measured = kind.grasp_frames(SHELF, belief, HANDS)
    true_bars = kind.bar_frames(SHELF, ObjectBelief(*true_pose), HANDS)
    # the left hand's outer jaw stopped on the side panel (angles measured in the paper
    # run's fail2: the fingers' jaw held open at its limit); the right one closed on its bar
    hand_q = {"left_hand": np.array([0.04, -0.313])}
    bar = np.linalg.inv(measured["right_hand"]) @ np.append(true_bars["right_hand"][:3, 3], 1.0)
    hand_q["right_hand"] = np.array(_jaws_for(robot.hand_geometry, radius, bar[0], bar[2]))
    fit = handle_in_hand(robot.hand_geometry, radius, *hand_q["right_hand"])
    assert fit == pytest.approx((bar[0], bar[2]), abs=1e-9)  # the inversion holds
    assert handle_in_hand(robot.hand_geometry, radius, *hand_q["left_hand"]) is None
    events = []
    frames = {h: f"frame_{h}" for h in HANDS}
    controller = SimpleNamespace(
        frames=frames,
        estimated=SimpleNamespace(frames={frames[h]: measured[h] for h in HANDS}))
    monkeypatch.setattr(motion, "heading_drift", lambda ctx: 0.004)
    return SimpleNamespace(object=SHELF, object_name="shelf", beliefs={"shelf": belief},
                           robot=robot, port=ControllerPort(controller), t=1.0,
                           frame=SimpleNamespace(hand_q=hand_q),
                           task=SimpleNamespace(name="t"),
                           emit=lambda t, type_, **f: events.append((type_, f))), kind, events


def test_the_hand_on_its_bar_moves_the_belief_to_where_the_bars_are(monkeypatch):
    # the shelf really 2 cm to the right of the belief and 2 cm nearer: the right bar sits
    # 2.8 cm short of the grasp point and 1.3 cm across in the right jaws (paper run, truth:
    # 2.9-3.2 and 1.4-1.8 cm), the left hand's outer jaw is on the side panel
    belief = ObjectBelief(5.8, 0.0, 0.0)
    ctx, kind, events = _ctx(belief, (5.78, -0.02, 0.0), monkeypatch)
    moved = relocalise_from_closed_hands(ctx, kind, HANDS,
                                         {"left_hand": "fail2", "right_hand": "success"})
    assert moved
    assert (belief.x, belief.y) == pytest.approx((5.78, -0.02), abs=1e-9)
    assert belief.yaw == 0.0  # the heading is kept (the IMU's business)
    assert belief.heading_drift_rad == 0.004  # measured in the present odometry frame
    assert events[-1][0] == "belief_relocalised"
    assert events[-1][1]["by"] == "failed-grasp-bars" and events[-1][1]["hands"] == ["right_hand"]


def test_no_hand_on_its_bar_leaves_the_belief_alone(monkeypatch):
    belief = ObjectBelief(5.8, 0.0, 0.0)
    ctx, kind, events = _ctx(belief, (5.78, -0.02, 0.0), monkeypatch)
    assert not relocalise_from_closed_hands(ctx, kind, HANDS,
                                            {"left_hand": "fail2", "right_hand": "fail1"})
    assert (belief.x, belief.y, belief.yaw) == (5.8, 0.0, 0.0) and not events
    # a hand that reads success but whose jaw angles fit no two-jaw contact is not used
    ctx.frame.hand_q["right_hand"] = np.array([1.2, 1.2])
    assert not relocalise_from_closed_hands(ctx, kind, HANDS,
                                            {"left_hand": "fail2", "right_hand": "success"})
    assert (belief.x, belief.y) == (5.8, 0.0)
