"""Where a pushed object met a fixed obstacle, from its believed pose and the wrist wrenches.

When a push is found blocked (:mod:`csgc.strategies.obstacle_detection`) the object is
pressed against the obstacle: the contact lies on the face of the object's footprint that
leads the push (the face whose outward normal is closest to the planned direction), at
the believed pose. Where along that face follows from the moment balance of the object
(quasi-static, about the vertical): the hands' wrenches on the object, the resistance
(taken as the estimated resistance force against the push, acting at the turning axis,
and no moment) and the obstacle's force at the contact point ``c + t e`` (``c`` the face
centre, ``e`` its unit tangent) sum to zero, so

    t = -M_c / (e x F_o)_z,   F_o = -(sum of the hands' forces) - R,

``M_c`` the moment of the hands and of ``R`` about ``c``. The unknown parts give the
stated lateral bound: the resistance's lateral part (up to the resistance force) on its
arm ``|o - c|`` and the turning resistance (up to its moment),
``(|o - c| F_res + M_res) / |(e x F_o)_z|``, at most the distance to the face's far
end. Along the face normal, the uncertainty is the belief's: :data:`ALONG_BOUND_M`.

Frames: the controller's world (odometry) frame, planar; m, N, N m. Pure numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

ALONG_BOUND_M = 0.03
"""Stated error bound (m) of the contact point along the face normal: the object's
believed position error after the grasp's touch relocalisation (2 cm on the bundled cart)
plus the hands' compliance while pressed."""


@dataclass(frozen=True)
class ObstacleContact:
    """The estimated contact point with an obstacle.

    Attributes:
        xy: the contact point (m, world (odometry) frame).
        normal: the face's outward unit normal (2,): towards the obstacle.
        tangent: the face's unit tangent (2,), ``normal`` turned +90 deg.
        offset_m: the point's position along ``tangent`` from the face centre (m).
        lateral_bound_m: stated bound of the error along ``tangent`` (m).
        along_bound_m: stated bound of the error along ``normal`` (m).
        obstacle_force_n: the obstacle's estimated force on the object (2,) (N).
    """

    xy: np.ndarray
    normal: np.ndarray
    tangent: np.ndarray
    offset_m: float
    lateral_bound_m: float
    along_bound_m: float
    obstacle_force_n: np.ndarray


def leading_face(pose, half_length_m: float, half_width_m: float, direction
                 ) -> tuple[np.ndarray, np.ndarray, float]:
    """The footprint face leading a motion along ``direction`` (world unit (2,)):
    (centre (2,), outward normal (2,), half length of the face (m)), world frame, for a
    rectangle of half sizes ``half_length_m`` (object x) by ``half_width_m`` (object y)
    centred on the object frame's origin at ``pose`` (x, y, yaw)."""
    x, y, yaw = (float(v) for v in pose)
    c, s = math.cos(yaw), math.sin(yaw)
    ax, ay = np.array([c, s]), np.array([-s, c])
    d = np.asarray(direction, dtype=float)[:2]
    faces = [(ax, half_length_m, half_width_m), (-ax, half_length_m, half_width_m),
             (ay, half_width_m, half_length_m), (-ay, half_width_m, half_length_m)]
    normal, depth, half_face = max(faces, key=lambda f: float(f[0] @ d))
    return np.array([x, y]) + depth * normal, normal, half_face


def _cross_z(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def locate_contact(pose, half_length_m: float, half_width_m: float, direction,
                   turning_axis_xy, points, forces, moments, resistance_force_n: float,
                   resistance_moment_nm: float) -> ObstacleContact:
    """The contact point (module docstring).

    Args:
        pose: the object's believed planar pose (x, y, yaw) (m, rad).
        half_length_m, half_width_m: the footprint's half sizes (m).
        direction: the planned push direction (unit (2,)).
        turning_axis_xy: where the resistance acts (m, (2,) or more).
        points: (n, 3) the wrench points (m); forces, moments: (n, 3) the hands' forces
            (N) and moments (N m, about those points) on the object, time-averaged.
        resistance_force_n, resistance_moment_nm: the estimated resistance (N, N m).
    """
    centre, normal, half_face = leading_face(pose, half_length_m, half_width_m, direction)
    tangent = np.array([-normal[1], normal[0]])
    d = np.asarray(direction, dtype=float)[:2]
    f_res = max(float(resistance_force_n), 0.0)
    R = -f_res * d
    P = np.asarray(points, dtype=float)[:, :2]
    F = np.asarray(forces, dtype=float)[:, :2]
    N = np.asarray(moments, dtype=float)
    o = np.asarray(turning_axis_xy, dtype=float)[:2]
    m_c = sum(_cross_z(p - centre, f) for p, f in zip(P, F)) + float(N[:, 2].sum())
    m_c += _cross_z(o - centre, R)
    F_o = -F.sum(axis=0) - R
    lever = _cross_z(tangent, F_o)
    arm = float(np.linalg.norm(o - centre))
    if abs(lever) < 1e-6:
        t, bound = 0.0, half_face
    else:
        t = float(np.clip(-m_c / lever, -half_face, half_face))
        bound = (arm * f_res + abs(float(resistance_moment_nm))) / abs(lever)
        bound = min(bound, half_face + abs(t))  # the true point is on the face
    return ObstacleContact(xy=centre + t * tangent, normal=normal, tangent=tangent,
                           offset_m=t, lateral_bound_m=float(bound),
                           along_bound_m=ALONG_BOUND_M, obstacle_force_n=F_o)
