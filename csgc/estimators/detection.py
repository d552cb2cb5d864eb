"""A threshold detector with hysteresis and a minimum duration (for noisy signals).

Used by the tumbling, rising and landing detectors: the condition must hold
continuously for ``min_duration_s`` before the detector fires, and once a candidate
is running it is cancelled only when the signal leaves the hysteresis band.
"""

from __future__ import annotations


class PersistentThreshold:
    """Fires when ``value`` stays beyond ``on_threshold`` for ``min_duration_s``.

    Args:
        on_threshold: value beyond which a candidate detection starts.
        off_threshold: a running candidate (or an unlatched detection) is cancelled
            only when the value comes back beyond this (hysteresis band). For
            ``above=True`` it must be <= ``on_threshold``.
        min_duration_s: persistence required before firing, s.
        above: detect ``value >= on`` (True) or ``value <= on`` (False).
        latch: once fired, stay fired until :meth:`reset`.

    Attributes after firing: ``onset_t`` (start of the successful candidate, s) and
    ``fired_t`` (time of detection, s).
    """

    def __init__(
        self,
        on_threshold: float,
        off_threshold: float,
        min_duration_s: float,
        above: bool = True,
        latch: bool = True,
    ) -> None:
        if above and off_threshold > on_threshold:
            raise ValueError("for above=True, off_threshold must be <= on_threshold")
        if not above and off_threshold < on_threshold:
            raise ValueError("for above=False, off_threshold must be >= on_threshold")
        if min_duration_s < 0:
            raise ValueError("min_duration_s must be >= 0")
        self.on_threshold = float(on_threshold)
        self.off_threshold = float(off_threshold)
        self.min_duration_s = float(min_duration_s)
        self.above = above
        self.latch = latch
        self.reset()

    def reset(self) -> None:
        self.active = False
        self.candidate_t: float | None = None
        self.onset_t: float | None = None
        self.fired_t: float | None = None

    def _beyond_on(self, v: float) -> bool:
        return v >= self.on_threshold if self.above else v <= self.on_threshold

    def _beyond_off(self, v: float) -> bool:
        return v < self.off_threshold if self.above else v > self.off_threshold

    def update(self, t: float, value: float, enabled: bool = True) -> bool:
        """Feed one sample; ``enabled=False`` cancels a running candidate. Returns ``active``."""
        if self.active and self.latch:
            return True
        if not enabled:
            self.candidate_t = None
            if not self.latch:
                self.active = False
            return self.active
        if self.active:  # unlatched: release on the off threshold
            if self._beyond_off(value):
                self.active = False
                self.candidate_t = None
            return self.active
        if self.candidate_t is None:
            if self._beyond_on(value):
                self.candidate_t = t
        elif self._beyond_off(value):
            self.candidate_t = None
        if self.candidate_t is not None and t - self.candidate_t >= self.min_duration_s:
            self.active = True
            self.onset_t = self.candidate_t
            self.fired_t = t
        return self.active
