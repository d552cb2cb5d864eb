"""Walking around known objects: a via pose for a walk whose straight line would take the
robot too close to another object's footprint.

The footstep planner walks straight from the current mid-feet pose to the target, turning
on the way. Other objects are known only from the task file's model (``size_m``
footprint about the object frame's origin) at the robot's belief; the simulator is never
read. Measured in the paper experiment: the straight walk from the pushed cart to the
basket's stance passed 0.26 m (mid-feet point) from the cart's corner; the left hand,
forearm and thumb (hanging 0.6-0.72 m up, below the 0.75 m deck) swept into its deck
edge, leg and handle bar and knocked the 12 kg cart 18 cm and 36 deg, so the basket was
later put 22 cm from where the cart really was.

Rule: for each other object, the walk's mid-feet point must keep at least the smaller of
``BODY_CLEARANCE_M`` and its distances at the start and at the target (a walk that starts
or ends next to an object, e.g. at the stand the basket waits on, may be that close
there, no closer on the way). A straight walk that breaks the rule gets one via pose,
the shortest of the candidates (the footprints' corners moved out by
``BODY_CLEARANCE_M + VIA_MARGIN_M`` along both of the object's axes) whose two legs keep
the rule; none found: straight on, unless the straight walk would run into an object
(:func:`blocked_walk`): then the reach refuses to walk (outcome ``way-blocked``). Frames:
the controller's world (odometry) frame, z up, metres and radians.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

BODY_CLEARANCE_M = 0.45
"""Distance (m) kept between the mid-feet point and another object's footprint: the
hands hang about 0.3 m beside and ahead of it and sway with the steps."""
VIA_MARGIN_M = 0.05
"""Via corners lie this much further out than the clearance (m)."""
SAMPLE_STEP_M = 0.02
"""Spacing of the points checked along a leg (m)."""
BLOCKED_M = 0.15
"""A straight walk whose mid-feet point comes nearer than this (m) to a footprint it is not
next to at its start or end, with no via around, runs into the object: the robot's trunk
and hanging arms reach about 0.25 m beside and ahead of the mid-feet point."""
TOLERANCE_M = 0.01
"""Slack on the start/target distances (m): a leg that leaves an object no closer than it
started is clear."""


def footprint_distance(model: Mapping[str, Any], belief: Any, xy: Iterable[float]) -> float:
    """Horizontal distance (m) from world ``xy`` to the object's footprint rectangle
    (``size_m`` x/y about its frame origin at the belief); 0 inside."""
    c, s = math.cos(belief.yaw), math.sin(belief.yaw)
    x, y = (float(v) for v in xy)
    dx, dy = x - belief.x, y - belief.y
    u, v = c * dx + s * dy, -s * dx + c * dy
    hu, hv = float(model["size_m"][0]) / 2.0, float(model["size_m"][1]) / 2.0
    return math.hypot(max(abs(u) - hu, 0.0), max(abs(v) - hv, 0.0))


def named_obstacles(ctx: Any) -> dict[str, tuple[Mapping[str, Any], Any]]:
    """Name -> (model, belief) of every known object with a footprint but the task's own."""
    out = {}
    for name, model in (ctx.objects or {}).items():
        if name == ctx.object_name or not isinstance(model, Mapping):
            continue
        belief = (ctx.beliefs or {}).get(name)
        if model.get("size_m") is None or belief is None:
            continue
        out[name] = (model, belief)
    return out


def obstacles(ctx: Any) -> list[tuple[Mapping[str, Any], Any]]:
    """(model, belief) of every known object with a footprint but the task's own."""
    return list(named_obstacles(ctx).values())


def _leg_points(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Points (n, 2) along the straight leg ``a`` -> ``b``, ``SAMPLE_STEP_M`` apart or less."""
    n = max(2, math.ceil(float(np.linalg.norm(b - a)) / SAMPLE_STEP_M) + 1)
    return a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)


def _leg_clear(a: np.ndarray, b: np.ndarray, obs, limits: list[float]) -> bool:
    for p in _leg_points(a, b):
        for (model, belief), limit in zip(obs, limits):
            if footprint_distance(model, belief, p) < limit:
                return False
    return True


def _limits(a: np.ndarray, b: np.ndarray, obs) -> list[float]:
    """Per obstacle, the closest (m) the walk ``a`` -> ``b`` may come (see the rule)."""
    return [min(BODY_CLEARANCE_M, footprint_distance(m, bel, a),
                footprint_distance(m, bel, b)) - TOLERANCE_M for m, bel in obs]


def _corners(model: Mapping[str, Any], belief: Any) -> list[np.ndarray]:
    c, s = math.cos(belief.yaw), math.sin(belief.yaw)
    out_u = float(model["size_m"][0]) / 2.0 + BODY_CLEARANCE_M + VIA_MARGIN_M
    out_v = float(model["size_m"][1]) / 2.0 + BODY_CLEARANCE_M + VIA_MARGIN_M
    pts = []
    for su in (-1.0, 1.0):
        for sv in (-1.0, 1.0):
            u, v = su * out_u, sv * out_v
            pts.append(np.array([belief.x + c * u - s * v, belief.y + s * u + c * v]))
    return pts


def blocked_walk(start: tuple[float, float, float], target: tuple[float, float, float],
                 obs: list[tuple[Mapping[str, Any], Any]]) -> tuple[int, float] | None:
    """Whether the straight walk ``start`` -> ``target`` runs into a known object: the
    index in ``obs`` of the first object whose footprint the mid-feet point comes nearer
    than ``BLOCKED_M`` on the way, nearer than at both ends, and that nearest distance
    (m); None when no object is in the way. (A walk that starts or ends that close to an
    object, at a stand or a wall, is not blocked by it.)"""
    a = np.array(start[:2], dtype=float)
    b = np.array(target[:2], dtype=float)
    points = _leg_points(a, b)
    for i, (model, belief) in enumerate(obs):
        ends = min(footprint_distance(model, belief, a), footprint_distance(model, belief, b))
        nearest = min(footprint_distance(model, belief, p) for p in points)
        if nearest < BLOCKED_M and nearest < ends - TOLERANCE_M:
            return i, nearest
    return None


def walk_via(start: tuple[float, float, float], target: tuple[float, float, float],
             obs: list[tuple[Mapping[str, Any], Any]]) -> tuple[float, float, float] | None:
    """A via mid-feet pose (x, y, yaw; world) for the walk ``start`` -> ``target``, or None
    when the straight walk keeps the rule (or no single via does). The via keeps the
    start's heading: the robot does not turn next to the object it walks around."""
    a = np.array(start[:2], dtype=float)
    b = np.array(target[:2], dtype=float)
    if not obs:
        return None
    limits = _limits(a, b, obs)  # the via's legs keep the straight walk's limits
    if _leg_clear(a, b, obs, limits):
        return None
    best, best_len = None, math.inf
    for model, belief in obs:
        for v in _corners(model, belief):
            if not (_leg_clear(a, v, obs, limits) and _leg_clear(v, b, obs, limits)):
                continue
            length = float(np.linalg.norm(v - a) + np.linalg.norm(b - v))
            if length < best_len:
                best, best_len = v, length
    if best is None:
        return None
    return (float(best[0]), float(best[1]), float(start[2]))
