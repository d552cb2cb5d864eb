"""What the reach's walk avoids: every known object's footprint, every door's jambs and
leaf, the room's walls with their doorways (see :mod:`csgc.strategies.walk_path` for
the rule a walk keeps and how the path is found).

Frames and units: the controller's world (odometry) frame, z up, metres and radians.
Obstacles come from the task file's robot-visible models at the robot's beliefs; nothing
here reads the simulator.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

BODY_CLEARANCE_M = 0.45
"""Distance (m) kept between the mid-feet point and another object's footprint: the
hands hang about 0.3 m beside and ahead of it and sway with the steps (measured, paper
experiment: a straight walk at 0.26 m from the cart's corner swept the left hand into its
deck and knocked the 12 kg cart 18 cm and 36 deg)."""
WALL_CLEARANCE_M = 0.40
"""Distance (m) kept between the mid-feet point and a wall, a door's jamb or leaf: the
half-width plus 0.13 m for the sway. Smaller than ``BODY_CLEARANCE_M`` so that a 0.9 m
door's doorway (0.92 m between the jambs) leaves 6 cm each side."""
WALL_THICKNESS_M = 0.1
"""Thickness of the room's walls (m), centred on the room rectangle's edges."""
DOOR_GAP_M = 0.01
"""Gap between a door's leaf and its jambs (m)."""
DOOR_JAMB_M = 0.05
"""Width of a door's jamb (m) on each side of the leaf's gap."""
DOOR_FRAME_DEPTH_M = 0.12
"""Depth of a door's jambs across the wall (m)."""


@dataclass(frozen=True)
class Obstacle:
    """A rectangle on the floor the mid-feet point keeps ``clearance`` (m) from.

    Attributes:
        name: the object's name, or the wall's (``wall_south``, ``<door> frame``...).
        x, y: centre (m, world). yaw: orientation of the rectangle's u axis (rad).
        half_u, half_v: half extents along its axes (m). clearance: m.
    """

    name: str
    x: float
    y: float
    yaw: float
    half_u: float
    half_v: float
    clearance: float

    def distance(self, xy: Iterable[float]) -> float:
        """Horizontal distance (m) from world ``xy`` to the rectangle; 0 inside."""
        return float(_point_distances(np.asarray(list(xy), float)[None, :], _Arrays([self]))[0, 0])


# ----------------------------------------------------------------- obstacles from the ctx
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
    """Name -> (model, belief) of every known object with a footprint (``size_m``) but
    the task's own."""
    out = {}
    for name, model in (ctx.objects or {}).items():
        if name == ctx.object_name or not isinstance(model, Mapping):
            continue
        belief = (ctx.beliefs or {}).get(name)
        if model.get("size_m") is None or belief is None:
            continue
        out[name] = (model, belief)
    return out


def footprint_obstacle(name: str, model: Mapping[str, Any], belief: Any,
                       clearance: float = BODY_CLEARANCE_M) -> Obstacle:
    """The obstacle of an object with a ``size_m`` at its belief."""
    return Obstacle(name, float(belief.x), float(belief.y), float(belief.yaw),
                    float(model["size_m"][0]) / 2.0, float(model["size_m"][1]) / 2.0, clearance)


def _door_local(model: Mapping[str, Any]) -> tuple[float, float, float, float]:
    w = float(model.get("width_m", 0.8))
    t = float(model.get("thickness_m", 0.04))
    side = 1.0 if model.get("hinge_side", "left") == "left" else -1.0
    sign = side * (1.0 if model.get("opens", "push") == "push" else -1.0)
    return w, t, side, sign


def door_leaf(name: str, model: Mapping[str, Any], belief: Any) -> Obstacle:
    """The leaf of a door (model fields of ``csgc.spec.models.Door``) at the believed
    hinge angle: ``width_m`` long from the hinge at y = +-width/2 of the door frame
    (``hinge_side``), ``thickness_m`` thick, turned about the hinge towards ``opens``."""
    w, t, side, sign = _door_local(model)
    a = sign * float(belief.hinge_rad)
    # in the door frame: hinge at (0, side w/2), the leaf towards -side, turned by a
    hx, hy = 0.0, side * w / 2.0
    ux, uy = -math.sin(a) * (-side), math.cos(a) * (-side)  # hinge -> free edge, unit
    cx, cy = hx + ux * w / 2.0, hy + uy * w / 2.0
    c, s = math.cos(belief.yaw), math.sin(belief.yaw)
    yaw_leaf = belief.yaw + a  # the leaf's u axis: across it (its thickness)
    return Obstacle(name, belief.x + c * cx - s * cy, belief.y + s * cx + c * cy, yaw_leaf,
                    t / 2.0, w / 2.0 - DOOR_GAP_M, WALL_CLEARANCE_M)


def door_jambs(name: str, model: Mapping[str, Any], belief: Any) -> list[Obstacle]:
    """A door's two jambs (``DOOR_JAMB_M`` wide, ``DOOR_GAP_M`` beside the leaf)."""
    w, _, _, _ = _door_local(model)
    c, s = math.cos(belief.yaw), math.sin(belief.yaw)
    off = w / 2.0 + DOOR_GAP_M + DOOR_JAMB_M / 2.0
    return [Obstacle(f"{name} frame", belief.x - s * sy * off, belief.y + c * sy * off,
                     belief.yaw, DOOR_FRAME_DEPTH_M / 2.0, DOOR_JAMB_M / 2.0, WALL_CLEARANCE_M)
            for sy in (1.0, -1.0)]


