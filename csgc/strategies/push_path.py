"""The planned planar motion of a pushed object and the footsteps that follow it.

Push-pull (paper Sec. IV-B, VI; Nozawa et al. 2011, ref [12]) moves the object along its
Objective Motion while the hands hold its handle: the hands' targets are the object's
planned pose composed with the grasp offsets, and the robot walks so that it keeps its
stance relative to the object. This module holds the two planning pieces:

- :class:`ObjectPath`: the object frame's planar pose ``(x, y, yaw)`` (m, m, rad, world)
  as a function of time, sampled densely and interpolated; built from segments
  (:meth:`ObjectPath.hold`, :meth:`ObjectPath.wiggle`, :meth:`ObjectPath.travel`,
  :meth:`ObjectPath.drive`), each with smooth (C1) velocity at its ends;
- :func:`footsteps_following`: footsteps whose landings put the feet beside the stance
  that the path implies at each landing time (the gait timing is the controller's).

Pure numpy (plus the controller's footstep dataclass); no simulator, no truth.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass

import numpy as np

from csgc.control.smallmath import wrap_angle
from csgc.strategies.geometry import T_planar  # noqa: F401  (also imported from here)

SAMPLE_DT_S = 0.01
"""Sampling period of the planned path (s)."""


def smooth_speed_profile(tau: np.ndarray, duration_s: float, ramp_s: float) -> np.ndarray:
    """Speed scale in [0, 1] over ``[0, duration_s]``: raised-cosine ramps of ``ramp_s``
    at both ends, 1 in between (continuous velocity and acceleration limits)."""
    tau = np.asarray(tau, dtype=float)
    r = max(1e-6, min(ramp_s, duration_s / 2.0))
    up = 0.5 - 0.5 * np.cos(np.pi * np.clip(tau / r, 0.0, 1.0))
    down = 0.5 - 0.5 * np.cos(np.pi * np.clip((duration_s - tau) / r, 0.0, 1.0))
    return np.minimum(up, down)


def smooth_progress(tau: np.ndarray, duration_s: float, ramp_s: float) -> np.ndarray:
    """Progress in [0, 1] at the sorted times ``tau`` (from 0 to ``duration_s``) whose rate
    is :func:`smooth_speed_profile`: its cumulative (trapezoidal) integral, normalised."""
    tau = np.asarray(tau, dtype=float)
    v = smooth_speed_profile(tau, duration_s, ramp_s)
    s = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(tau))])
    return s / s[-1] if s[-1] > 0 else np.zeros_like(s)


@dataclass
class PathSegment:
    """Bookkeeping of one segment: its kind and time span (s, absolute)."""

    kind: str
    t_start: float
    t_end: float


class ObjectPath:
    """Planned planar pose of the object frame over time (world frame).

    Args:
        t0: start time (s); start: (x, y, yaw) at ``t0`` (m, m, rad).
    """

    def __init__(self, t0: float, start: tuple[float, float, float]) -> None:
        self.t = [float(t0)]
        self.poses = [np.asarray(start, dtype=float).copy()]
        self.speed_scale = [0.0]
        self.segments: list[PathSegment] = []

    # ------------------------------------------------------------------ building
    @property
    def t_end(self) -> float:
        return self.t[-1]

    @property
    def end(self) -> np.ndarray:
        return self.poses[-1].copy()

    def _append(self, kind: str, taus: np.ndarray, poses: np.ndarray, scale: np.ndarray) -> None:
        t0 = self.t_end
        for tau, p, s in zip(taus[1:], poses[1:], scale[1:]):
            self.t.append(t0 + float(tau))
            self.poses.append(np.asarray(p, dtype=float))
            self.speed_scale.append(float(s))
        self.segments.append(PathSegment(kind, t0, self.t_end))

    @staticmethod
    def _taus(duration_s: float) -> np.ndarray:
        n = max(2, math.ceil(duration_s / SAMPLE_DT_S) + 1)
        return np.linspace(0.0, duration_s, n)

    def hold(self, duration_s: float) -> ObjectPath:
        """Stay at the current end pose."""
        taus = self._taus(duration_s)
        self._append("hold", taus, np.repeat(self.end[None], len(taus), 0), np.zeros(len(taus)))
        return self

    def wiggle(self, amplitude_rad: float, duration_s: float) -> ObjectPath:
        """Turn about the object frame's origin to +amplitude, to -amplitude and back to the
        start heading (min-jerk pieces of duration/4, duration/2, duration/4): an
        identification manoeuvre that excites the resistance to turning."""
        taus = self._taus(duration_s)
        q = taus / duration_s
        knots = np.array([0.0, 0.25, 0.75, 1.0])
        values = np.array([0.0, amplitude_rad, -amplitude_rad, 0.0])
        yaw = np.empty_like(q)
        for i in range(3):
            m = (q >= knots[i]) & (q <= knots[i + 1])
            u = (q[m] - knots[i]) / (knots[i + 1] - knots[i])
            s = u ** 3 * (10.0 + u * (-15.0 + 6.0 * u))
            yaw[m] = values[i] + s * (values[i + 1] - values[i])
        poses = np.repeat(self.end[None], len(taus), 0)
        poses[:, 2] += yaw
        self._append("wiggle", taus, poses, np.zeros(len(taus)))
        return self

    def travel(self, goal: tuple[float, float, float], duration_s: float,
               ramp_s: float = 1.0) -> ObjectPath:
        """Straight line to ``goal`` (x, y, yaw), the heading interpolated, with the speed
        profile of :func:`smooth_speed_profile`."""
        taus = self._taus(duration_s)
        s = smooth_progress(taus, duration_s, ramp_s)
        a, g = self.end, np.asarray(goal, dtype=float)
        d = g - a
        d[2] = wrap_angle(d[2])
        poses = a[None] + s[:, None] * d[None]
        self._append("travel", taus, poses, smooth_speed_profile(taus, duration_s, ramp_s))
        return self

    def drive(self, v_xy: tuple[float, float], wz: float, frame: str, duration_s: float,
              ramp_s: float = 1.0) -> ObjectPath:
        """Constant commanded velocity (the paper's joystick) ramped in and out:
        ``v_xy`` (m/s) in the world or in the moving object frame, ``wz`` (rad/s)."""
        taus = self._taus(duration_s)
        scale = smooth_speed_profile(taus, duration_s, ramp_s)
        poses = np.empty((len(taus), 3))
        p = self.end
        poses[0] = p
        v = np.asarray(v_xy, dtype=float)
        for i in range(1, len(taus)):
            dt = taus[i] - taus[i - 1]
            sc = 0.5 * (scale[i] + scale[i - 1])
            yaw_mid = p[2] + 0.5 * sc * wz * dt
            if frame == "object":
                c, s_ = math.cos(yaw_mid), math.sin(yaw_mid)
                vw = np.array([c * v[0] - s_ * v[1], s_ * v[0] + c * v[1]])
            else:
                vw = v
            p = p + np.array([*(sc * vw * dt), sc * wz * dt])
            poses[i] = p
        self._append("drive", taus, poses, scale)
        return self

    # ------------------------------------------------------------------ queries
    def pose_at(self, t: float) -> np.ndarray:
        """(x, y, yaw) at time ``t`` (s); clamped to the ends."""
        ts = self.t
        if t <= ts[0]:
            return self.poses[0].copy()
        if t >= ts[-1]:
            return self.poses[-1].copy()
        i = bisect_right(ts, t) - 1  # (np.searchsorted would copy the list)
        u = (t - ts[i]) / (ts[i + 1] - ts[i])
        return (1 - u) * self.poses[i] + u * self.poses[i + 1]

    def speed_scale_at(self, t: float) -> float:
        """Planned speed as a fraction of the cruise speed (0 while holding/wiggling)."""
        ts = self.t
        if t <= ts[0] or t >= ts[-1]:
            return 0.0
        i = bisect_right(ts, t) - 1  # (np.searchsorted would copy the list)
        return float(self.speed_scale[i])

    def direction_at(self, t: float, dt: float = 0.05) -> np.ndarray:
        """Unit planned direction of the origin's motion near ``t`` (world, (2,)); zeros
        when it does not move."""
        a, b = self.pose_at(t - dt), self.pose_at(t + dt)
        d = b[:2] - a[:2]
        n = float(np.linalg.norm(d))
        return d / n if n > 1e-9 else np.zeros(2)

    def segment_at(self, t: float) -> str | None:
        for seg in self.segments:
            if seg.t_start <= t < seg.t_end:
                return seg.kind
        return None

    def length_m(self) -> float:
        P = np.asarray(self.poses)
        return float(np.linalg.norm(np.diff(P[:, :2], axis=0), axis=1).sum())




def planar_of(T: np.ndarray) -> np.ndarray:
    """(x, y, yaw) of a 4x4 transform."""
    return np.array([T[0, 3], T[1, 3], math.atan2(T[1, 0], T[0, 0])])


def travel_duration(start, goal, speed_mps: float, turn_rate_rad_s: float,
                    limits, step_period_s: float, ramp_s: float,
                    step_fraction: float = 0.8) -> float:
    """Duration (s) of a straight travel from ``start`` to ``goal`` (object poses): the
    slowest of the speed, the turn rate and the robot's step limits (the robot, keeping
    its stance, moves by the same increments; each step may use ``step_fraction`` of a
    limit; the first and last ``ramp_s`` are counted at half speed)."""
    d = np.asarray(goal, float) - np.asarray(start, float)
    d[2] = wrap_angle(float(d[2]))
    dist = float(np.linalg.norm(d[:2]))
    # the motion seen from the object's (= the robot's) heading at the start
    c, s = math.cos(start[2]), math.sin(start[2])
    local = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
    per_step = []
    if local[0] > 0:
        per_step.append(local[0] / (step_fraction * limits.forward_m))
    else:
        per_step.append(-local[0] / (step_fraction * limits.backward_m))
    per_step.append(abs(local[1]) / (step_fraction * limits.lateral_m))
    per_step.append(abs(d[2]) / (step_fraction * limits.yaw_rad))
    cruise = max(dist / speed_mps, abs(d[2]) / turn_rate_rad_s, max(per_step) * step_period_s)
    return cruise + ramp_s


def footsteps_following(path: ObjectPath, T_object_mid: np.ndarray, feet: dict,
                        t_walk: float, timing, spacing_m: float, lead_s: float,
                        t_until: float | None = None) -> list:
    """Footsteps that keep the robot's stance relative to the object along ``path``.

    Args:
        path: the object's planned motion.
        T_object_mid: the mid-feet frame in the object frame (4x4) to keep.
        feet: the standing feet now, ``{"left": Footstep, "right": Footstep}``.
        t_walk: time the controller starts the walk (s).
        timing: the controller's :class:`GaitTiming`.
        spacing_m: lateral distance between the sole centres (m).
        lead_s: each foot lands where the stance will be this long after its landing.
        t_until: the walk covers the path up to this time (default: the path's end).

    Returns the footsteps in order; the last two put the feet side by side at the stance
    of the path's final pose. Empty when the path does not move the stance.
    """
    from csgc.control.footsteps import LEFT, RIGHT, foot_beside, mid_feet_pose

    t_until = path.t_end if t_until is None else t_until
    period = timing.single_support_s + timing.double_support_s
    t_first_land = t_walk + timing.start_delay_s + timing.start_shift_s + timing.single_support_s

    def stance(t: float) -> np.ndarray:
        return planar_of(T_planar(path.pose_at(t)) @ T_object_mid)

    start = mid_feet_pose(feet[LEFT], feet[RIGHT])
    final = stance(t_until)
    d = final - start
    d[2] = wrap_angle(float(d[2]))
    if np.linalg.norm(d[:2]) < 0.01 and abs(d[2]) < math.radians(1.0):
        return []
    # first foot: the side of the lateral motion / turn, seen from the robot
    c, s = math.cos(start[2]), math.sin(start[2])
    lateral = -s * d[0] + c * d[1]
    side = LEFT if lateral + 0.3 * d[2] > 1e-6 else RIGHT
    steps = []
    k = 0
    while True:
        t_land = t_first_land + k * period
        pose = stance(min(t_land + lead_s, t_until))
        steps.append(foot_beside(pose, side, spacing_m))
        side = RIGHT if side == LEFT else LEFT
        k += 1
        if t_land + lead_s >= t_until or k > 400:
            break
    steps.append(foot_beside(final, side, spacing_m))
    return steps
