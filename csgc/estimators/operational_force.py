"""Operational force update for constrained objects such as a door (after Nozawa et al. 2012, IROS).

The hand's reference force along the motion direction ``d`` (e.g. the tangent of the
knob's circular path, world) is not known in advance. It is updated on line from the
measured force so that the hand impedance controller stops yielding and the motion
continues: the reference tracks the measured force along ``d`` (gain ``force_gain_1_s``),
plus a term that raises it while the measured motion along ``d`` is slower than desired
(gain ``velocity_gain_n_per_m``). The update is rate limited (``max_rate_n_s``) and
bounded (``[min_force_n, max_force_n]``), so a sensor spike or a stall cannot command an
unbounded force::

    df/dt = clip(k_f (f_meas . d - f_ref) + k_v (v_des - v . d), -r, r)
    f_ref = clip(f_ref + df/dt dt, f_min, f_max)

``ready`` once the reference has tracked the measurement within ``converged_tol_n`` for
``converged_duration_s``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .base import Estimator, EstimatorInputError, as_hand_array, finite_or_none, unit
from .filtering import LowPass
from .registry import register


@register("operational_force")
class OperationalForceEstimator(Estimator):
    """Reference hand force (N) along the motion direction, updated from the measurement.

    Args:
        initial_force_n: reference at the start, N.
        min_force_n, max_force_n: bounds of the reference, N.
        max_rate_n_s: rate limit, N/s.
        force_gain_1_s: tracking gain of the measured force, 1/s.
        velocity_gain_n_per_m: gain on the speed shortfall, N/(m/s) per s.
        filter_tau_s: low-pass time constant of the measured force, s.
        converged_tol_n, converged_duration_s: convergence test for ``ready``.
    """

    provides = ("operational_force_n",)

    def __init__(
        self,
        initial_force_n: float = 0.0,
        min_force_n: float = 0.0,
        max_force_n: float = 60.0,
        max_rate_n_s: float = 20.0,
        force_gain_1_s: float = 3.0,
        velocity_gain_n_per_m: float = 100.0,
        filter_tau_s: float = 0.05,
        converged_tol_n: float = 1.0,
        converged_duration_s: float = 0.3,
    ) -> None:
        super().__init__()
        if min_force_n > max_force_n:
            raise ValueError("min_force_n must be <= max_force_n")
        self.initial_force_n = float(initial_force_n)
        self.min_force_n = float(min_force_n)
        self.max_force_n = float(max_force_n)
        self.max_rate_n_s = float(max_rate_n_s)
        self.force_gain_1_s = float(force_gain_1_s)
        self.velocity_gain_n_per_m = float(velocity_gain_n_per_m)
        self.filter_tau_s = float(filter_tau_s)
        self.converged_tol_n = float(converged_tol_n)
        self.converged_duration_s = float(converged_duration_s)
        self.reset()

    def reset(self) -> None:
        super().reset()
        self.reference_force_n = min(max(self.initial_force_n, self.min_force_n), self.max_force_n)
        self.measured_force_n = math.nan
        self.direction_world = np.full(3, math.nan)
        self._lp = LowPass(self.filter_tau_s)
        self._converged_since: float | None = None
        self._t = math.nan

    def update(
        self,
        t: float,
        f_world_on_object,
        direction_world,
        velocity_world=None,
        desired_speed_m_s: float | None = None,
    ) -> None:
        """One tick.

        Args:
            t: time, s.
            f_world_on_object: (3,) or (k, 3) force(s) the hand(s) apply to the object, N,
                world (summed over hands).
            direction_world: (3,) desired motion direction of the hand, world.
            velocity_world: (3,) measured hand velocity, m/s, world (kinematics); None
                disables the speed term.
            desired_speed_m_s: desired speed along ``direction_world``, m/s.
        """
        dt = self._advance_time(t)
        f = as_hand_array(f_world_on_object, (3,), "f_world_on_object").sum(axis=0)
        d = unit(direction_world, "direction_world")
        self.direction_world = d
        f_par = float(self._lp.update(float(f @ d), dt))
        self.measured_force_n = f_par
        rate = self.force_gain_1_s * (f_par - self.reference_force_n)
        if velocity_world is not None and desired_speed_m_s is not None:
            v = np.asarray(velocity_world, dtype=float).reshape(-1)
            if v.size != 3:
                raise EstimatorInputError("velocity_world must have 3 components")
            rate += self.velocity_gain_n_per_m * (float(desired_speed_m_s) - float(v @ d))
        rate = min(max(rate, -self.max_rate_n_s), self.max_rate_n_s)
        self.reference_force_n = min(
            max(self.reference_force_n + rate * dt, self.min_force_n), self.max_force_n
        )
        if abs(f_par - self.reference_force_n) <= self.converged_tol_n:
            if self._converged_since is None:
                self._converged_since = float(t)
        else:
            self._converged_since = None
        self._t = float(t)

    @property
    def ready(self) -> bool:
        return self._converged_since is not None and self._t - self._converged_since >= self.converged_duration_s

    def estimate(self) -> dict[str, Any]:
        """Keys: ``operational_force_n`` (reference along the direction), ``operational_force_world_n``,
        ``measured_force_n`` (filtered, along the direction)."""
        return {
            "operational_force_n": finite_or_none(self.reference_force_n),
            "operational_force_world_n": [finite_or_none(x) for x in self.reference_force_n * self.direction_world],
            "measured_force_n": finite_or_none(self.measured_force_n),
        }
