"""Smooth hand trajectories between two poses (minimum-jerk in time).

Position follows a quintic blend; orientation a slerp with the same blend. Poses are 4x4
homogeneous matrices in one frame (the controller's world); times in seconds.
"""

from __future__ import annotations

import numpy as np


def min_jerk(s: float) -> float:
    """Minimum-jerk blend of the normalised time s in [0, 1] (0 -> 0, 1 -> 1)."""
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)


def _quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix."""
    w = np.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2])) / 2.0
    x = np.sqrt(max(0.0, 1.0 + R[0, 0] - R[1, 1] - R[2, 2])) / 2.0
    y = np.sqrt(max(0.0, 1.0 - R[0, 0] + R[1, 1] - R[2, 2])) / 2.0
    z = np.sqrt(max(0.0, 1.0 - R[0, 0] - R[1, 1] + R[2, 2])) / 2.0
    x = np.copysign(x, R[2, 1] - R[1, 2])
    y = np.copysign(y, R[0, 2] - R[2, 0])
    z = np.copysign(z, R[1, 0] - R[0, 1])
    q = np.array([w, x, y, z])
    return q / np.linalg.norm(q)


def _matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def slerp(q0: np.ndarray, q1: np.ndarray, s: float) -> np.ndarray:
    d = float(np.dot(q0, q1))
    if d < 0.0:
        q1, d = -q1, -d
    if d > 0.9995:
        q = q0 + s * (q1 - q0)
        return q / np.linalg.norm(q)
    theta = np.arccos(d)
    return (np.sin((1 - s) * theta) * q0 + np.sin(s * theta) * q1) / np.sin(theta)


class PoseTrajectory:
    """From ``T_start`` at ``t0`` to ``T_goal`` at ``t0 + duration_s`` (min-jerk)."""

    def __init__(self, T_start: np.ndarray, T_goal: np.ndarray, t0: float, duration_s: float):
        self.T_start, self.T_goal = np.asarray(T_start, float), np.asarray(T_goal, float)
        self.t0, self.duration = float(t0), max(float(duration_s), 1e-6)
        self._q0, self._q1 = _quat(self.T_start[:3, :3]), _quat(self.T_goal[:3, :3])

    def at(self, t: float) -> np.ndarray:
        s = min_jerk((t - self.t0) / self.duration)
        T = np.eye(4)
        T[:3, 3] = (1 - s) * self.T_start[:3, 3] + s * self.T_goal[:3, 3]
        T[:3, :3] = _matrix(slerp(self._q0, self._q1, s))
        return T

    def done(self, t: float) -> bool:
        return t >= self.t0 + self.duration


def duration_for(T_start: np.ndarray, T_goal: np.ndarray, speed_mps: float = 0.15,
                 min_s: float = 0.6) -> float:
    """A duration moving the origin at about ``speed_mps`` (at least ``min_s``)."""
    d = float(np.linalg.norm(np.asarray(T_goal)[:3, 3] - np.asarray(T_start)[:3, 3]))
    return max(min_s, 1.875 * d / speed_mps)  # 1.875: peak/mean speed of min-jerk
