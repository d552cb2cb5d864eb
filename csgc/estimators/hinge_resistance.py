"""Resistance of a hinged object (a door) while it turns, from the torque the hand applies.

A hand turning a leaf about its hinge applies a torque ``tau`` (N m, about the hinge
axis, positive opening; from the wrist wrench) that goes into the hinge's resistance
(Coulomb friction, viscous damping, a closer spring: together ``tau_r``, nearly constant
at the slow, steady rate of an opening) and into accelerating the leaf::

    tau = tau_r + I * alpha

Averaging ``tau`` while the leaf moves is biased by the ``I * alpha`` term: the hand
starts and stops the leaf, and a 10 kg leaf's 2.7 kg m^2 turns a 0.1 rad/s stop in 0.1 s
into 2.7 N m. The estimator fits ``tau_r`` and ``I`` together by least squares over the
ticks the leaf turns faster than ``moving_rad_s``. The rate and acceleration come from
the measured hinge angle (differentiated through first-order low-passes); the torque is
passed through as many low-passes as the acceleration, so both carry the same delay.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .base import Estimator, finite_or_none
from .filtering import LowPass
from .registry import register


@register("hinge_resistance")
class HingeResistanceEstimator(Estimator):
    """Hinge resistance torque (N m) and leaf inertia (kg m^2) while the leaf turns.

    Args:
        moving_rad_s: samples count while the measured rate exceeds this (rad/s).
        filter_tau_s: time constant of each low-pass stage (s).
        min_samples_s: moving time needed before ``ready`` (s).
    """

    provides = ("hinge_resistance_nm",)

    def __init__(self, moving_rad_s: float = math.radians(2.0), filter_tau_s: float = 0.05,
                 min_samples_s: float = 1.0) -> None:
        super().__init__()
        self.moving_rad_s = float(moving_rad_s)
        self.filter_tau_s = float(filter_tau_s)
        self.min_samples_s = float(min_samples_s)
        self.reset()

    def reset(self) -> None:
        super().reset()
        self._rate = LowPass(self.filter_tau_s)
        self._acc = LowPass(self.filter_tau_s)
        self._tau = [LowPass(self.filter_tau_s), LowPass(self.filter_tau_s)]
        self._angle_prev: float | None = None
        self._rate_prev: float | None = None
        self._normal = np.zeros((2, 2))  # sum of [1, a]^T [1, a] dt over moving samples
        self._rhs = np.zeros(2)
        self._tau_sum = 0.0
        self.moving_s = 0.0
        self.rate_rad_s = math.nan

    def update(self, t: float, hinge_rad: float, torque_nm: float) -> None:
        """One tick.

        Args:
            t: time, s.
            hinge_rad: measured opening angle, rad (positive opening).
            torque_nm: torque the hand applies to the leaf about the hinge axis, N m,
                positive opening.
        """
        dt = self._advance_time(t)
        angle = float(hinge_rad)
        tau = float(self._tau[1].update(self._tau[0].update(float(torque_nm), dt), dt))
        if self._angle_prev is None or dt <= 0.0:
            self._angle_prev = angle
            return
        rate = float(self._rate.update((angle - self._angle_prev) / dt, dt))
        self._angle_prev = angle
        if self._rate_prev is None:
            self._rate_prev = rate
            return
        acc = float(self._acc.update((rate - self._rate_prev) / dt, dt))
        self._rate_prev = rate
        self.rate_rad_s = rate
        if rate > self.moving_rad_s:
            x = np.array([1.0, acc])
            self._normal += np.outer(x, x) * dt
            self._rhs += x * tau * dt
            self._tau_sum += tau * dt
            self.moving_s += dt

    def _fit(self) -> tuple[float, float] | None:
        if self.moving_s <= 0.0:
            return None
        if np.linalg.cond(self._normal) > 1e8:  # no acceleration seen: the mean only
            return self._tau_sum / self.moving_s, math.nan
        c, inertia = np.linalg.solve(self._normal, self._rhs)
        return float(c), float(inertia)

    @property
    def ready(self) -> bool:
        return self.moving_s >= self.min_samples_s

    def estimate(self) -> dict[str, Any]:
        """Keys: ``hinge_resistance_nm`` (fitted), ``leaf_inertia_kgm2`` (fitted),
        ``hinge_torque_mean_nm`` (the plain mean over the moving samples, biased by the
        accelerations), ``moving_s``."""
        fit = self._fit()
        return {
            "hinge_resistance_nm": finite_or_none(fit[0]) if fit else None,
            "leaf_inertia_kgm2": finite_or_none(fit[1]) if fit else None,
            "hinge_torque_mean_nm": finite_or_none(self._tau_sum / self.moving_s) if self.moving_s > 0 else None,
            "moving_s": self.moving_s,
        }
