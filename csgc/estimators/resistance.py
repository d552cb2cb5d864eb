"""Resistance force and moment of a pushed object (cart) from the hands (Nozawa et al. 2012).

While pushing an object over the floor in quasi-steady motion, the hands' horizontal
forces balance the floor's resistance (friction, rolling resistance). With the object's
planar motion observed through the hands (no hand-object slip: the object's reference
point moves rigidly with the hands, and it turns as the hand-to-hand heading ``psi``)::

    f_par = (sum_i f_i) . v_hat   = F_r + m a_par                     (along the motion)
    m_z   = sum_i ((p_i - c) x f_i + n_i) . up
          = M_r + I psi_ddot                 ("steady" moment model)
          = M_r sign(psi_dot) + I psi_ddot   ("coulomb" moment model, while turning)

``F_r`` (N) is the resistance force magnitude and ``M_r`` (N m) the resistance moment
about the vertical axis through the reference point ``c``: ``p_world_ref`` when given (it
must move rigidly with the object, e.g. the cart's deck centre placed from the grasp
and the object model), else the hands' midpoint. The reference point's velocity and
acceleration and the heading's rates come from a local quadratic fit over a sliding
window (``window_s``); the force and moment of the window's centre sample are paired
with them. Force (and "steady" moment) samples need a speed of at least
``min_speed_m_s`` (excluding static friction, start and stop); "coulomb" moment samples
need a turn rate of at least ``min_turn_rate_rad_s``. The inertial terms ``m`` and ``I``
are fitted jointly (a weak ridge pulls them to 0 when the data do not excite them),
which removes the acceleration transients' bias.

Which moment model: the paper reports the steady moment the hands apply while pushing
(``"steady"``); a Coulomb resistance to turning (as the simulated cart's yaw joint has)
is only observable while the object turns (``"coulomb"``). ``"auto"`` (default) reports
the Coulomb fit once it has ``min_samples`` turning samples, else the steady one, and
says which in ``resistance_moment_model``.

Signs: ``resistance_force_n`` is the magnitude (>= 0 when the hands push against the
resistance). ``resistance_moment_nm`` is the moment (about world ``up``) the hands apply
about the reference axis to overcome the resistance: for "steady", signed; for
"coulomb", the magnitude of the turning resistance. ``resistance_force_world_n`` is the
environment's resistance force vector (horizontal, world), i.e. minus the hands' steady
force.

The running estimate accumulates normal equations (O(1) memory beyond the window) and
gives standard errors from the residual variance (white-noise assumption).
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np

from .base import Estimator, EstimatorInputError, as_hand_array, finite_or_none, unit
from .filtering import SlidingWindow, cross_rows, polyfit_derivatives
from .registry import register


class _LinearFit2:
    """Running least squares of y = b0 a0 + b1 x with a ridge on b1, and standard errors.

    The normal equations are 2 x 2: kept and solved on Python floats (closed form), as
    this runs every control tick."""

    def __init__(self, ridge: float) -> None:
        self.ridge = float(ridge)
        self._s00 = self._s01 = self._s11 = 0.0  # A^T A (symmetric)
        self._b0 = self._b1 = 0.0  # A^T y
        self.btb = 0.0
        self.n = 0

    @property
    def AtA(self) -> np.ndarray:
        return np.array([[self._s00, self._s01], [self._s01, self._s11]])

    @property
    def Atb(self) -> np.ndarray:
        return np.array([self._b0, self._b1])

    def add(self, x: float, y: float, a0: float = 1.0) -> None:
        x, y, a0 = float(x), float(y), float(a0)
        self._s00 += a0 * a0
        self._s01 += a0 * x
        self._s11 += x * x
        self._b0 += a0 * y
        self._b1 += x * y
        self.btb += y * y
        self.n += 1

    def solve(self) -> tuple[np.ndarray, np.ndarray]:
        """(coefficients (2,), standard errors (2,)); NaN if no data."""
        if self.n == 0:
            return np.full(2, math.nan), np.full(2, math.inf)
        s00, s01, s11, b0, b1 = self._s00, self._s01, self._s11, self._b0, self._b1
        m11 = s11 + self.ridge * self.n
        det = s00 * m11 - s01 * s01
        if det == 0.0 or not math.isfinite(det):
            raise np.linalg.LinAlgError("singular normal equations")
        beta0 = (m11 * b0 - s01 * b1) / det
        beta1 = (s00 * b1 - s01 * b0) / det
        beta = np.array([beta0, beta1])
        if self.n <= 2:
            return beta, np.full(2, math.inf)
        rss = (self.btb - 2.0 * (beta0 * b0 + beta1 * b1)
               + beta0 * (s00 * beta0 + s01 * beta1) + beta1 * (s01 * beta0 + s11 * beta1))
        sigma2 = max(rss, 0.0) / (self.n - 2)
        # the diagonal of sigma2 * inv(M)
        return beta, np.array([math.sqrt(max(sigma2 * m11 / det, 0.0)),
                               math.sqrt(max(sigma2 * s00 / det, 0.0))])


@register("resistance")
class ResistanceEstimator(Estimator):
    """Resistance force (N) and moment (N m) while pushing, with standard errors.

    Args:
        window_s: duration of the sliding window used to differentiate the hand
            trajectory, s (the estimate lags by half of it).
        min_speed_m_s: samples slower than this are excluded, m/s.
        min_samples: samples needed before ``ready``.
        fit_inertia: fit ``F = F_r + m a`` (True) or average the gated samples (False).
        accel_ridge: ridge on the inertial coefficient, (m/s^2)^2 per sample; the fitted
            mass shrinks to 0 when the acceleration varies much less than sqrt(ridge).
        moment_model: ``"steady"``, ``"coulomb"`` or ``"auto"`` (module docstring).
        min_turn_rate_rad_s: turning samples for the Coulomb moment need this rate, rad/s.
        up: world vertical.
        rate_hz: take a sample at this rate (Hz of ``t``) and ignore the calls between
            (:meth:`Estimator._due`); None: every call. ``min_samples`` counts the samples
            taken.
    """

    provides = ("resistance_force_n", "resistance_moment_nm")

    def __init__(
        self,
        window_s: float = 0.4,
        min_speed_m_s: float = 0.03,
        min_samples: int = 50,
        fit_inertia: bool = True,
        accel_ridge: float = 1e-6,
        moment_model: str = "auto",
        min_turn_rate_rad_s: float = 0.02,
        up=(0.0, 0.0, 1.0),
        rate_hz: float | None = None,
    ) -> None:
        super().__init__()
        self._set_rate(rate_hz)
        if window_s <= 0:
            raise ValueError("window_s must be > 0")
        self.window_s = float(window_s)
        self.min_speed_m_s = float(min_speed_m_s)
        self.min_samples = int(min_samples)
        self.fit_inertia = bool(fit_inertia)
        self.accel_ridge = float(accel_ridge) if fit_inertia else 1e12
        if moment_model not in ("steady", "coulomb", "auto"):
            raise ValueError(f"moment_model must be 'steady', 'coulomb' or 'auto', got {moment_model!r}")
        self.moment_model = moment_model
        self.min_turn_rate_rad_s = float(min_turn_rate_rad_s)
        self.up = unit(up, "up")
        ref = np.array([1.0, 0.0, 0.0]) if abs(self.up[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        self._e1 = unit(ref - (ref @ self.up) * self.up)  # horizontal basis for the heading
        self._e2 = np.cross(self.up, self._e1)
        self.reset()

    def reset(self) -> None:
        super().reset()
        # columns: reference point (3), heading psi, horizontal hands' force (3), moment m_z
        self._buf = SlidingWindow(8)
        self._force_fit = _LinearFit2(self.accel_ridge)
        self._moment_fit = _LinearFit2(self.accel_ridge)
        self._coulomb_fit = _LinearFit2(self.accel_ridge)
        self._sum_F_h = np.zeros(3)
        self._sum_a_h = np.zeros(3)
        self._psi_unwrapped: float | None = None
        self.last_speed_m_s = math.nan
        self._cached: dict[str, Any] | None = None

    def _horizontal(self, v: np.ndarray) -> np.ndarray:
        return v - np.outer(v @ self.up, self.up) if v.ndim == 2 else v - (v @ self.up) * self.up

    def _heading(self, p: np.ndarray) -> float:
        """Unwrapped heading (rad) of the first-to-last hand vector about ``up``; 0 for one hand."""
        if p.shape[0] < 2:
            return 0.0
        d = p[-1] - p[0]
        psi = math.atan2(float(d @ self._e2), float(d @ self._e1))
        if self._psi_unwrapped is not None:
            psi = self._psi_unwrapped + math.remainder(psi - self._psi_unwrapped, 2 * math.pi)
        self._psi_unwrapped = psi
        return psi

    def update(self, t: float, p_world_hands, f_world_on_object, n_world_on_object=None, p_world_ref=None) -> None:
        """One tick.

        Args:
            t: time, s.
            p_world_hands: (k, 3) hand sensor points, m, world (controller kinematics).
            f_world_on_object: (k, 3) forces the hands apply to the object, N, world.
            n_world_on_object: (k, 3) moments about the sensor points, N m, world (None: 0).
            p_world_ref: (3,) point of the object's vertical axis for the moment, m,
                world, moving rigidly with the object; None: the hands' midpoint.
        """
        if not self._due(t):
            return
        self._advance_time(t)
        self._cached = None
        p = as_hand_array(p_world_hands, (3,), "p_world_hands")
        f = as_hand_array(f_world_on_object, (3,), "f_world_on_object")
        n = np.zeros_like(f) if n_world_on_object is None else as_hand_array(n_world_on_object, (3,), "n_world_on_object")
        if not (p.shape == f.shape == n.shape):
            raise EstimatorInputError("p_world_hands, f_world_on_object, n_world_on_object disagree in shape")
        o = p.mean(axis=0)
        ref = o if p_world_ref is None else np.asarray(p_world_ref, dtype=float).reshape(3)
        F_h = self._horizontal(f.sum(axis=0))
        m_z = float((cross_rows(p - ref, f).sum(axis=0) + n.sum(axis=0)) @ self.up)
        self._buf.append(float(t), np.concatenate([ref, [self._heading(p)], F_h, [m_z]]))
        ts = self._buf.t
        n_old = int(np.searchsorted(ts, float(t) - self.window_s, side="left"))
        if n_old:
            self._buf.pop_front(n_old)
            ts = self._buf.t
        if len(ts) < 5 or ts[-1] - ts[0] < 0.8 * self.window_s:
            return
        i_c = int(np.searchsorted(ts, 0.5 * (ts[0] + ts[-1])))
        t_c = ts[i_c]
        X = self._buf.x
        _, d1, d2 = polyfit_derivatives(ts, X[:, :4], t_c, degree=2)
        v, a, psi_d, psi_dd = d1[:3], d2[:3], float(d1[3]), float(d2[3])
        v_h, a_h = self._horizontal(v), self._horizontal(a)
        speed = float(np.linalg.norm(v_h))
        self.last_speed_m_s = speed
        F_c, m_c = X[i_c, 4:7], float(X[i_c, 7])
        if abs(psi_d) >= self.min_turn_rate_rad_s:
            self._coulomb_fit.add(psi_dd, m_c, a0=math.copysign(1.0, psi_d))
        if speed < self.min_speed_m_s:
            return
        v_hat = v_h / speed
        self._force_fit.add(float(a_h @ v_hat), float(F_c @ v_hat))
        self._moment_fit.add(psi_dd, m_c)
        self._sum_F_h += F_c
        self._sum_a_h += a_h

    def snapshot(self) -> dict[str, Any]:
        """A copy of the estimator's whole state now (fits, window, time), for
        :meth:`restore`."""
        return copy.deepcopy(self.__dict__)

    def restore(self, state: dict[str, Any]) -> None:
        """Go back to a :meth:`snapshot`: the samples taken since are forgotten (a push
        found blocked: the hands felt the obstacle before it was found)."""
        self.__dict__.update(copy.deepcopy(state))

    @property
    def n_samples(self) -> int:
        return self._force_fit.n

    @property
    def force_ready(self) -> bool:
        """Enough moving samples for the resistance force (the moment may still be missing)."""
        return self._force_fit.n >= self.min_samples

    @property
    def ready(self) -> bool:
        """Enough samples for the force and for the selected moment model."""
        return self._force_fit.n >= self.min_samples and self._moment_fit_used()[0] is not None

    def _moment_fit_used(self) -> tuple[str | None, _LinearFit2]:
        if self.moment_model == "steady":
            return ("steady" if self._moment_fit.n >= self.min_samples else None), self._moment_fit
        if self.moment_model == "coulomb" or self._coulomb_fit.n >= self.min_samples:
            return ("coulomb" if self._coulomb_fit.n >= self.min_samples else None), self._coulomb_fit
        return ("steady" if self._moment_fit.n >= self.min_samples else None), self._moment_fit

    def estimate(self) -> dict[str, Any]:
        """Keys: ``resistance_force_n``, ``resistance_force_se_n``, ``resistance_moment_nm``,
        ``resistance_moment_se_nm``, ``resistance_moment_model`` ("steady", "coulomb" or None
        while too few samples), ``resistance_force_world_n``, ``object_mass_fit_kg``,
        ``object_inertia_fit_kgm2``, ``n_samples``, ``n_turning_samples``."""
        if self._cached is not None:  # no sample since the last call: the same values
            return self._copy(self._cached)
        (F_r, m_fit), (F_se, _) = self._force_fit.solve()
        model, fit = self._moment_fit_used()
        (M_r, I_fit), (M_se, _) = fit.solve()
        n = self._force_fit.n
        if n:
            F_world = -(self._sum_F_h - m_fit * self._sum_a_h) / n
        else:
            F_world = np.full(3, math.nan)
        result = {
            "resistance_force_n": finite_or_none(F_r),
            "resistance_force_se_n": finite_or_none(F_se),
            "resistance_moment_nm": finite_or_none(M_r),
            "resistance_moment_se_nm": finite_or_none(M_se),
            "resistance_moment_model": model,
            "resistance_force_world_n": [finite_or_none(x) for x in F_world],
            "object_mass_fit_kg": finite_or_none(m_fit),
            "object_inertia_fit_kgm2": finite_or_none(I_fit),
            "n_samples": n,
            "n_turning_samples": self._coulomb_fit.n,
        }
        self._cached = result
        return self._copy(result)

    @staticmethod
    def _copy(result: dict[str, Any]) -> dict[str, Any]:
        """A copy of a kept estimate the caller may change (its one list copied too)."""
        return {**result, "resistance_force_world_n": list(result["resistance_force_world_n"])}
