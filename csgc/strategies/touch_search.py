"""A guarded slide of the hands: each hand moves along its own direction and stops at its
first touch, read from the wrist force sensor (no simulator state).

Used by the grasp strategy (:mod:`csgc.strategies.grasp`) to locate a handle the robot
knows only through its odometry: the open jaws slide along a bar until a finger meets
the end of the notch under it, or along the approach until the bar meets the palm.
Where each hand stopped, relative to where it started, is then compared with the
object kind's geometry.

Touch detection: the wrist force against the slide direction (N, world, > 0 pushes the
hand back) is low-passed (time constant ``FORCE_TAU_S``); its value ``BIAS_S`` after
the slide starts is the bias (hand weight, sensor offset; the hands have then moved well
under a millimetre); a touch is ``TOUCH_TICKS`` consecutive ticks at or above
``CONTACT_FORCE_N`` over the bias. A touched hand is held where it is (its measured
pose). Frames: the controller's world (odometry) frame, metres, seconds.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

CONTACT_FORCE_N = 1.0
"""Filtered wrist force against the slide, over the bias, that makes a touch (N)."""
FORCE_TAU_S = 0.02
"""Time constant of the low-pass on the wrist force along the slide (s). Single raw
samples against a single-sample bias fired the 1 N threshold on the first tick (sensor
noise and the hands starting to move), so a search ended where it started whatever the
geometry."""
BIAS_S = 0.1
"""The bias is the filtered force at this time after the slide starts; no touch before (s)."""
TOUCH_TICKS = 3
"""Consecutive ticks above the threshold that make a touch."""


class TouchSearch:
    """Slide hands from ``starts`` along ``directions`` by up to ``distance_m``.

    Attributes:
        touched: {hand: distance (m) of the measured hand from its start frame along its
            direction at the touch}; hands absent did not touch.
    """

    def __init__(self, ctx: Any, hand_motion: Any, starts: Mapping[str, np.ndarray],
                 directions: Mapping[str, np.ndarray], distance_m: float,
                 speed_mps: float) -> None:
        self.starts = {h: np.asarray(T, dtype=float) for h, T in starts.items()}
        self.dirs = {h: np.asarray(d, dtype=float) / np.linalg.norm(d)
                     for h, d in directions.items()}
        self.motion = hand_motion
        self.hands = tuple(self.starts)
        self.force = {h: self._push(ctx, h) for h in self.hands}
        self.bias: dict[str, float] | None = None
        self.above = {h: 0 for h in self.hands}
        self.touched: dict[str, float] = {}
        self.t0 = self._t_prev = ctx.t
        goals = {}
        for h, T in self.starts.items():
            G = T.copy()
            G[:3, 3] += distance_m * self.dirs[h]
            goals[h] = G
        self.motion.move(ctx, goals, speed_mps=speed_mps, min_s=0.5)

    def _push(self, ctx: Any, hand: str) -> float:
        """Wrist force against the hand's slide direction (N; > 0 pushes the hand back)."""
        from csgc.strategies import motion

        return -float(motion.hand_force_world(ctx, hand) @ self.dirs[hand])

    def tick(self, ctx: Any) -> bool:
        """One control tick (after ``hand_motion.tick``); True when every hand touched or
        the slide is over."""
        from csgc.strategies import motion

        dt = max(ctx.t - self._t_prev, 0.0)
        self._t_prev = ctx.t
        a = 1.0 - float(np.exp(-dt / FORCE_TAU_S))
        for h in self.hands:
            self.force[h] += a * (self._push(ctx, h) - self.force[h])
        if self.bias is None:
            if ctx.t - self.t0 < BIAS_S:
                return False
            self.bias = dict(self.force)
        for h in self.hands:
            if h in self.touched:
                continue
            if self.force[h] - self.bias[h] < CONTACT_FORCE_N:
                self.above[h] = 0
                continue
            self.above[h] += 1
            if self.above[h] < TOUCH_TICKS:
                continue
            T = motion.measured_hand(ctx, h)
            self.touched[h] = float((T[:3, 3] - self.starts[h][:3, 3]) @ self.dirs[h])
            self.motion.move(ctx, {h: T}, speed_mps=0.02, min_s=0.2)  # stop there
        return len(self.touched) == len(self.hands) or self.motion.done(ctx)
