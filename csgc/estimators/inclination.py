"""Inclination of a pushed object from the hands' orientations, and tumbling detection.

Assuming little hand-object slip, the object rotates as the hands do: the object's
rotation since contact is ``R_rel_i = R_world_hand_i(t) R_world_hand_i(t0)^T`` (world
frame), averaged over the hands (chordal mean). The inclination is the angle by which
this rotation tilts the vertical: ``acos(up . R_rel up)`` (a rotation about the vertical
itself, i.e. the object turning on the floor, is no inclination). The tilt axis is
``up x R_rel up``. The disagreement between the hands' rotations indicates slip.

Tumbling (Fig. 9 beta of the paper) is detected when the low-pass filtered inclination
exceeds ``threshold_deg`` continuously for ``min_duration_s``; a candidate is cancelled
only below ``release_deg`` (hysteresis). The detection latches until :meth:`reset`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .base import Estimator, EstimatorInputError, as_hand_array, finite_or_none, unit
from .detection import PersistentThreshold
from .filtering import LowPass, mean_rotation, rotation_angle
from .registry import register


@register("inclination")
class InclinationEstimator(Estimator):
    """Object inclination (deg) since contact and a latched tumbling detector.

    Args:
        threshold_deg: tumbling threshold on the filtered inclination, deg.
        release_deg: hysteresis: a candidate is cancelled below this, deg.
        min_duration_s: persistence before tumbling is declared, s.
        filter_tau_s: low-pass time constant of the inclination, s.
        max_hand_disagreement_deg: above this the hands disagree (slip): confidence 0.
        up: world vertical.
        rate_hz: take a sample at this rate (Hz of ``t``) and ignore the calls between
            (:meth:`Estimator._due`); None: every call. ``min_duration_s`` and
            ``filter_tau_s`` stay in seconds.
    """

    provides = ("inclination_deg", "tumbling_time_s")

    def __init__(
        self,
        threshold_deg: float = 5.0,
        release_deg: float = 3.0,
        min_duration_s: float = 0.1,
        filter_tau_s: float = 0.05,
        max_hand_disagreement_deg: float = 5.0,
        up=(0.0, 0.0, 1.0),
        rate_hz: float | None = None,
    ) -> None:
        super().__init__()
        self._set_rate(rate_hz)
        self.threshold_deg = float(threshold_deg)
        self.release_deg = float(release_deg)
        self.min_duration_s = float(min_duration_s)
        self.filter_tau_s = float(filter_tau_s)
        self.max_hand_disagreement_deg = float(max_hand_disagreement_deg)
        self.up = unit(up, "up")
        self.reset()

    def reset(self) -> None:
        super().reset()
        self._R0: np.ndarray | None = None
        self._lp = LowPass(self.filter_tau_s)
        self._detector = PersistentThreshold(
            self.threshold_deg, self.release_deg, self.min_duration_s, above=True, latch=True
        )
        self.raw_inclination_deg = math.nan
        self.inclination_deg = math.nan
        self.tilt_axis_world = np.full(3, math.nan)
        self.hand_disagreement_deg = math.nan

    def set_reference(self, R_world_hands) -> None:
        """Take the current hand orientations as the contact reference (inclination 0)."""
        self._R0 = as_hand_array(R_world_hands, (3, 3), "R_world_hands").copy()

    def update(self, t: float, R_world_hands) -> None:
        """One tick. ``R_world_hands``: (k, 3, 3) hand orientations, world (kinematics).

        The first call after :meth:`reset` sets the reference unless :meth:`set_reference`
        was called."""
        if not self._due(t):
            return
        dt = self._advance_time(t)
        R = as_hand_array(R_world_hands, (3, 3), "R_world_hands")
        if self._R0 is None:
            self._R0 = R.copy()
        if R.shape != self._R0.shape:
            raise EstimatorInputError("number of hands changed since the reference")
        R_rel = np.einsum("kij,klj->kil", R, self._R0)
        R_obj = mean_rotation(R_rel)
        if R_rel.shape[0] > 1:
            self.hand_disagreement_deg = max(
                math.degrees(rotation_angle(R_rel[i].T @ R_rel[j]))
                for i in range(len(R_rel))
                for j in range(i + 1, len(R_rel))
            )
        else:
            self.hand_disagreement_deg = 0.0
        z = R_obj @ self.up
        self.raw_inclination_deg = math.degrees(math.acos(min(1.0, max(-1.0, float(z @ self.up)))))
        axis = np.cross(self.up, z)
        na = float(np.linalg.norm(axis))
        self.tilt_axis_world = axis / na if na > 1e-9 else np.zeros(3)
        self.inclination_deg = float(self._lp.update(self.raw_inclination_deg, dt))
        self._detector.update(float(t), self.inclination_deg)

    @property
    def tumbling(self) -> bool:
        return self._detector.active

    @property
    def ready(self) -> bool:
        return self._R0 is not None and math.isfinite(self.inclination_deg)

    @property
    def confidence(self) -> float:
        if not self.ready:
            return 0.0
        return max(0.0, 1.0 - self.hand_disagreement_deg / self.max_hand_disagreement_deg)

    def estimate(self) -> dict[str, Any]:
        """Keys: ``inclination_deg`` (filtered), ``inclination_raw_deg``, ``tilt_axis_world``,
        ``hand_disagreement_deg``, ``tumbling``, ``tumbling_onset_s``, ``tumbling_time_s``."""
        return {
            "inclination_deg": finite_or_none(self.inclination_deg),
            "inclination_raw_deg": finite_or_none(self.raw_inclination_deg),
            "tilt_axis_world": [finite_or_none(x) for x in self.tilt_axis_world],
            "hand_disagreement_deg": finite_or_none(self.hand_disagreement_deg),
            "tumbling": self.tumbling,
            "tumbling_onset_s": self._detector.onset_t,
            "tumbling_time_s": self._detector.fired_t,
        }