def room_walls(room: Any, doors: Sequence[tuple[Mapping[str, Any], Any]] = ()) -> list[Obstacle]:
    """The room's walls (a ``csgc.spec.models.Room``: ``min_xy_m``, ``max_xy_m``,
    ``wall_height_m``) as obstacles, a doorway cut for every door (model, belief) whose
    centre lies on a wall's centre line and whose plane is parallel to it; [] without
    a room or with walls of no height."""
    if room is None or float(room.wall_height_m) <= 0.0:
        return []
    (x0, y0), (x1, y1) = room.min_xy_m, room.max_xy_m
    t = WALL_THICKNESS_M
    lines = [("wall_south", (x0, y0), (x1, y0)), ("wall_east", (x1, y0), (x1, y1)),
             ("wall_north", (x1, y1), (x0, y1)), ("wall_west", (x0, y1), (x0, y0))]
    out = []
    for name, a, b in lines:
        a, b = np.array(a, float), np.array(b, float)
        length = float(np.linalg.norm(b - a))
        axis = (b - a) / length
        cuts = []
        for model, bel in doors:
            rel = np.array([bel.x, bel.y]) - a
            off_line = abs(axis[0] * rel[1] - axis[1] * rel[0])
            plane = np.array([-math.sin(bel.yaw), math.cos(bel.yaw)])
            if off_line <= t / 2 + 1e-6 and abs(float(axis @ plane)) > math.cos(math.radians(5)):
                w = _door_local(model)[0] + 2.0 * (DOOR_GAP_M + DOOR_JAMB_M)
                s = float(rel @ axis)
                cuts.append((s - w / 2.0, s + w / 2.0))
        pieces, s = [], 0.0
        for c0, c1 in sorted(cuts):
            if max(c0, 0.0) > s:
                pieces.append((s, max(c0, 0.0)))
            s = max(s, min(c1, length))
        if s < length:
            pieces.append((s, length))
        yaw = math.atan2(axis[1], axis[0])
        for s0, s1 in pieces:
            s0 -= t / 2 if s0 <= 0.0 else 0.0
            s1 += t / 2 if s1 >= length else 0.0
            if s1 - s0 <= 1e-6:
                continue
            mid = a + axis * (s0 + s1) / 2.0
            out.append(Obstacle(name, float(mid[0]), float(mid[1]), yaw, (s1 - s0) / 2.0,
                                t / 2.0, WALL_CLEARANCE_M))
    return out


def world_obstacles(ctx: Any) -> list[Obstacle]:
    """Every obstacle the reach's walk avoids, from the context's beliefs, robot-visible
    models and ``room`` (see the module docstring): the walls, every door's jambs and
    leaf, every object's footprint (the task's own included)."""
    from csgc.strategies.kinds import behaviour_for

    out: list[Obstacle] = []
    doors = []
    for name, model in (ctx.objects or {}).items():
        belief = (ctx.beliefs or {}).get(name)
        if not isinstance(model, Mapping) or belief is None:
            continue
        kind = behaviour_for(model["kind"])
        if kind.cuts_doorway:
            doors.append((model, belief))
        out.extend(kind.walk_obstacles(name, model, belief))
    return walls_in_odometry(ctx, doors) + out


def walls_in_odometry(ctx: Any, doors: Sequence[tuple[Mapping[str, Any], Any]]) -> list[Obstacle]:
    """The room's walls (the task file's ``room:``, world frame) where the odometry frame
    has them now (``ctx.odometry_map``, :mod:`csgc.strategies.odometry_map`), the doorways
    cut where the doors (model, belief in the odometry frame) stand in the world."""
    omap = ctx.odometry_map
    room = ctx.room
    if omap is None:
        return room_walls(room, doors)
    doors_world = [(m, replace(b, **dict(zip(("x", "y", "yaw"), omap.to_world(b.x, b.y, b.yaw)))))
                   for m, b in doors]
    out = []
    for w in room_walls(room, doors_world):
        x, y, yaw = omap.to_odometry(w.x, w.y, w.yaw)
        out.append(replace(w, x=x, y=y, yaw=yaw))
    return out


class _Arrays:
    """The obstacles as arrays (M,) for the vectorised distances."""

    def __init__(self, obs: Sequence[Obstacle]) -> None:
        self.cx = np.array([o.x for o in obs], float)
        self.cy = np.array([o.y for o in obs], float)
        self.c = np.cos([o.yaw for o in obs])
        self.s = np.sin([o.yaw for o in obs])
        self.hu = np.array([o.half_u for o in obs], float)
        self.hv = np.array([o.half_v for o in obs], float)
        self.clearance = np.array([o.clearance for o in obs], float)

    def local(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Points (N, 2) in every rectangle's frame: u, v of shape (N, M)."""
        dx = xy[:, 0:1] - self.cx[None, :]
        dy = xy[:, 1:2] - self.cy[None, :]
        return self.c * dx + self.s * dy, -self.s * dx + self.c * dy


def _point_distances(xy: np.ndarray, A: _Arrays) -> np.ndarray:
    """Distances (N, M) from points (N, 2) to the rectangles."""
    u, v = A.local(xy)
    return np.hypot(np.maximum(np.abs(u) - A.hu, 0.0), np.maximum(np.abs(v) - A.hv, 0.0))
