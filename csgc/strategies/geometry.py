"""Rigid-body geometry the strategies and the object kinds share, one definition each.

Poses are 4x4 homogeneous transforms (numpy), rotations 3x3; planar poses are
``(x, y, yaw)``. Metres and radians; "world" is the controller's odometry frame, z up.
The plain rotations about z and the angle wrap are in :mod:`csgc.control.smallmath`.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

from csgc.control.smallmath import rot_z


def make_T(R: np.ndarray, p: Any) -> np.ndarray:
    """The 4x4 pose with rotation ``R`` (3x3) and translation ``p`` (3,)."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def rotation_from_axes(approach: np.ndarray, bar: np.ndarray) -> np.ndarray:
    """Hand rotation with x = approach, y = bar, z = x cross y (columns, object frame):
    robot.yaml's hand convention (x palm to fingertips, y along the bar, z closing)."""
    x = np.asarray(approach, dtype=float) / np.linalg.norm(approach)
    y = np.asarray(bar, dtype=float) / np.linalg.norm(bar)
    return np.column_stack([x, y, np.cross(x, y)])


def T_world_object(x: float, y: float, yaw: float) -> np.ndarray:
    """Object frame in the world: origin on the floor at (x, y) (m), rotated ``yaw`` (rad)."""
    return make_T(rot_z(yaw), [x, y, 0.0])


def T_planar(pose) -> np.ndarray:
    """4x4 transform of a planar pose (x, y, yaw), z = 0."""
    x, y, yaw = (float(v) for v in pose[:3])
    c, s = math.cos(yaw), math.sin(yaw)
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:2, 3] = (x, y)
    return T


def axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    """3x3 rotation by ``angle`` (rad) about the ``axis`` (3,), normalised here (Rodrigues)."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def rotate_about(T: np.ndarray, point: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """The pose ``T`` (4x4, world) rotated by ``angle`` (rad) about the world line through
    ``point`` along ``axis``."""
    R = axis_angle(axis, angle)
    out = np.eye(4)
    out[:3, :3] = R @ T[:3, :3]
    out[:3, 3] = point + R @ (T[:3, 3] - point)
    return out


def rotate_about_line(T: np.ndarray, p_a: np.ndarray, p_b: np.ndarray, angle: float) -> np.ndarray:
    """``T`` (4x4) rotated by ``angle`` (rad) about the line from ``p_a`` to ``p_b``."""
    p_a = np.asarray(p_a, float)
    return rotate_about(T, p_a, np.asarray(p_b, float) - p_a, angle)


def bottom_corners(model: Mapping[str, Any]) -> np.ndarray:
    """(4, 2) bottom corners in the object frame, order: back-left, back-right,
    front-right, front-left (back = +x, left = +y) (m)."""
    L, W, _ = (float(v) for v in model["size_m"])
    return np.array([[L / 2, W / 2], [L / 2, -W / 2], [-L / 2, -W / 2], [-L / 2, W / 2]])


def pose_error(pose: Sequence[float], goal: Sequence[float]) -> tuple[float, float]:
    """(position error (m), |yaw error| (rad)) of a planar pose against the goal."""
    return (math.hypot(goal[0] - pose[0], goal[1] - pose[1]),
            abs(math.remainder(goal[2] - pose[2], math.tau)))


def support_top_height(support: Mapping[str, Any]) -> float:
    """Height of the supporting surface above the support's frame origin (m)."""
    if support.get("deck_height_m") is not None:
        return float(support["deck_height_m"])
    return float(support["size_m"][2])


def handle_in_hand(geometry: Any, handle_radius_m: float, theta_thumb: float,
                   theta_fingers: float, max_offset_m: float = 0.045) -> tuple[float, float] | None:
    """Where a closed hand holds a round handle, from its two jaw encoders: the handle
    centre's offset from the grasp point in the hand frame, (along the approach x, along
    the closing axis z) (m), or None when the angles fit no two-jaw contact.

    The planar jaw model of :func:`csgc.robots.jaw_contact_angle`: a jaw hinged at
    lateral ``d`` touches a handle centred at depth ``a`` beyond the hinge line and
    lateral ``c`` when ``(d - c) cos t - a sin t = r + rho``; the thumb's hinge is on +z,
    the fingers' on -z. Both jaws on the handle give two linear equations in (a, c).
    Checked against the simulator (bar 1.3 cm beyond the grasp point: 1.28 cm from the
    encoders; 2.2 cm and 0.5 cm: 2.1 and 0.46 cm)."""
    d = float(geometry.hinge_offset_m)
    rho = float(handle_radius_m) + float(geometry.finger_radius_m)
    s1, c1 = math.sin(theta_thumb), math.cos(theta_thumb)
    s2, c2 = math.sin(theta_fingers), math.cos(theta_fingers)
    # thumb: a s1 + c c1 = d c1 - rho ; fingers: a s2 - c c2 = d c2 - rho
    det = -s1 * c2 - c1 * s2
    if abs(det) < 1e-6:
        return None
    b1, b2 = d * c1 - rho, d * c2 - rho
    a = (-b1 * c2 - c1 * b2) / det
    c = (s1 * b2 - s2 * b1) / det
    dx, dz = a - float(geometry.hinge_to_grasp_m), c
    if not (math.isfinite(dx) and math.isfinite(dz)) or abs(dx) > max_offset_m or abs(dz) > max_offset_m:
        return None
    return dx, dz
