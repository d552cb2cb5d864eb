"""A pushed object's way around an obstacle it met: the re-planned Objective Motion.

Paper Sec. V-C (b-1), "re-try by modifying the Objective Motion". The robot knows of the
obstacle only where the object touched it
(:class:`csgc.strategies.obstacle_location.ObstacleContact`), not its size, and a rigid contact is often one corner or edge of it. The planner takes
the obstacle as a box (:func:`obstacle_box`) that holds every obstacle up to
:data:`ASSUMED_OBSTACLE_SIZE_M` across (the robot's prior) touching the contact point
from beyond the face: that deep, and that wide to either side of the point (a bigger
obstacle is met again and re-planned around with both contacts). The detour keeps the
object's heading and a footprint at least ``margin_m`` clear of every box after the
back-off;
the footprint is the object's and the pushing robot's behind it (the robot walks where
the object was, and must not run into the obstacle either):

1. back off by ``back_off_m`` against the face normal (the object leaves the contact);
2. sidestep along the face to the nearer side that clears the boxes (ties: towards
   the goal's side);
3. go along the normal until the footprint's trailing edge (the robot's back) has passed
   the boxes (or to the goal's depth, if that is further);
4. sidestep back to the goal's line; 5. go back to the goal if 3 went beyond it.

Waypoints: planar poses (x, y, yaw) (m, rad) in the controller's world (odometry) frame.
Pure numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

ASSUMED_OBSTACLE_SIZE_M = 0.35
"""The robot's prior on an unknown obstacle's size (m): no wider or deeper than this (a
0.3 m box fits). A larger one is met again and re-planned around with both contacts."""
MARGIN_M = 0.08
"""Least clearance (m) the detour keeps between the footprint and the obstacle boxes."""
BACK_OFF_M = 0.12
"""How far the object backs off from the contact before it sidesteps (m)."""
EDGE_SAMPLE_M = 0.02
"""Spacing (m) of the points along the rectangles' edges the clearance is checked at."""


