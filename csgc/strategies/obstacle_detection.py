"""A push blocked by something fixed: the force rises and the object stops advancing.

Paper Sec. V-C (b-1): the pushed object meets an obstacle the task file does not know.
Unlike a touch the Contact-force Controller absorbs (the cart brushing a door leaf,
:mod:`csgc.strategies.unexpected_contact`), a fixed obstacle stops the object: the hands
push much harder than the object's resistance needs, and the object's believed pose (from
the measured hands) no longer follows the plan. :class:`BlockedPushDetector` watches both,
from the wrist forces and the belief only (never the simulator's contact list):

- *force*: the push force along the planned direction (measured, low-passed with
  ``cutoff_hz``) exceeds the expected one (the resistance estimate) by more than
  ``max(min_excess_n, excess_fraction * expected)``;
- *no progress*: over the last ``window_s`` the believed pose advanced along the planned
  direction by less than ``stall_fraction`` of what the plan advanced, and the plan
  advanced at least ``min_planned_advance_m``.

Both must hold together for ``persist_s``; then :meth:`BlockedPushDetector.update` returns
True, once (until :meth:`BlockedPushDetector.reset`). The fields' defaults are the
thresholds the push uses (this class is their one place).

Units: N, m, s. Positions: the controller's world (odometry) frame, planar.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np


@dataclass
class BlockedPushDetector:
    """Tick-by-tick watch of a push for a fixed obstacle.

    Attributes:
        min_excess_n: smallest excess force (N) that counts.
        excess_fraction: excess as a fraction of the expected push force that counts.
        window_s: the window over which the planned and believed advances are compared (s).
        stall_fraction: the believed advance below this fraction of the planned one is
            "no progress".
        min_planned_advance_m: the plan must advance at least this much over the window
            (m) for a stall to count (the plan holding still is not a blocked push).
        persist_s: both conditions must hold this long (s).
        cutoff_hz: low-pass of the measured push force (Hz): the gait rocks the hands'
            force at the step frequency (1.25 Hz).
    """

    min_excess_n: float = 8.0
    excess_fraction: float = 0.5
    window_s: float = 0.6
    stall_fraction: float = 0.3
    min_planned_advance_m: float = 0.03
    persist_s: float = 0.2
    cutoff_hz: float = 1.0
    fired: bool = False
    filtered_n: float | None = None
    onset_t: float | None = None
    """When both conditions began to hold for the detection that fired (s)."""
    max_excess_ratio_moving: float = 0.0
    """Largest excess / bound seen while the object kept up with the plan (not stalled):
    the margin the force threshold left on this push."""
    min_advance_ratio_forced: float = math.inf
    """Smallest believed / planned advance seen while the force was above its bound
    without a detection: the margin the stall threshold left."""
    _history: deque = field(default_factory=deque, repr=False)
    _since: float | None = field(default=None, repr=False)
    _t_last: float | None = field(default=None, repr=False)

    def bound_n(self, expected_n: float) -> float:
        """The excess (N) above which the push force counts."""
        return max(self.min_excess_n, self.excess_fraction * max(expected_n, 0.0))

    def reset(self) -> None:
        """Forget everything (a new plan starts)."""
        self.fired, self.filtered_n, self.onset_t = False, None, None
        self._history.clear()
        self._since, self._t_last = None, None

    def advances(self) -> tuple[float, float] | None:
        """(planned, believed) advance (m) along the latest planned direction over the
        window, or None before the window is full."""
        if len(self._history) < 2 or self._history[-1][0] - self._history[0][0] < \
                self.window_s - 1e-9:
            return None
        _, p0, b0, _ = self._history[0]
        _, p1, b1, d = self._history[-1]
        return float((p1 - p0) @ d), float((b1 - b0) @ d)

    def update(self, t: float, push_n: float, expected_n: float, planned_xy, believed_xy,
               direction) -> bool:
        """One sample at time ``t`` (s): ``push_n`` the measured push along ``direction``
        (N), ``expected_n`` the resistance estimate (N), ``planned_xy`` / ``believed_xy``
        the object's planned and believed positions (m), ``direction`` the planned unit
        direction (2,). True once, when the push is found blocked."""
        if self.filtered_n is None or self._t_last is None:
            self.filtered_n = float(push_n)
        else:
            a = 1.0 - math.exp(-2.0 * math.pi * self.cutoff_hz * max(0.0, t - self._t_last))
            self.filtered_n += a * (float(push_n) - self.filtered_n)
        self._t_last = t
        self._history.append((t, np.asarray(planned_xy, float)[:2].copy(),
                              np.asarray(believed_xy, float)[:2].copy(),
                              np.asarray(direction, float)[:2].copy()))
        while len(self._history) > 2 and self._history[1][0] <= t - self.window_s + 1e-9:
            self._history.popleft()
        if self.fired:
            return False
        ratio = (self.filtered_n - expected_n) / self.bound_n(expected_n)
        adv = self.advances()
        planned_moves = adv is not None and adv[0] >= self.min_planned_advance_m
        stalled = planned_moves and adv[1] < self.stall_fraction * adv[0]
        if planned_moves and not stalled:
            self.max_excess_ratio_moving = max(self.max_excess_ratio_moving, ratio)
        if ratio > 1.0 and planned_moves and not stalled:
            self.min_advance_ratio_forced = min(self.min_advance_ratio_forced, adv[1] / adv[0])
        if not (ratio > 1.0 and stalled):
            self._since = None
            return False
        if self._since is None:
            self._since = t
        if t - self._since >= self.persist_s:
            self.fired, self.onset_t = True, self._since
            return True
        return False
