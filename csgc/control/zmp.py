"""Zero Moment Point: measured from foot wrenches, and modelled with hand forces.

Frames: world, z up, the ground (ZMP plane) at ``z = ground_z``. Forces are the ones
applied ON the robot (by the ground, by the object at the hands).

Model with hand forces (Harada et al. 2003), point-mass robot of mass ``M`` at COM ``c``
with horizontal COM acceleration ``a`` and hand forces ``f_i`` applied at ``h_i``
(heights measured from the ZMP plane), wrist torques ``t_i``:

    p_x = (M g c_x - M c_z a_x + sum(h_iz f_ix - h_ix f_iz + t_iy)) / (M g - sum f_iz)
    p_y = (M g c_y - M c_z a_y + sum(h_iz f_iy - h_iy f_iz - t_ix)) / (M g - sum f_iz)

Without hand forces this is the cart-table ZMP ``c - c_z a / g``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import lru_cache

import numpy as np

GRAVITY = 9.81


def _ground_moments(wrench: np.ndarray, T_world_sensor: np.ndarray,
                    ground_z: float) -> tuple[float, float, float, float, float]:
    """(fx, fy, fz, mx, my) of one sensor's wrench in the world: force (N) and moments
    about the world point (0, 0, ``ground_z``) (N m), on Python floats (numpy's per-call
    cost dominates on 3-vectors; this runs every tick)."""
    (r00, r01, r02, px), (r10, r11, r12, py), (r20, r21, r22, pz) = \
        np.asarray(T_world_sensor, dtype=float)[:3].tolist()
    wfx, wfy, wfz, wtx, wty, wtz = np.asarray(wrench, dtype=float)[:6].tolist()
    pz -= ground_z
    fx = r00 * wfx + r01 * wfy + r02 * wfz
    fy = r10 * wfx + r11 * wfy + r12 * wfz
    fz = r20 * wfx + r21 * wfy + r22 * wfz
    tx = r00 * wtx + r01 * wty + r02 * wtz
    ty = r10 * wtx + r11 * wty + r12 * wtz
    return fx, fy, fz, py * fz - pz * fy + tx, pz * fx - px * fz + ty


def zmp_from_foot_wrenches(
    wrenches: Sequence[np.ndarray],
    T_world_sensors: Sequence[np.ndarray],
    ground_z: float = 0.0,
    min_normal_force_n: float = 20.0,
) -> tuple[np.ndarray | None, float]:
    """Measured ZMP from 6-axis foot sensors.

    Args:
        wrenches: per foot, ``[fx, fy, fz, tx, ty, tz]`` in the sensor frame (N, N m),
            the wrench applied ON the robot at the sensor origin.
        T_world_sensors: per foot, 4x4 pose of the sensor frame in the world (m).
        ground_z: height of the ZMP plane (m).
        min_normal_force_n: below this total vertical force there is no ZMP (flight).

    Returns:
        (zmp_xy (2,) world or None, total vertical force fz (N)).
    """
    fz_tot = 0.0
    mx = 0.0  # moments about the world point (0, 0, ground_z)
    my = 0.0
    for w, T in zip(wrenches, T_world_sensors):
        _, _, fz, mx_i, my_i = _ground_moments(w, T, ground_z)
        fz_tot += fz
        mx += mx_i
        my += my_i
    if fz_tot < min_normal_force_n:
        return None, fz_tot
    return np.array([-my / fz_tot, mx / fz_tot]), fz_tot


def foot_pressure_centre(wrench: np.ndarray, T_world_sensor: np.ndarray,
                         ground_z: float = 0.0) -> tuple[float, float, float]:
    """(x, y, fz) of one foot: its centre of pressure on the ground plane (m, world) and
    vertical force (N); x, y are NaN when fz <= 0. The ZMP of several feet is the
    fz-weighted mean of their centres of pressure (same plane)."""
    _, _, fz, mx, my = _ground_moments(wrench, T_world_sensor, ground_z)
    if fz <= 0.0:
        return float("nan"), float("nan"), fz
    return -my / fz, mx / fz, fz


def _hand_terms(
    hand_points: np.ndarray, hand_forces: np.ndarray, hand_torques: np.ndarray | None,
    ground_z: float,
) -> tuple[np.ndarray, float]:
    """(moment-like numerator terms (2,), total vertical hand force) of the Harada ZMP."""
    h = np.asarray(hand_points, dtype=float).reshape(-1, 3).tolist()  # (n, 3), n >= 1
    f = np.asarray(hand_forces, dtype=float).reshape(-1, 3).tolist()
    nx = ny = fz_total = 0.0
    for (hx, hy, hz), (fx, fy, fz) in zip(h, f):
        hz -= ground_z
        nx += hz * fx - hx * fz
        ny += hz * fy - hy * fz
        fz_total += fz
    if hand_torques is not None:
        for tx, ty, _ in np.asarray(hand_torques, dtype=float).reshape(-1, 3).tolist():
            nx += ty
            ny -= tx
    return np.array([nx, ny]), fz_total


def zmp_with_hand_forces(
    com: np.ndarray,
    com_acc: np.ndarray,
    mass_kg: float,
    hand_points: np.ndarray,
    hand_forces: np.ndarray,
    hand_torques: np.ndarray | None = None,
    ground_z: float = 0.0,
    g: float = GRAVITY,
) -> np.ndarray:
    """Total ZMP (world xy, m) of the point-mass robot pushed at its hands (formula above).

    Args:
        com: COM position (3,) world (m); com_acc: horizontal COM acceleration (2 or 3,) m/s^2.
        hand_points: (n, 3) application points (m); hand_forces: (n, 3) forces on robot (N);
        hand_torques: (n, 3) torques on robot (N m) or None.
    """
    c = np.asarray(com, dtype=float)
    a = np.asarray(com_acc, dtype=float)[:2]
    cz = c[2] - ground_z
    num_h, fz = _hand_terms(hand_points, hand_forces, hand_torques, ground_z)
    mg = mass_kg * g
    return (mg * c[:2] - mass_kg * cz * a + num_h) / (mg - fz)


class HandForceZmpCompensation:
    """Affine map from the wanted total ZMP to the cart-table (gravity+inertia) ZMP.

    With hand forces held constant, the total ZMP equals ``p_ref`` when the cart-table
    ZMP follows ``p_gi = scale * p_ref + offset``; ``scale = (M g - F_z) / (M g)`` and
    ``offset = -numerator_hands / (M g)``. The preview controller is fed ``p_gi``.
    A backward force ``F < 0`` at height ``h`` gives ``offset_x = -h F / (M g) > 0``:
    the COM leans into the push.
    """

    def __init__(self, scale: float = 1.0, offset: np.ndarray | None = None) -> None:
        self.scale = float(scale)
        self.offset = np.zeros(2) if offset is None else np.asarray(offset, dtype=float)

    @staticmethod
    def from_hand_forces(
        mass_kg: float,
        hand_points: np.ndarray,
        hand_forces: np.ndarray,
        hand_torques: np.ndarray | None = None,
        ground_z: float = 0.0,
        g: float = GRAVITY,
    ) -> "HandForceZmpCompensation":
        num_h, fz = _hand_terms(hand_points, hand_forces, hand_torques, ground_z)
        mg = mass_kg * g
        return HandForceZmpCompensation((mg - fz) / mg, -num_h / mg)

    def apply(self, p_ref_total: np.ndarray) -> np.ndarray:
        """Cart-table ZMP reference (..., 2) for the wanted total ZMP (..., 2)."""
        return self.scale * np.asarray(p_ref_total) + self.offset


def support_polygon_margin(point_xy: np.ndarray, polygon_xy: np.ndarray) -> float:
    """Signed distance (m) from a point to the edges of a convex polygon.

    Positive inside (distance to the nearest edge), negative outside. ``polygon_xy`` is
    (n, 2) in counter-clockwise order.
    """
    poly = np.asarray(polygon_xy, dtype=float).tolist()  # Python floats in the loops
    return polygon_margin(float(point_xy[0]), float(point_xy[1]), poly)


def polygon_margin(px: float, py: float, poly) -> float:
    """:func:`support_polygon_margin` of the point (px, py) for a polygon given as a
    sequence of (x, y) pairs of Python floats (the per-tick form)."""
    n = len(poly)
    inside_margin = np.inf
    outside = False
    for i in range(n):
        ax, ay = poly[i]
        bx, by = poly[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        length = (ex * ex + ey * ey) ** 0.5
        signed = ((px - ax) * ey - (py - ay) * ex) / length  # > 0 outside this edge
        if signed > 0:
            outside = True
        inside_margin = min(inside_margin, -signed)
    if not outside:
        return float(inside_margin)
    best = np.inf
    for i in range(n):
        ax, ay = poly[i]
        bx, by = poly[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        t = min(1.0, max(0.0, ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey)))
        dx, dy = px - (ax + t * ex), py - (ay + t * ey)
        best = min(best, (dx * dx + dy * dy) ** 0.5)
    return -float(best)


def support_margins(points_xy: np.ndarray, corners_xy: np.ndarray, active: np.ndarray,
                    chunk: int = 2048) -> np.ndarray:
    """:func:`support_polygon_margin` of many points at once, each in the convex hull of
    its own corner set: point ``i`` (``points_xy`` (n, 2), m) against the hull of
    ``corners_xy[i]`` ((n, k, 2), m) restricted to ``active[i]`` ((n, k) bool). Positive
    inside (distance to the nearest edge), negative outside (minus the distance to the
    polygon), NaN when the active corners span no polygon (fewer than 3 not collinear).

    No hull is built: a pair of active corners is a hull edge when every other active
    corner lies on one side of its line (within 1e-9 m); corners on a hull edge only add
    sub-segments of the same line, which give the same distances. k corners give
    k (k - 1) / 2 candidate edges (28 for two soles); ``chunk`` rows at a time bound the
    memory (the evaluation of a long run).
    """
    z = np.asarray(points_xy, dtype=float)
    P = np.asarray(corners_xy, dtype=float)
    act = np.asarray(active, dtype=bool)
    out = np.empty(len(z))
    for i0 in range(0, len(z), chunk):
        out[i0 : i0 + chunk] = _support_margins(z[i0 : i0 + chunk], P[i0 : i0 + chunk],
                                                act[i0 : i0 + chunk])
    return out


def _support_margins(z: np.ndarray, P: np.ndarray, act: np.ndarray) -> np.ndarray:
    k = P.shape[1]
    i, j = np.triu_indices(k, 1)
    A = P[:, i]  # (n, m, 2): the candidate edges' start and direction
    e = P[:, j] - A
    length = np.hypot(e[..., 0], e[..., 1])
    safe = np.where(length > 0.0, length, 1.0)
    # the side of every corner relative to every candidate edge (distance, m)
    d = P[:, None, :, :] - A[:, :, None, :]  # (n, m, k, 2)
    side = (e[..., None, 0] * d[..., 1] - e[..., None, 1] * d[..., 0]) / safe[..., None]
    ignored = ~act[:, None, :]
    left = np.all((side >= -1e-9) | ignored, axis=2)
    right = np.all((side <= 1e-9) | ignored, axis=2)
    edge = act[:, i] & act[:, j] & (length > 1e-9) & (left ^ right)  # both: all collinear
    # the point's signed distance to each edge line, positive on the polygon's side
    dz = z[:, None, :] - A
    signed = np.where(left, 1.0, -1.0) * (e[..., 0] * dz[..., 1] - e[..., 1] * dz[..., 0]) / safe
    inside = np.min(np.where(edge, signed, np.inf), axis=1)
    # outside: the distance to the nearest point of the edges (as segments)
    t = np.clip(np.sum(dz * e, axis=-1) / (safe * safe), 0.0, 1.0)
    gap = np.hypot(dz[..., 0] - t * e[..., 0], dz[..., 1] - t * e[..., 1])
    outside = -np.min(np.where(edge, gap, np.inf), axis=1)
    margin = np.where(inside >= 0.0, inside, outside)
    return np.where(edge.any(axis=1), margin, np.nan)


def convex_hull_ccw(points_xy: np.ndarray) -> np.ndarray:
    """Convex hull (counter-clockwise, monotone chain) of 2-D points, shape (m, 2)."""
    pts = sorted(set(map(tuple, np.round(np.asarray(points_xy, dtype=float), 12).tolist())))
    if len(pts) <= 2:
        return np.array(pts)
    lower, upper = _half_hull(pts), _half_hull(reversed(pts))
    return np.array(lower[:-1] + upper[:-1])


def _half_hull(points) -> list:
    """One chain of the monotone-chain hull: keeps only left turns (cross product > 0)."""
    hull: list = []
    for p in points:
        px, py = p
        while len(hull) >= 2:
            (ox, oy), (ax, ay) = hull[-2], hull[-1]
            if (ax - ox) * (py - oy) - (ay - oy) * (px - ox) > 0:
                break
            hull.pop()
        hull.append(p)
    return hull


def foot_corners_world(T_world_sole: np.ndarray, length_m: float, width_m: float) -> np.ndarray:
    """The four sole corners (4, 2) in world xy for a sole frame at the sole centre."""
    return (T_world_sole[:2] @ _sole_corners_local(float(length_m), float(width_m))).T


@lru_cache(maxsize=32)
def _sole_corners_local(length_m: float, width_m: float) -> np.ndarray:
    """(4, 4) homogeneous sole corners as columns (a constant per foot size)."""
    hx, hy = length_m / 2.0, width_m / 2.0
    local = np.array([[hx, hy, 0, 1], [-hx, hy, 0, 1], [-hx, -hy, 0, 1], [hx, -hy, 0, 1.0]]).T
    local.setflags(write=False)
    return local
