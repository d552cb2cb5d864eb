"""Mass and centre of mass of a carried object from the hands' wrenches (Harada et al. 2005).

Model (quasi-static hold, "co" contact state: the object touches only the hands).
With ``F = sum_i f_i`` the total force the hands apply to the object and ``tau_o`` the
total moment of the hands' wrenches about a reference point ``o``::

    F + m g = 0                          ->  m = |F| / |g|
    tau_o = sum_i (p_i - o) x f_i + n_i = (c - o) x F

The COM ``c`` is sought in a frame that moves with the object, the *hold frame*: origin
at the midpoint ``o`` of the hand sensor points, axes ``R_world_hold = R_delta R_axes0``
where ``R_axes0`` are the axes chosen at the first sample (world axes by default, or
e.g. the trunk's axes at grasp, as the paper reports the COM in the root-link frame) and
``R_delta`` is the hands' mean rotation since that sample (no hand-object slip assumed).
With ``r = R_world_hold^T (c - o)`` each sample gives three linear equations::

    tau_o = -[F]x R_world_hold r

solved by least squares over all quasi-static samples (hand speed and angular speed
below thresholds, so the object's acceleration is negligible). In the regressor ``F`` is
low-pass filtered (``regressor_filter_tau_s``): a noisy regressor would shrink the COM
towards zero (errors in variables; about 1 % of the vertical offset with 0.5 N noise and
a 15 deg tilt), while replacing it by the mean force would ignore the small inertial
forces of a slow tilt. ``tau_o`` keeps the raw measurement (noise there does not bias).

Observability: ``[F]x`` has the gravity direction as null space, so a level hold (hold
frame orientation constant) observes only the COM components perpendicular to gravity;
the component along gravity (the vertical offset) needs samples at different
inclinations of the hold frame (an inclined hold, tilt of a few degrees or more). The
unobservable part is set to ``com_prior_m`` and reported with an infinite standard
deviation and ``com_observable = False``.

Uncertainty: ``mass_std_kg`` is the standard error of the mean force projected on its
direction; ``com_std_m`` is from the least-squares residual variance (white noise
assumption; correlated noise makes it optimistic).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .base import DEFAULT_GRAVITY_M_S2, Estimator, EstimatorInputError, as_hand_array, finite_or_none
from .filtering import LowPass, SlidingWindow, cross_rows, mean_rotation, project_to_rotation, rotation_angle, skew
from .registry import register


@register("mass_com")
class MassComEstimator(Estimator):
    """Mass (kg) and COM (m, hold frame) of a carried object from hand wrenches.

    Args:
        gravity_m_s2: gravity magnitude, m/s^2.
        R_world_axes0: (3, 3) axes of the hold frame at the first sample (columns in
            world); None: world axes.
        max_speed_m_s: quasi-static gate on the hands' midpoint speed, m/s.
        max_angular_speed_rad_s: quasi-static gate on the hands' mean angular speed, rad/s.
        speed_window_s: the speeds are mean speeds over this time (robust to kinematic
            noise at high rates), s.
        min_force_n: samples with a total hand force below this are ignored (not holding).
        min_samples: samples needed before ``ready``.
        observability_rel_tol: a COM direction is observable if its eigenvalue of the
            normal matrix exceeds this fraction of the largest one.
        com_prior_m: (3,) value used for unobservable COM components, hold frame, m.
        regressor_filter_tau_s: low-pass time constant of the force in the regressor, s.
    """

    provides = ("mass_kg", "com_m", "com_world_m")

    def __init__(
        self,
        gravity_m_s2: float = DEFAULT_GRAVITY_M_S2,
        R_world_axes0=None,
        max_speed_m_s: float = 0.01,
        max_angular_speed_rad_s: float = 0.03,
        speed_window_s: float = 0.1,
        min_force_n: float = 2.0,
        min_samples: int = 20,
        observability_rel_tol: float = 1e-3,
        com_prior_m=(0.0, 0.0, 0.0),
        regressor_filter_tau_s: float = 0.1,
    ) -> None:
        super().__init__()
        self.gravity_m_s2 = float(gravity_m_s2)
        self.R_world_axes0 = (
            np.eye(3) if R_world_axes0 is None else project_to_rotation(np.asarray(R_world_axes0, float))
        )
        self.max_speed_m_s = float(max_speed_m_s)
        self.max_angular_speed_rad_s = float(max_angular_speed_rad_s)
        self.speed_window_s = float(speed_window_s)
        self.min_force_n = float(min_force_n)
        self.min_samples = int(min_samples)
        self.observability_rel_tol = float(observability_rel_tol)
        self.com_prior_m = np.asarray(com_prior_m, dtype=float).reshape(3)
        self.regressor_filter_tau_s = float(regressor_filter_tau_s)
        self.reset()

    def reset(self) -> None:
        super().reset()
        self._R0_hands: np.ndarray | None = None
        self._F_filter = LowPass(self.regressor_filter_tau_s)
        self._motion = SlidingWindow(12)  # hold frame origin (3) and axes (9) over speed_window_s
        self._n = 0
        self._sum_F = np.zeros(3)
        self._sum_FFt = np.zeros((3, 3))
        self._AtA = np.zeros((3, 3))
        self._Atb = np.zeros(3)
        self._btb = 0.0
        self._last_o = np.zeros(3)
        self._last_R_hold = self.R_world_axes0.copy()
        self.rejected_samples = 0

    # ------------------------------------------------------------------------------------
    def hold_frame(self, p_world_hands, R_world_hands) -> tuple[np.ndarray, np.ndarray]:
        """(origin (3,), R_world_hold (3, 3)) of the hold frame for the given hand poses.

        The first call after :meth:`reset` fixes the reference hand orientations.
        """
        p = as_hand_array(p_world_hands, (3,), "p_world_hands")
        R = as_hand_array(R_world_hands, (3, 3), "R_world_hands")
        if self._R0_hands is None:
            self._R0_hands = R.copy()
        if R.shape != self._R0_hands.shape:
            raise EstimatorInputError("number of hands changed since the first sample")
        R_delta = mean_rotation(np.einsum("kij,klj->kil", R, self._R0_hands))
        return p.mean(axis=0), R_delta @ self.R_world_axes0

    def update(
        self,
        t: float,
        p_world_hands,
        R_world_hands,
        f_world_on_object,
        n_world_on_object=None,
        p_world_frame=None,
        R_world_frame=None,
    ) -> None:
        """One tick.

        Args:
            t: time, s.
            p_world_hands: (k, 3) hand sensor points, m, world (controller kinematics).
            R_world_hands: (k, 3, 3) hand orientations, world.
            f_world_on_object: (k, 3) forces the hands apply to the object, N, world
                (tared; see :mod:`csgc.estimators.wrench`).
            n_world_on_object: (k, 3) moments about the sensor points, N m, world; None
                for point contacts.
            p_world_frame, R_world_frame: optional explicit pose of a frame fixed to the
                object (from the controller's kinematics, e.g. the object model frame
                placed by the grasp), replacing the automatic hold frame's origin / axes.
                It must move rigidly with the object for the COM to be consistent.
        """
        dt = self._advance_time(t)
        p = as_hand_array(p_world_hands, (3,), "p_world_hands")
        f = as_hand_array(f_world_on_object, (3,), "f_world_on_object")
        n = np.zeros_like(f) if n_world_on_object is None else as_hand_array(n_world_on_object, (3,), "n_world_on_object")
        if not (p.shape == f.shape == n.shape):
            raise EstimatorInputError("p_world_hands, f_world_on_object, n_world_on_object disagree in shape")
        o, R_hold = self.hold_frame(p, R_world_hands)
        if p_world_frame is not None:
            o = np.asarray(p_world_frame, dtype=float).reshape(3)
        if R_world_frame is not None:
            R_hold = np.asarray(R_world_frame, dtype=float).reshape(3, 3)

        # mean speeds since the oldest sample within speed_window_s
        self._motion.append(float(t), np.concatenate([o, R_hold.ravel()]))
        ts = self._motion.t
        n_old = int(np.searchsorted(ts, float(t) - self.speed_window_s, side="right")) - 1
        if n_old > 0:
            self._motion.pop_front(n_old)
            ts = self._motion.t
        quasi_static = True
        span = float(t) - float(ts[0])
        if span > 0:
            old = self._motion.x[0]
            speed = float(np.linalg.norm(o - old[:3])) / span
            ang_speed = rotation_angle(R_hold @ old[3:].reshape(3, 3).T) / span
            quasi_static = speed <= self.max_speed_m_s and ang_speed <= self.max_angular_speed_rad_s
        self._last_o, self._last_R_hold = o, R_hold

        F = f.sum(axis=0)
        F_smooth = np.asarray(self._F_filter.update(F, dt))
        if not quasi_static or np.linalg.norm(F) < self.min_force_n:
            self.rejected_samples += 1
            return
        tau_o = cross_rows(p - o, f).sum(axis=0) + n.sum(axis=0)
        A = -skew(F_smooth) @ R_hold
        self._n += 1
        self._sum_F += F
        self._sum_FFt += np.outer(F, F)
        self._AtA += A.T @ A
        self._Atb += A.T @ tau_o
        self._btb += float(tau_o @ tau_o)

    def express_in_hold_frame(self, p_world) -> np.ndarray:
        """A world point (m) in the hold frame of the last sample, m.

        For comparing with a true COM (tests, run summaries): ``com_m`` is comparable to
        ``express_in_hold_frame(true_com_world)`` taken at the same instant.
        """
        return self._last_R_hold.T @ (np.asarray(p_world, dtype=float).reshape(3) - self._last_o)

    # ------------------------------------------------------------------------------------
    @property
    def n_samples(self) -> int:
        return self._n

    @property
    def ready(self) -> bool:
        return self._n >= self.min_samples

    def _mass(self) -> tuple[float, float]:
        if self._n == 0:
            return math.nan, math.nan
        mean_F = self._sum_F / self._n
        norm = float(np.linalg.norm(mean_F))
        if self._n < 2 or norm == 0.0:
            return norm / self.gravity_m_s2, math.inf
        u = mean_F / norm
        var = (u @ self._sum_FFt @ u - self._n * norm**2) / (self._n - 1)
        return norm / self.gravity_m_s2, math.sqrt(max(var, 0.0) / self._n) / self.gravity_m_s2

    def _com(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(com (3,), std (3,), observable (3,) bool) in the hold frame."""
        if self._n == 0:
            return np.full(3, math.nan), np.full(3, math.inf), np.zeros(3, bool)
        lam, V = np.linalg.eigh(self._AtA)
        obs = lam > self.observability_rel_tol * max(float(lam[-1]), 1e-300)
        Vo, lo = V[:, obs], lam[obs]
        r = self.com_prior_m + Vo @ ((Vo.T @ (self._Atb - self._AtA @ self.com_prior_m)) / lo)
        rss = self._btb - 2.0 * r @ self._Atb + r @ self._AtA @ r
        dof = 3 * self._n - int(obs.sum())
        sigma2 = max(rss, 0.0) / dof if dof > 0 else math.inf
        cov = (Vo / lo) @ Vo.T * sigma2
        std = np.sqrt(np.maximum(np.diag(cov), 0.0))
        # An axis is observable if it has (almost) no component in the unobservable subspace.
        Vu = V[:, ~obs]
        leak = np.linalg.norm(Vu, axis=1) if Vu.size else np.zeros(3)
        axis_obs = leak < 1e-3
        std = np.where(axis_obs, std, math.inf)
        return r, std, axis_obs

    def estimate(self) -> dict[str, Any]:
        """Keys: ``mass_kg``, ``mass_std_kg``, ``com_m`` (hold frame), ``com_std_m``,
        ``com_observable``, ``com_world_m`` (at the last sample), ``n_samples``."""
        m, m_std = self._mass()
        r, std, axis_obs = self._com()
        com_world = self._last_o + self._last_R_hold @ r if self._n else np.full(3, math.nan)
        return {
            "mass_kg": finite_or_none(m),
            "mass_std_kg": finite_or_none(m_std),
            "com_m": [finite_or_none(x) for x in r],
            "com_std_m": [finite_or_none(x) for x in std],
            "com_observable": [bool(x) for x in axis_obs],
            "com_frame": "hold: origin hands' midpoint, axes R_world_axes0 rotated with the hands",
            "com_world_m": [finite_or_none(x) for x in com_world],
            "n_samples": self._n,
        }