@dataclass(frozen=True)
class Rect:
    """A planar rectangle: centre (2,) (m, world), heading ``yaw`` (rad) of its first
    axis, half sizes ``half`` (2,) (m) along its axes."""

    centre: np.ndarray
    yaw: float
    half: np.ndarray

    def _R(self) -> np.ndarray:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return np.array([[c, -s], [s, c]])

    def distances(self, points) -> np.ndarray:
        """Signed distances (n,) (m) from ``points`` (n, 2) to the rectangle (negative
        inside)."""
        q = np.abs((np.asarray(points, dtype=float)[:, :2] - self.centre) @ self._R())
        inside = np.all(q <= self.half, axis=1)
        out = np.linalg.norm(np.maximum(q - self.half, 0.0), axis=1)
        return np.where(inside, -np.min(self.half - q, axis=1), out)

    def distance(self, xy) -> float:
        """Signed distance (m) from ``xy`` to the rectangle (negative inside)."""
        return float(self.distances(np.asarray(xy, dtype=float)[None, :2])[0])

    def boundary(self, spacing: float = EDGE_SAMPLE_M) -> np.ndarray:
        """Points (n, 2) along the edges, the corners included, at most ``spacing`` apart."""
        R, h = self._R(), self.half
        corners = [np.array(v) * h for v in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
        pts = []
        for a, b in zip(corners, corners[1:] + corners[:1]):
            n = max(2, math.ceil(float(np.linalg.norm(b - a)) / spacing) + 1)
            pts.extend(a + u * (b - a) for u in np.linspace(0.0, 1.0, n)[:-1])
        return self.centre + np.array(pts) @ R.T


def obstacle_box(contact, size_m: float = ASSUMED_OBSTACLE_SIZE_M) -> Rect:
    """The planner's obstacle for one contact: every obstacle up to ``size_m`` across that
    touches the contact point (within its stated bounds) from beyond the face lies inside:
    from the face (less the along bound) to ``size_m`` beyond it (plus the bound) along the
    normal, ``size_m`` (plus the lateral bound) to either side of the point along it."""
    depth = size_m + 2.0 * contact.along_bound_m
    centre = contact.xy + (size_m / 2.0) * contact.normal
    yaw = math.atan2(float(contact.normal[1]), float(contact.normal[0]))
    return Rect(centre, yaw, np.array([depth / 2.0, size_m + contact.lateral_bound_m]))


def footprint_rect(pose, footprint) -> Rect:
    """The rectangle ``footprint`` = (x_min, x_max, y_min, y_max) (m, object frame) of an
    object at ``pose`` (x, y, yaw), in the world."""
    x, y, yaw = (float(v) for v in pose)
    x0, x1, y0, y1 = (float(v) for v in footprint)
    c, s = math.cos(yaw), math.sin(yaw)
    mid = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
    return Rect(np.array([x, y]) + np.array([c * mid[0] - s * mid[1], s * mid[0] + c * mid[1]]),
                yaw, np.array([(x1 - x0) / 2, (y1 - y0) / 2]))


def footprint_clearance(pose, footprint, obstacles) -> float:
    """Least distance (m) between the footprint rectangle ``footprint`` = (x_min, x_max,
    y_min, y_max) (m, object frame) at ``pose`` and the obstacle rectangles (negative:
    they overlap), from each one's edge points (:data:`EDGE_SAMPLE_M` apart, corners
    included) to the other."""
    foot = footprint_rect(pose, footprint)
    best = math.inf
    for ob in obstacles:
        best = min(best, float(ob.distances(foot.boundary()).min()),
                   float(foot.distances(ob.boundary()).min()))
    return best


@dataclass(frozen=True)
class Detour:
    """A re-planned Objective Motion around obstacles.

    Attributes:
        waypoints: planar poses to travel through in order, after ``start`` (m, rad).
        side: ``"left"`` or ``"right"`` of the face normal the object passes on.
        min_clearance_m: the footprint's least clearance to the obstacles along the legs
            after the back-off (m), sampled every 2 cm.
    """

    waypoints: tuple[np.ndarray, ...]
    side: str
    min_clearance_m: float


def plan_detour(start, goal, normal, obstacles, footprint,
                back_off_m: float = BACK_OFF_M, margin_m: float = MARGIN_M) -> Detour:
    """The detour from ``start`` (the object's pose, touching the obstacle) to ``goal``
    (poses (x, y, yaw)) around the ``obstacles`` (:class:`Rect`), ``normal`` the contact
    face's outward normal (unit (2,), world), ``footprint`` = (x_min, x_max, y_min, y_max) the rectangle (m,
    object frame) to keep clear: the object's and the pushing robot's; see the module
    docstring."""
    start = np.asarray(start, dtype=float)
    goal = np.asarray(goal, dtype=float)
    n = np.asarray(normal, dtype=float)[:2]
    e = np.array([-n[1], n[0]])
    o = start[:2]

    def local(xy):
        d = np.asarray(xy, dtype=float)[:2] - o
        return float(d @ n), float(d @ e)

    def world(a, b, yaw):
        p = o + a * n + b * e
        return np.array([p[0], p[1], yaw])

    # the footprint's extents along n and e at the start heading (from the object origin)
    rel = start[2] - math.atan2(n[1], n[0])
    cr, sr = math.cos(rel), math.sin(rel)
    x0, x1, y0, y1 = (float(v) for v in footprint)
    corners = [(cr * x - sr * y, sr * x + cr * y) for x in (x0, x1) for y in (y0, y1)]
    min_n = min(a for a, _ in corners)
    min_e, max_e = min(b for _, b in corners), max(b for _, b in corners)
    pts = [local(p) for ob in obstacles for p in ob.boundary()]
    lo, hi = min(b for _, b in pts), max(b for _, b in pts)
    far = max(a for a, _ in pts)
    right, left = lo - margin_m - max_e, hi + margin_m - min_e
    g_a, g_b = local(goal)
    if abs(abs(right) - abs(left)) < 1e-3:
        side_b = left if g_b >= 0 else right
    else:
        side_b = right if abs(right) < abs(left) else left
    pass_a = max(g_a, far + margin_m - min_n)
    yaw0 = float(start[2])
    wps = [world(-back_off_m, 0.0, yaw0), world(-back_off_m, side_b, yaw0),
           world(pass_a, side_b, yaw0), world(pass_a, g_b, float(goal[2]))]
    if pass_a > g_a + 1e-6:
        wps.append(goal.copy())
    clearance = math.inf
    for p, q in zip(wps[:-1], wps[1:]):
        n_s = max(2, math.ceil(float(np.linalg.norm(q[:2] - p[:2])) / 0.02) + 1)
        for u in np.linspace(0.0, 1.0, n_s):
            pose = p + u * (q - p)
            clearance = min(clearance, footprint_clearance(pose, footprint, obstacles))
    return Detour(tuple(wps), "left" if side_b > 0 else "right", clearance)
