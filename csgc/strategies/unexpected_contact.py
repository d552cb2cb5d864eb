"""Unexpected contact while pushing: the object met something the plan does not know.

Paper Sec. VI-B (a): the cart, pushed through the doorway, touched the door; the push
assumed the cart touched only the floor, so that contact was an unexpected contact
state change. The Contact-force Controller absorbs it (the hands are compliant about
the estimated push force, the footsteps follow the hands) and the Objective Motion is
not changed. This detector tells the push that it happened, from the wrist forces
alone: the force the hands push the object with along the planned direction, low-passed,
against the force the object needed so far (the resistance estimate).

An unexpected contact *starts* when the low-passed push force exceeds the expected one
by more than ``max(min_excess_n, excess_fraction * expected)`` for ``persist_s``; it
*ends* when the excess has stayed below half that bound for ``clear_s``. While a contact
lasts, the push keeps the resistance estimator's samples out (the hands then feel the
object and the obstacle together).

Units: N, s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass
class UnexpectedContactDetector:
    """Watches ``push_n`` (measured) against ``expected_n`` tick by tick.

    Attributes:
        min_excess_n: smallest excess force that counts (N).
        excess_fraction: excess as a fraction of the expected force that counts.
        persist_s: the excess must last this long to start a contact (s).
        clear_s: the excess must stay under half the bound this long to end it (s).
        cutoff_hz: low-pass of the measured push force (Hz): the gait rocks the hands'
            force at the step frequency (1.25 Hz).
    """

    min_excess_n: float = 3.0
    excess_fraction: float = 0.25
    persist_s: float = 0.4
    clear_s: float = 1.0
    cutoff_hz: float = 0.5
    in_contact: bool = False
    filtered_n: float | None = None
    max_excess_n: float = 0.0
    """Largest low-passed excess (N) of the samples that started no contact: below the
    bound, or in an excursion above it too short to start one. The margin the thresholds
    left on this push."""
    _above_since: float | None = field(default=None, repr=False)
    _below_since: float | None = field(default=None, repr=False)
    _t_last: float | None = field(default=None, repr=False)
    _excursion_max_n: float = field(default=0.0, repr=False)

    def bound_n(self, expected_n: float) -> float:
        """The excess (N) above which the push force means an unexpected contact."""
        return max(self.min_excess_n, self.excess_fraction * max(expected_n, 0.0))

    def excess_n(self, expected_n: float) -> float:
        """The low-passed push force minus ``expected_n`` (N); 0 before any sample."""
        return 0.0 if self.filtered_n is None else self.filtered_n - expected_n

    def reset_filter(self) -> None:
        """Forget the filtered force (e.g. while the push is not at cruise)."""
        self.filtered_n, self._t_last = None, None
        self._end_excursion(started=False)

    def _end_excursion(self, started: bool) -> None:
        """An excursion above the bound ends: it counts for ``max_excess_n`` unless it
        started a contact."""
        if self._above_since is not None and not started:
            self.max_excess_n = max(self.max_excess_n, self._excursion_max_n)
        self._above_since, self._excursion_max_n = None, 0.0

    def update(self, t: float, push_n: float, expected_n: float) -> str | None:
        """One sample at time ``t`` (s): ``"started"`` or ``"ended"`` on a change, else None."""
        if self.filtered_n is None or self._t_last is None:
            self.filtered_n = float(push_n)
        else:
            dt = max(0.0, t - self._t_last)
            a = 1.0 - math.exp(-2.0 * math.pi * self.cutoff_hz * dt)
            self.filtered_n += a * (float(push_n) - self.filtered_n)
        self._t_last = t
        excess, bound = self.excess_n(expected_n), self.bound_n(expected_n)
        if not self.in_contact:
            if excess <= bound:
                self._end_excursion(started=False)
                self.max_excess_n = max(self.max_excess_n, excess)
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
