"""The room: a floor plane and four walls, with doorways cut where objects ask for them.

All static: the floor and the wall boxes belong to the world body. Walls are axis
aligned boxes ``thickness_m`` thick whose centre lines run along the room's rectangle
``[x_min, x_max] x [y_min, y_max]`` (m, world frame). A :class:`WallOpening` that lies on
a wall's centre line (within half the wall thickness, parallel within 5 deg) removes the
opening's span from that wall up to the opening's height; the wall above it remains
as a lintel. Openings that fit no wall leave the walls whole (the door then stands in
its own frame).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from csgc.sim.objects.base import WallOpening, add_box

#: Floor friction (sliding, torsional, rolling), as MuJoCo's defaults.
FLOOR_FRICTION = (1.0, 0.005, 0.0001)


@dataclass(frozen=True)
class Room:
    """A rectangular room (m, world frame)."""

    x_min: float = -1.0
    x_max: float = 7.0
    y_min: float = -3.0
    y_max: float = 3.0
    wall_height_m: float = 2.5
    thickness_m: float = 0.1

    def walls(self) -> list[tuple[str, np.ndarray, np.ndarray]]:
        """The four wall centre lines as ``(name, start_xy, end_xy)``."""
        a, b, c, d = self.x_min, self.x_max, self.y_min, self.y_max
        return [
            ("wall_south", np.array([a, c]), np.array([b, c])),
            ("wall_east", np.array([b, c]), np.array([b, d])),
            ("wall_north", np.array([b, d]), np.array([a, d])),
            ("wall_west", np.array([a, d]), np.array([a, c])),
        ]

    @staticmethod
    def from_spec(room) -> Room:
        """From a ``csgc.spec.models.Room`` (corners ``min_xy_m``, ``max_xy_m``)."""
        (x0, y0), (x1, y1) = room.min_xy_m, room.max_xy_m
        return Room(x_min=x0, x_max=x1, y_min=y0, y_max=y1, wall_height_m=room.wall_height_m)


def build_room(spec: mujoco.MjSpec, room: Room | None,
               openings: Sequence[WallOpening] = ()) -> list[str]:
    """Add the floor and the walls (with doorways) to ``spec``; return the geom names.

    ``room=None`` (or a wall height of 0) gives an open, unbounded floor without walls.
    """
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE,
                            size=[0.0, 0.0, 0.05], friction=list(FLOOR_FRICTION),
                            rgba=[0.82, 0.82, 0.78, 1.0])
    spec.worldbody.add_light(name="ceiling_light", pos=[0.0, 0.0, 4.0], dir=[0.0, 0.0, -1.0])
    names = ["floor"]
    if room is None or room.wall_height_m <= 0.0:
        return names
    h, t = room.wall_height_m, room.thickness_m
    for wall, start, end in room.walls():
        length = float(np.linalg.norm(end - start))
        axis = (end - start) / length
        # Spans along the wall (s in [0, length]) removed up to a height by openings.
        cuts = []
        for op in openings:
            rel = np.asarray(op.center_xy) - start
            off_line = abs(axis[0] * rel[1] - axis[1] * rel[0])
            parallel = abs(float(np.dot(axis, op.axis_xy))) > np.cos(np.radians(5))
            if off_line <= t / 2 + 1e-6 and parallel:
                s = float(np.dot(rel, axis))
                cuts.append((s - op.width / 2, s + op.width / 2, min(op.height, h)))
        pieces = _split(length, cuts, h)
        for k, (s0, s1, z0, z1) in enumerate(pieces):
            # Full-height pieces at the wall's ends reach over the corner to close it.
            s0 -= t / 2 if s0 <= 0.0 else 0.0
            s1 += t / 2 if s1 >= length else 0.0
            mid = start + axis * (s0 + s1) / 2
            half = ((s1 - s0) / 2, t / 2, (z1 - z0) / 2)
            yaw = float(np.arctan2(axis[1], axis[0]))
            g = add_box(spec.worldbody, f"{wall}_{k}", half, (mid[0], mid[1], (z0 + z1) / 2),
                        rgba=(0.9, 0.88, 0.8, 1.0),
                        quat=[float(np.cos(yaw / 2)), 0.0, 0.0, float(np.sin(yaw / 2))])
            names.append(g.name)
    return names


def _split(length: float, cuts: list[tuple[float, float, float]], height: float):
    """Wall pieces ``(s0, s1, z0, z1)`` left after removing ``cuts`` (s0, s1, up to z)."""
    pieces, s = [], 0.0
    for c0, c1, z in sorted(cuts):
        c0, c1 = max(c0, 0.0), min(c1, length)
        if c0 > s:
            pieces.append((s, c0, 0.0, height))
        if z < height:
            pieces.append((c0, c1, z, height))
        s = max(s, c1)
    if s < length:
        pieces.append((s, length, 0.0, height))
    return [p for p in pieces if p[1] - p[0] > 1e-6 and p[3] - p[2] > 1e-6]
