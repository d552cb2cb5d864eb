"""An object tipped over a floor edge by the hands: the rise of the edge, the tilt, the
landing, and the mass and COM height from the tilting phase.

Set-up: the object stands on a face; the hands hold it rigidly and turn it about one of
its bottom edges, the *pivot edge* (a world line through ``edge_point_world`` along
``edge_axis_world``, oriented so that a positive rotation about it tips the object over
the edge; from the object model and the robot's belief of its pose). Frames: world, z
up; SI units.

The hands' moment about the edge line, from their wrenches on the object::

    M = u . sum_i [(p_i - e) x f_i + n_i]            (N m)

The floor touches the object on the edge line only while it is tilted (line contact,
``dbl-l``): its reaction has no moment about the line, so quasi-statically ``M``
balances the weight's moment. With ``R`` the object's rotation since the first sample
(the hands' mean rotation: no hand-object slip) and ``q = m (c0 - e)`` the object's first
moment of mass about the edge (standing, kg m), ``M = -(R q) . (g x u)``, linear in the
two components of ``q`` across the edge: ``q = a h + b z``, ``h`` the horizontal unit
vector perpendicular to the edge pointing into the object, ``z`` up. So::

    M(theta) = |g| (a cos(theta) - b sin(theta))     (about a level edge)

``a = m x_c`` and ``b = m z_c`` (``x_c``: the COM's horizontal distance from the edge,
``z_c``: its height above the floor with the object standing) are fitted by least
squares over the quasi-static tilted samples. The tipping angle, where the hands' moment
changes sign, is ``atan2(a, b)``. The mass is not observable from moments about one edge
(the floor's force on the edge is unknown): with the COM's horizontal distance from the
edge given (``com_offset_prior_m``, e.g. half the depth for a COM in the middle of the
footprint), ``m = a / com_offset_prior_m`` and ``z_c = b / m``; a COM off that distance by
``d`` gives a mass off by the factor ``x_c / (x_c + d)`` and a height off by its inverse.

**Rise of the edge** (``dbl-f -> dbl-l``, the OE reaction): while the object stands on
its face the floor also pushes on the far side of the face, and ``M`` grows with the
hands' travel ``s`` along the tilt (``s``: the mean hand position's displacement along
``u x (p - e)``) at the stiffness of arms and grasp; once the face's far side leaves the
floor the floor's share is gone and ``M`` saturates at the weight's moment ``|g| a``
(decreasing slowly as the tilt grows). The rise is detected, as the OE reaction's rising
is for a lift (:mod:`csgc.estimators.oe_reaction`), when the slope ``dM/ds`` falls below
``saturation_ratio`` times its peak while the hands still move along the tilt, for
``min_duration_s``.

**Tilt** (``dbl-l``): ``inclination_deg`` is the hands' rotation about the edge since
the first sample, deg.

**Landing** (``dbl-l -> dbl-f``, on the new face): the floor takes part of the weight on
the new face, which has a moment about the edge: the hands' moment departs from the
fitted model ``M(theta)``; landing is detected when ``M - M(theta)`` has the sign of the
new face's support (``landing_sign``: +1 for a face beyond the edge, the object tipped
over it) and exceeds ``landing_ratio`` times the weight's moment ``|g| |a|``, persistently
for ``min_duration_s``. Samples beyond half that threshold are left out of the fit.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .base import (DEFAULT_GRAVITY_M_S2, Estimator, EstimatorInputError, as_hand_array,
                   finite_or_none, unit)
from .detection import PersistentThreshold
from .filtering import LowPass, SlidingWindow, mean_rotation
from .registry import register


def _rotation_vector(R: np.ndarray) -> np.ndarray:
    """The rotation vector (axis * angle, rad) of a rotation matrix (angles below pi)."""
    c = min(1.0, max(-1.0, (float(np.trace(R)) - 1.0) / 2.0))
    angle = math.acos(c)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s = math.sin(angle)
    if s < 1e-9:
        return 0.5 * w
    return angle / (2.0 * s) * w


@register("edge_tilt")
class EdgeTiltEstimator(Estimator):
    """Rise, tilt and landing of an object turned about a floor edge; its first moment of
    mass about the edge, tipping angle, mass and COM height (see the module docstring).

    Args:
        edge_point_world: (3,) a point of the pivot edge, m, world.
        edge_axis_world: (3,) the edge's direction, oriented so that a positive rotation
            about it tips the object over the edge (world).
        com_offset_prior_m: the COM's horizontal distance from the edge, m (the mass and
            COM height need it); None: only the first moments and the tipping angle.
        gravity_m_s2: gravity magnitude, m/s^2.
        filter_tau_s: low-pass time constant of the hands' moment, s.
        slope_window_m: hand travel over which dM/ds is fitted, m.
        slope_horizon_s: the slope window never reaches further back than this, s.
        min_moment_nm: the rise needs at least this moment, N m.
        saturation_slope_floor_nm_m: slopes below this always count as saturated, N m/m.
        saturation_ratio: saturated when dM/ds < ratio * peak slope.
        release_ratio: a rise candidate is cancelled above ratio * peak slope.
        min_travel_speed_m_s: the hands count as moving along the tilt above this, m/s.
        min_duration_s: persistence of a rise or landing candidate, s.
        min_fit_tilt_deg: tilted samples enter the fit from this inclination, deg.
        max_angular_speed_rad_s: quasi-static gate of the fit: the hands' mean rotation
            rate about the edge over ``speed_window_s`` stays below this, rad/s (a tilt
            in steps, each held still a moment, feeds the fit; a steady lowering must
            be this slow).
        speed_window_s: the rotation rate is the mean over this time, s.
        min_fit_span_deg: the fit is ready once its samples span this much tilt, deg.
        landing_ratio: landing threshold as a fraction of the weight's moment.
        landing_sign: +1: the new face lies beyond the edge (the object tipped over it);
            -1: it came back onto the face it stood on.
    """

    provides = ("mass_kg", "com_height_m", "tipping_angle_deg", "inclination_deg")

    def __init__(
        self,
        edge_point_world=(0.0, 0.0, 0.0),
        edge_axis_world=(0.0, 1.0, 0.0),
        com_offset_prior_m: float | None = None,
        gravity_m_s2: float = DEFAULT_GRAVITY_M_S2,
        filter_tau_s: float = 0.03,
        slope_window_m: float = 0.004,
        slope_horizon_s: float = 2.0,
        min_moment_nm: float = 2.0,
        saturation_slope_floor_nm_m: float = 20.0,
        saturation_ratio: float = 0.15,
        release_ratio: float = 0.35,
        min_travel_speed_m_s: float = 0.002,
        min_duration_s: float = 0.15,
        min_fit_tilt_deg: float = 1.0,
        max_angular_speed_rad_s: float = 0.02,
        speed_window_s: float = 0.1,
        min_fit_span_deg: float = 3.0,
        landing_ratio: float = 0.25,
        landing_sign: float = 1.0,
    ) -> None:
        super().__init__()
        self.e = np.asarray(edge_point_world, dtype=float).reshape(3)
        self.u = unit(edge_axis_world, "edge_axis_world")
        if abs(float(self.u[2])) > 0.2:
            raise EstimatorInputError("edge_axis_world must be near horizontal (a floor edge)")
        if com_offset_prior_m is not None and not com_offset_prior_m > 0:
            raise EstimatorInputError("com_offset_prior_m must be > 0")
        self.com_offset_prior_m = None if com_offset_prior_m is None else float(com_offset_prior_m)
        self.g = float(gravity_m_s2)
        self.filter_tau_s = float(filter_tau_s)
        self.slope_window_m = float(slope_window_m)
        self.slope_horizon_s = float(slope_horizon_s)
        self.min_moment_nm = float(min_moment_nm)
        self.saturation_slope_floor_nm_m = float(saturation_slope_floor_nm_m)
        self.saturation_ratio = float(saturation_ratio)
        self.release_ratio = float(release_ratio)
        self.min_travel_speed_m_s = float(min_travel_speed_m_s)
        self.min_duration_s = float(min_duration_s)
        self.min_fit_tilt_rad = math.radians(float(min_fit_tilt_deg))
        self.max_angular_speed_rad_s = float(max_angular_speed_rad_s)
        self.speed_window_s = float(speed_window_s)
        self.min_fit_span_rad = math.radians(float(min_fit_span_deg))
        self.landing_ratio = float(landing_ratio)
        self.landing_sign = 1.0 if landing_sign >= 0 else -1.0
        self.reset()

    def reset(self) -> None:
        super().reset()
        self._R0: np.ndarray | None = None
        self._p0: np.ndarray | None = None
        self._tangent: np.ndarray | None = None
        self._lp = LowPass(self.filter_tau_s)
        self._buf = SlidingWindow(2)  # columns: travel s (m), filtered moment M (N m)
        self._rise = PersistentThreshold(0.0, 0.0, self.min_duration_s, above=False)
        self._landing = PersistentThreshold(1.0, 0.5, self.min_duration_s, above=True)
        self.peak_slope = 0.0
        self.moment_nm = math.nan
        self.slope_nm_m = math.nan
        self.theta = math.nan
        self._thetas = SlidingWindow(1)  # the inclination's recent history (rad)
        self._AtA = np.zeros((2, 2))
        self._Atb = np.zeros(2)
        self._n_fit = 0
        self._fit_lo, self._fit_hi = math.inf, -math.inf
        self._q: np.ndarray | None = None

    # ------------------------------------------------------------------ geometry
    def _regressor(self, R: np.ndarray) -> np.ndarray:
        """d M / d (a, b) for the object rotated by ``R`` since the first sample."""
        up = np.array([0.0, 0.0, 1.0])
        h = np.cross(up, self.u)  # horizontal, perpendicular to the edge
        # into the object: the side of the edge the hands' reference point is on
        if float(h @ (self._p0 - self.e)) < 0:
            h = -h
        w = np.cross(np.array([0.0, 0.0, -self.g]), self.u)
        return np.array([-float((R @ h) @ w), -float((R @ up) @ w)])

    def set_edge(self, edge_point_world, edge_axis_world) -> None:
        """A new pivot edge (the samples so far are dropped: :meth:`reset`)."""
        self.e = np.asarray(edge_point_world, dtype=float).reshape(3)
        self.u = unit(edge_axis_world, "edge_axis_world")
        self.reset()

    # ------------------------------------------------------------------ update
    def update(self, t: float, p_world_hands, R_world_hands, f_world_on_object,
               n_world_on_object) -> None:
        """One tick.

        Args:
            t: time, s.
            p_world_hands: (k, 3) the hands' wrench reference points (where ``f`` and
                ``n`` act), m, world (controller kinematics).
            R_world_hands: (k, 3, 3) the hands' orientations, world.
            f_world_on_object: (k, 3) forces of the hands on the object, N, world.
            n_world_on_object: (k, 3) moments of the hands on the object about ``p``, N m.
        """
        dt = self._advance_time(t)
        p = as_hand_array(p_world_hands, (3,), "p_world_hands")
        R = as_hand_array(R_world_hands, (3, 3), "R_world_hands")
        f = as_hand_array(f_world_on_object, (3,), "f_world_on_object")
        n = as_hand_array(n_world_on_object, (3,), "n_world_on_object")
        if not (len(p) == len(R) == len(f) == len(n)):
            raise EstimatorInputError("the hands' arrays disagree in length")
        pm = p.mean(axis=0)
        if self._R0 is None:
            self._R0 = R.copy()
            self._p0 = pm.copy()
            tan = np.cross(self.u, pm - self.e)
            norm = float(np.linalg.norm(tan))
            if norm < 1e-6:
                raise EstimatorInputError("the hands lie on the pivot edge")
            self._tangent = tan / norm
        R_rel = mean_rotation(np.einsum("kij,klj->kil", R, self._R0))
        theta = float(_rotation_vector(R_rel) @ self.u)
        self._thetas.append(float(t), (theta,))
        ts = self._thetas.t
        old = int(np.searchsorted(ts, float(t) - self.speed_window_s, side="right")) - 1
        if old > 0:
            self._thetas.pop_front(old)
        ts = self._thetas.t
        span = float(ts[-1] - ts[0])
        rate = (abs(theta - float(self._thetas.x[0, 0])) / span
                if span >= 0.5 * self.speed_window_s else math.inf)
        self.theta = theta
        M_raw = float(self.u @ (np.cross(p - self.e, f) + n).sum(axis=0))
        M = float(self._lp.update(M_raw, dt))
        self.moment_nm = M
        s = float(self._tangent @ (pm - self._p0))

        if not self._rise.active:
            self._update_rise(float(t), s, M)
            return
        reg = self._regressor(R_rel)
        residual = self._residual(reg, M_raw)
        if self._fit_ready() and math.isfinite(residual):
            weight_moment = self.g * abs(float(self._q[0]))
            thr = self.landing_ratio * weight_moment
            self._landing.on_threshold, self._landing.off_threshold = thr, 0.5 * thr
            self._landing.update(float(t), self.landing_sign * residual)
            if self.landing_sign * residual > 0.5 * thr:
                return  # the floor under the new face: not the edge-contact model
        if theta >= self.min_fit_tilt_rad and rate <= self.max_angular_speed_rad_s:
            self._AtA += np.outer(reg, reg)
            self._Atb += reg * M_raw
            self._n_fit += 1
            self._fit_lo, self._fit_hi = min(self._fit_lo, theta), max(self._fit_hi, theta)
            if self._n_fit >= 3 and np.linalg.cond(self._AtA) < 1e8:
                self._q = np.linalg.solve(self._AtA, self._Atb)

    def _update_rise(self, t: float, s: float, M: float) -> None:
        self._buf.append(t, (s, M))
        ts, ss = self._buf.t, self._buf.x[:, 0]
        far = np.flatnonzero(np.abs(s - ss) >= self.slope_window_m)
        start = int(far[-1]) if far.size else 0
        start = max(start, int(np.searchsorted(ts, t - self.slope_horizon_s, side="left")))
        start = min(start, max(len(ts) - 3, 0))
        if start:
            self._buf.pop_front(start)
        ts, ss, Ms = self._buf.t, self._buf.x[:, 0], self._buf.x[:, 1]
        slope = speed = math.nan
        if len(ts) >= 3 and ts[-1] > ts[0]:
            tc, sc = ts - ts.mean(), ss - ss.mean()
            speed = float(tc @ sc / (tc @ tc))
            if np.ptp(ss) >= 0.5 * self.slope_window_m and float(sc @ sc) > 0:
                slope = float(sc @ (Ms - Ms.mean()) / float(sc @ sc))
        self.slope_nm_m = slope
        moving = math.isfinite(speed) and speed > self.min_travel_speed_m_s
        if math.isfinite(slope) and moving and M > 0:
            self.peak_slope = max(self.peak_slope, slope)
        floor = self.saturation_slope_floor_nm_m
        self._rise.on_threshold = max(self.saturation_ratio * self.peak_slope, floor)
        self._rise.off_threshold = max(self.release_ratio * self.peak_slope, 2.0 * floor)
        enabled = moving and math.isfinite(slope) and M >= self.min_moment_nm
        self._rise.update(t, slope if math.isfinite(slope) else math.inf, enabled)

    def _residual(self, reg: np.ndarray, M: float) -> float:
        """The hands' moment beyond the edge-contact model (N m); NaN before a fit."""
        if self._q is None:
            return math.nan
        return float(M - reg @ self._q)

    def _fit_ready(self) -> bool:
        return self._q is not None and self._fit_hi - self._fit_lo >= self.min_fit_span_rad

    # ------------------------------------------------------------------ results
    @property
    def risen(self) -> bool:
        """The object stands on the edge (the far side of its face left the floor)."""
        return self._rise.active

    @property
    def landed(self) -> bool:
        return self._landing.active

    @property
    def inclination_deg(self) -> float:
        return math.degrees(self.theta) if math.isfinite(self.theta) else math.nan

    @property
    def ready(self) -> bool:
        """The fit of the first moments is ready (tilted samples over the span)."""
        return self._fit_ready()

    def first_moments(self) -> tuple[float, float] | None:
        """(a, b) = (m x_c, m z_c), kg m, or None before a fit."""
        return None if self._q is None else (float(self._q[0]), float(self._q[1]))

    def holding_moment_nm(self, theta_rad: float) -> float | None:
        """The hands' moment about the edge (N m) that holds the object at the tilt
        ``theta_rad`` quasi-statically, from the fit (level edge); None before a fit."""
        if self._q is None:
            return None
        a, b = self._q
        return self.g * (a * math.cos(theta_rad) - b * math.sin(theta_rad))

    def estimate(self) -> dict[str, Any]:
        """Keys: ``risen``, ``rise_onset_s``, ``rise_time_s``, ``inclination_deg``,
        ``edge_moment_nm`` (the hands' filtered moment), ``moment_travel_slope_nm_m``,
        ``first_moment_kgm`` ([a, b] or None), ``tipping_angle_deg``, ``mass_kg`` and
        ``com_height_m`` (None without ``com_offset_prior_m`` or a fit), ``landed``,
        ``landing_onset_s``, ``landing_time_s``."""
        tip = mass = height = None
        if self._fit_ready():
            a, b = (float(v) for v in self._q)
            tip = math.degrees(math.atan2(a, b))
            if self.com_offset_prior_m is not None and a > 0:
                mass = a / self.com_offset_prior_m
                height = b / mass
        return {
            "risen": self.risen,
            "rise_onset_s": self._rise.onset_t,
            "rise_time_s": self._rise.fired_t,
            "inclination_deg": finite_or_none(self.inclination_deg),
            "edge_moment_nm": finite_or_none(self.moment_nm),
            "moment_travel_slope_nm_m": finite_or_none(self.slope_nm_m),
            "first_moment_kgm": None if self._q is None else [float(v) for v in self._q],
            "tipping_angle_deg": tip,
            "mass_kg": mass,
            "com_height_m": height,
            "landed": self.landed,
            "landing_onset_s": self._landing.onset_t,
            "landing_time_s": self._landing.fired_t,
        }
