"""The pivot's tilt geometry and the vertical measured-hand correction (fast, no physics).

Truth probe behind them (22 kg shelf, tasks/shelf-move.yaml): with the tilt axis skewed
12 deg off the back edge, the far back corner was to rise only 1 cm; the arms, yielding
~1 cm under the weight, left both back corners on the floor (line contact) and each turn
spun the shelf about the back edge's middle instead of the pivot corner.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from csgc.control.port import ControllerPort
from csgc.strategies import pivot
from csgc.strategies.kinds.shelf import bottom_corners, rotate_about, tilt_axis

MODEL = {"size_m": [0.4, 0.8, 1.6]}


def test_tilt_lifts_the_other_back_corner_clear_of_the_arms_yield():
    """At the pivot's tilt the other back corner rises at least 2 cm (twice the far
    hand's measured yield under a 22 kg shelf), the pivot corner stays on the floor."""
    corners = bottom_corners(MODEL)
    for c, other in ((0, 1), (1, 0)):
        u = tilt_axis(MODEL, c, other)
        p = np.array([*corners[c], 0.0])
        T = rotate_about(np.eye(4), p, np.array([u[0], u[1], 0.0]), math.radians(pivot.TILT_DEG))
        lift = (T @ np.array([*corners[other], 0.0, 1.0]))[2]
        assert lift > 0.02, lift
        assert abs((T @ np.array([*corners[c], 0.0, 1.0]))[2]) < 1e-12


class _Hands:
    """A fake context whose measured hands sag ``yield_m`` below what is commanded."""

    def __init__(self, yield_m: float) -> None:
        self.yield_m = yield_m
        self.commanded = {"left_hand": np.eye(4), "right_hand": np.eye(4)}
        est = SimpleNamespace(frames={})
        self.controller = SimpleNamespace(dt=0.002, estimated=est,
                                          frames={h: h for h in self.commanded})
        self.port = ControllerPort(self.controller)
        self._refresh()

    def _refresh(self) -> None:
        for h, T in self.commanded.items():
            M = T.copy()
            M[2, 3] -= self.yield_m
            self.controller.estimated.frames[h] = M


def test_lift_correction_makes_up_for_the_yield_vertically_only():
    ctx = _Hands(yield_m=0.012)
    goal = np.eye(4)
    goal[:3, 3] = [0.5, 0.2, 1.03]
    goals = {"left_hand": goal, "right_hand": goal.copy()}
    correction = {h: 0.0 for h in goals}
    for _ in range(3000):  # 6 s at 2 ms
        targets, errors = pivot._lift_corrected(ctx, goals, correction)
        ctx.commanded = targets
        ctx._refresh()
    for h in goals:
        assert abs(correction[h] - 0.012) < 1e-4
        assert errors[h] < 1e-4
        assert np.allclose(targets[h][:2, 3], goal[:2, 3])  # nothing horizontal
        assert np.allclose(targets[h][:3, :3], goal[:3, :3])


def test_lift_correction_is_bounded_and_fades_out():
    ctx = _Hands(yield_m=0.5)  # an arm that cannot follow at all
    goal = np.eye(4)
    goals = {"left_hand": goal}
    correction = {"left_hand": 0.0}
    for _ in range(5000):
        targets, _ = pivot._lift_corrected(ctx, goals, correction)
        ctx.commanded = targets
        ctx._refresh()
    assert math.isclose(correction["left_hand"], pivot.OBJECT_SERVO_MAX_M)
    # putting down: held at the scale's fraction of where the fading began
    for scale in (1.0, 0.5, 0.0):
        targets, _ = pivot._lift_corrected(ctx, goals, correction, scale)
        assert math.isclose(targets["left_hand"][2, 3], scale * pivot.OBJECT_SERVO_MAX_M)
