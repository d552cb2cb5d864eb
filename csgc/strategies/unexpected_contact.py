"""Unexpected contact while pushing: the object met something the plan does not know.

Paper Sec. VI-B (a): the cart, pushed through the doorway, touched the door; the push
assumed the cart touched only the floor, so that contact was an unexpected contact
state change. The Contact-force Controller absorbs it (the hands are compliant about
the estimated push force, the footsteps follow the hands) and the Objective Motion is
not changed. This detector tells the push that it happened, from the wrist forces
alone: the planar force the hands push the object with, against what the object
needed so far.

The force error is a vector in the path frame: along the planned direction, the push
force minus the resistance estimate; across it, the lateral force minus its own
baseline (the lateral force the gait's sway leaves on the object, learned while nothing
is touched). A door leaf the cart brushes against pushes it sideways at least as much
as it holds it back (measured on the paper experiment: 2.4 N along, 2.4 N across, for a
leaf swinging from 70 to 81 deg), so both components count.

Both are averaged over one gait cycle (``window_s``, two steps): the walk rocks the
hands' force at the step frequency by several newtons (measured: +-3.5 N along and
+-5 N across at 0.8 s steps), far more than a grazing contact adds, and an average over
whole cycles removes that rocking (to 0.4 N along, 0.5 N across over 23 s of cruise).

An unexpected contact *starts* when the error's magnitude exceeds
``max(min_excess_n, excess_fraction * expected)`` and its component along the push at
least ``along_share`` of that bound, for ``persist_s``: whatever the object meets resists
its motion, while a change of the lateral force alone is the push steering the object
(measured with ``--noise`` on the paper experiment: 1.6 N across and 0.16 N along, 21 s
before the cart reached the leaf, as the push brought back a cart that had started 1.6
deg off its path). It *ends* when the magnitude has stayed below half the bound for
``clear_s``.

Over a window, what counts is the impulse: a knock of ``bound * window_s`` (1.3 N s at
the 0.8 N bound) or more within one gait cycle starts a contact. The paper experiment's
leaf is a series of such knocks (a few ms at 45-237 N each, the leaf swinging away and
the cart catching up), 1.2-2.4 N averaged along the push. The bound leaves a margin of
about 2 over what the calm cruise showed: at most 0.43 N along the push before the leaf
(0.42 N with ``--noise``), and 0.29 N on ``tasks/cart-push.yaml`` with ``--noise``. While a contact lasts, the
push keeps the resistance estimator's samples out (the hands then feel the object and
the obstacle together) and the lateral baseline is frozen.

Units: N, s.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field


@dataclass
class UnexpectedContactDetector:
    """Watches the measured planar push against the expected one, tick by tick.

    Attributes:
        window_s: averaging window (s): the gait cycle (the push sets it from the gait
            timing; 1.6 s is two 0.8 s steps).
        min_excess_n: smallest force error that counts (N).
        excess_fraction: force error as a fraction of the expected force that counts.
        along_share: the error along the push must reach this share of the bound too,
            to start a contact.
        persist_s: the error must last this long to start a contact (s).
        clear_s: the error must stay under half the bound this long to end it (s).
        lateral_tau_s: time constant (s) with which the lateral baseline follows the
            averaged lateral force while nothing is touched.
    """

    window_s: float = 1.6
    min_excess_n: float = 0.8
    excess_fraction: float = 0.06
    along_share: float = 0.75
    persist_s: float = 0.4
    clear_s: float = 1.0
    lateral_tau_s: float = 6.0
    in_contact: bool = False
    filtered_n: float | None = None
    """The push force along the planned direction averaged over the window (N); None
    until the window is full."""
    filtered_lateral_n: float | None = None
    """The lateral force averaged over the window (N, positive to the left of the
    planned direction); None until the window is full."""
    lateral_baseline_n: float | None = None
    """The averaged lateral force of the calm push (N)."""
    max_excess_n: float = 0.0
    """Largest force error (N) of the samples that started no contact: below the bound,
    or in an excursion above it too short to start one. The margin the thresholds left
    on this push."""
    _samples: deque = field(default_factory=deque, repr=False)
    _sums: list = field(default_factory=lambda: [0.0, 0.0], repr=False)
    _above_since: float | None = field(default=None, repr=False)
    _below_since: float | None = field(default=None, repr=False)
    _t_last: float | None = field(default=None, repr=False)
    _dt: float = field(default=0.0, repr=False)
    """The time since the sample before (s)."""
    _excursion_max_n: float = field(default=0.0, repr=False)

    def bound_n(self, expected_n: float) -> float:
        """The force error (N) above which the push means an unexpected contact."""
        return max(self.min_excess_n, self.excess_fraction * max(expected_n, 0.0))

    def along_excess_n(self, expected_n: float) -> float:
        """The averaged push force minus ``expected_n`` (N); 0 before the window is full."""
        return 0.0 if self.filtered_n is None else self.filtered_n - expected_n

    def lateral_excess_n(self) -> float:
        """The averaged lateral force minus its baseline (N); 0 before the window is full."""
        if self.filtered_lateral_n is None or self.lateral_baseline_n is None:
            return 0.0
        return self.filtered_lateral_n - self.lateral_baseline_n

    def excess_n(self, expected_n: float) -> float:
        """The magnitude of the planar force error (N); 0 before the window is full."""
        return math.hypot(self.along_excess_n(expected_n), self.lateral_excess_n())

    def reset_filter(self) -> None:
        """Forget the averaged forces and the baseline (e.g. while the push is not at
        cruise)."""
        self._samples.clear()
        self._sums = [0.0, 0.0]
        self.filtered_n = self.filtered_lateral_n = self.lateral_baseline_n = None
        self._t_last = None
        self._end_excursion(started=False)

    def _end_excursion(self, started: bool) -> None:
        """An excursion above the bound ends: it counts for ``max_excess_n`` unless it
        started a contact."""
        if self._above_since is not None and not started:
            self.max_excess_n = max(self.max_excess_n, self._excursion_max_n)
        self._above_since, self._excursion_max_n = None, 0.0

    def _average(self, t: float, push_n: float, lateral_n: float) -> bool:
        """Add a sample to the window; True once it spans ``window_s``."""
        self._dt = dt = 0.0 if self._t_last is None else max(0.0, t - self._t_last)
        self._t_last = t
        self._samples.append((t, float(push_n), float(lateral_n)))
        self._sums[0] += float(push_n)
        self._sums[1] += float(lateral_n)
        while self._samples and t - self._samples[0][0] >= self.window_s:
            _, a, b = self._samples.popleft()
            self._sums[0] -= a
            self._sums[1] -= b
        if t - self._samples[0][0] < self.window_s - 1.5 * dt:
            return False  # the window is not full yet
        n = len(self._samples)
        self.filtered_n, self.filtered_lateral_n = self._sums[0] / n, self._sums[1] / n
        return True

    def update(self, t: float, push_n: float, expected_n: float,
               lateral_n: float = 0.0) -> str | None:
        """One sample at time ``t`` (s): the push force along the planned direction and
        the lateral force (N); ``"started"`` or ``"ended"`` on a change, else None."""
        if not self._average(t, push_n, lateral_n):
            return None
        if self.lateral_baseline_n is None:
            self.lateral_baseline_n = self.filtered_lateral_n
        excess, bound = self.excess_n(expected_n), self.bound_n(expected_n)
        if not self.in_contact:
            resisted = self.along_excess_n(expected_n) >= self.along_share * bound
            if excess <= bound or not resisted:
                self._end_excursion(started=False)
                self.max_excess_n = max(self.max_excess_n, excess)
                self.lateral_baseline_n += (self._dt / self.lateral_tau_s) * (
                    self.filtered_lateral_n - self.lateral_baseline_n)
                return None
            if self._above_since is None:
                self._above_since = t
            self._excursion_max_n = max(self._excursion_max_n, excess)
            if t - self._above_since >= self.persist_s:
                self._end_excursion(started=True)
                self.in_contact, self._below_since = True, None
                return "started"
            return None
        if excess >= 0.5 * bound:
            self._below_since = None
            return None
        if self._below_since is None:
            self._below_since = t
        if t - self._below_since >= self.clear_s:
            self.in_contact, self._above_since = False, None
            return "ended"
        return None
