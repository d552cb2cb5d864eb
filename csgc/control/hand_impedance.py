"""Hand impedance (admittance) control: force error -> hand trajectory modification.

Each hand gets a virtual mass-spring-damper per world axis,

    M * x'' + D * x' + K * x = f_meas - f_ref,

where ``f_meas`` is the measured wrist force (N, world frame, force applied ON the robot
by the environment) and ``f_ref`` the reference force the strategy wants the environment
to apply on the hand. ``x`` (m, world frame) is added to the nominal hand position. In
steady state ``x = (f_meas - f_ref) / K``: the hand yields with the configured stiffness.

The ODE is discretised exactly (zero-order hold on the force, matrix exponential), so the
update is stable for any time step and any positive gains.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.linalg import expm

from csgc.control.errors import InvalidControllerInput


@dataclass(frozen=True)
class ImpedanceGains:
    """Per-axis admittance gains, world axes (x, y, z).

    Attributes:
        stiffness_n_per_m: K per axis (N/m); ``inf`` makes the axis rigid (no motion).
        damping_ratio: D = 2 * ratio * sqrt(K * M) per axis (dimensionless).
        virtual_mass_kg: M per axis (kg).
        max_displacement_m: the displacement is clipped to this norm per axis (m).
    """

    stiffness_n_per_m: tuple[float, float, float] = (1000.0, 1000.0, 1000.0)
    damping_ratio: float = 1.2
    virtual_mass_kg: float = 8.0
    max_displacement_m: float = 0.15

    @staticmethod
    def uniform(stiffness_n_per_m: float, **kw: float) -> "ImpedanceGains":
        k = float(stiffness_n_per_m)
        return ImpedanceGains(stiffness_n_per_m=(k, k, k), **kw)


def _zoh_msd(k: float, d: float, m: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact discretisation of x'' = (u - d x' - k x)/m; returns (Ad 2x2, Bd 2)."""
    ad, bd = _zoh_msd_cached(float(k), float(d), float(m), float(dt))
    return ad.copy(), bd.copy()


@lru_cache(maxsize=256)
def _zoh_msd_cached(k: float, d: float, m: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    # gains are switched by the strategies at phase changes, often back to the same
    # values: the matrix exponential (~50 us) is computed once per gain set
    a = np.array([[0.0, 1.0], [-k / m, -d / m]])
    b = np.array([0.0, 1.0 / m])
    aug = np.zeros((3, 3))
    aug[:2, :2] = a
    aug[:2, 2] = b
    e = expm(aug * dt)
    return e[:2, :2].copy(), e[:2, 2].copy()


class HandAdmittance:
    """Discrete-time admittance of one hand (three independent world axes).

    Args:
        dt: control period (s).
        gains: :class:`ImpedanceGains`.
    """

    def __init__(self, dt: float, gains: ImpedanceGains | None = None) -> None:
        if dt <= 0:
            raise InvalidControllerInput(f"dt must be positive, got {dt}")
        self.dt = float(dt)
        # displacement and velocity per world axis, Python floats (updated every tick)
        self._x = [0.0, 0.0, 0.0]
        self._v = [0.0, 0.0, 0.0]
        self.set_gains(gains or ImpedanceGains())

    @property
    def gains(self) -> ImpedanceGains:
        return self._gains

    def set_gains(self, gains: ImpedanceGains) -> None:
        """Change gains on line; the current displacement and velocity are kept."""
        ks = np.asarray(gains.stiffness_n_per_m, dtype=float)
        if ks.shape != (3,) or np.any(ks < 0) or gains.virtual_mass_kg <= 0:
            raise InvalidControllerInput(f"invalid impedance gains {gains}")
        self._gains = gains
        self._rigid = ~np.isfinite(ks)
        self._any_rigid = bool(self._rigid.any())
        self._ad = np.zeros((3, 2, 2))
        self._bd = np.zeros((3, 2))
        m = gains.virtual_mass_kg
        for i, k in enumerate(ks):
            if self._rigid[i]:
                continue
            d = 2.0 * gains.damping_ratio * np.sqrt(max(k, 1e-9) * m)
            if k == 0.0:  # pure damper: choose a damping as if K = 100 N/m
                d = 2.0 * gains.damping_ratio * np.sqrt(100.0 * m)
            self._ad[i], self._bd[i] = _zoh_msd(k, d, m, self.dt)
        self._x = [0.0 if r else x for r, x in zip(self._rigid, self._x)]
        self._v = [0.0 if r else v for r, v in zip(self._rigid, self._v)]
        # per axis (rigid, x <- a00 x + a01 v + b0 e, v <- a10 x + a11 v + b1 e) as floats:
        # the tick's update runs on Python floats (numpy costs more on 3-vectors)
        self._axes = [(bool(self._rigid[i]), *self._ad[i].ravel().tolist(), *self._bd[i].tolist())
                      for i in range(3)]

    def reset(self) -> None:
        self._x = [0.0, 0.0, 0.0]
        self._v = [0.0, 0.0, 0.0]

    @property
    def displacement(self) -> np.ndarray:
        """Current hand position modification (m, world), shape (3,)."""
        return np.array(self._x)

    def shift(self, delta_world: np.ndarray) -> None:
        """Move the spring's rest point: the displacement becomes ``x - delta``.

        Used by the footstep modifier when the walking path absorbs part of the hand
        motion (the hand's absolute target stays where it was).
        """
        delta = np.asarray(delta_world, dtype=float).tolist()
        self._x = [0.0 if r else x - d for r, x, d in zip(self._rigid, self._x, delta)]

    def update(self, f_meas_world: np.ndarray, f_ref_world: np.ndarray) -> np.ndarray:
        """Advance one period with the force error; returns the displacement (m, world)."""
        f_meas = np.asarray(f_meas_world, dtype=float).tolist()
        f_ref = np.asarray(f_ref_world, dtype=float).tolist()
        lim = self._gains.max_displacement_m
        xs, vs = [], []
        for (rigid, a00, a01, a10, a11, b0, b1), x, v, fm, fr in zip(
                self._axes, self._x, self._v, f_meas, f_ref):
            if rigid:
                xs.append(0.0)
                vs.append(0.0)
                continue
            err = fm - fr
            x_new = a00 * x + a01 * v + b0 * err
            v_new = a10 * x + a11 * v + b1 * err
            if abs(x_new) > lim:  # at the limit the spring stops there
                x_new = min(max(x_new, -lim), lim)
                v_new = 0.0
            xs.append(x_new)
            vs.append(v_new)
        self._x, self._v = xs, vs
        return np.array(xs)
