"""Where things stand at the start: objects that overlap each other, the robot or a wall.

:func:`check_placement` looks at a validated task file's objects as solids seen from above
and reports, located at each object's ``pose`` (file:line:col):

* two objects whose solids overlap (footprints and heights both) by more than
  :data:`OVERLAP_EPS_M`; an object *resting on* another is no overlap: its pose z lies
  within :data:`REST_TOL_M` of the supporter's top (a cart's ``deck_height_m``, a shelf's
  or basket's height) and its frame origin lies over the supporter's top face;
* an object above the floor that rests on nothing (it would fall, or hang in the air),
  and one below the floor;
* an object overlapping the robot's start pose: the robot stands at the world origin
  facing +x, inside the box of :class:`StartFootprint` (for hrp2box from
  ``robots/hrp2box/robot.yaml`` ``start_footprint``, measured from the URDF in its
  standing posture: feet, open hands and arms);
* an object crossing a room wall: the walls of ``room:`` are :data:`WALL_THICKNESS_M`
  thick slabs centred on the room's rectangle, to ``wall_height_m``, as the simulator
  builds them (``csgc/sim/objects/room.py``). A door standing in a wall (its pose on the
  wall's centre line within half the thickness, its leaf parallel to it within 5 deg)
  cuts its doorway out of the wall, so it does not cross it; the lintel above stays.
  The robot's start pose crossing a wall is reported at ``room``.

Units: metres and degrees, world frame z up, floor at z = 0. Each object kind's solid
(:func:`object_solid`) is a few boxes in its object frame that contain the parts the
simulator builds for it (body, handle bars, knobs, door frame), with the sizes of
``csgc/sim/objects/<kind>.py``; a test builds every kind in MuJoCo and compares.
Touching (overlap up to :data:`OVERLAP_EPS_M`) is allowed. Imports nothing of csgc
outside the spec layer.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from csgc import object_kinds
from csgc.spec.diagnostics import Diagnostic, YamlPath, format_yaml_path
from csgc.spec.yaml_source import Location, SourceMap

OVERLAP_EPS_M = 0.002
"""Overlaps up to this depth (m) count as touching, not overlapping."""
REST_TOL_M = 0.01
"""An object rests on a supporter when its pose z is within this (m) of the top."""
WALL_THICKNESS_M = 0.1
"""Thickness of the room's walls (m), as ``csgc.sim.objects.room.Room.thickness_m``."""
DOOR_IN_WALL_DEG = 5.0
"""A door stands in a wall when its leaf is parallel to it within this (deg)."""

# Sizes of the parts the simulator adds to the task file's boxes (m); a test checks
# them against csgc/sim/objects/*.py.
HANDLE_RADIUS_M = 0.016
"""Radius of every handle bar, grip and knob (their diameter is 0.032 m)."""
CART_HANDLE_BEHIND_M = 0.05
"""The cart's handle bar axis lies this far behind the body's -x face."""
CART_HANDLE_BRACKET_M = 0.03
"""The cart's handle brackets reach this far below the deck..."""
CART_HANDLE_BRACKET_IN_M = 0.015
"""... and this far in from the body's -x face, under the deck's edge."""
BASKET_HANDLE_HALF_M = 0.09
"""Half length of a basket handle bar along the basket's x."""
SHELF_GRIP_STANDOFF_M = 0.06
SHELF_GRIP_INSET_M = 0.06
SHELF_GRIP_HALF_M = 0.1
DOOR_JAMB_M = 0.05
DOOR_GAP_M = 0.01
DOOR_FRAME_HALF_DEPTH_M = 0.06
"""Half depth (x) of a door's jambs and lintel."""
DOOR_KNOB_STANDOFF_M = 0.06
DOOR_KNOB_HALF_M = 0.06


@dataclass(frozen=True)
class Rect:
    """An oriented rectangle seen from above: centre (m), half sizes (m), yaw (rad)."""

    cx: float
    cy: float
    hx: float
    hy: float
    yaw: float = 0.0

    def axes(self) -> tuple[tuple[float, float], tuple[float, float]]:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (c, s), (-s, c)

    def radius_along(self, axis: tuple[float, float]) -> float:
        """Half the extent of the rectangle projected on the unit ``axis``."""
        (ux, uy), (vx, vy) = self.axes()
        return (self.hx * abs(ux * axis[0] + uy * axis[1])
                + self.hy * abs(vx * axis[0] + vy * axis[1]))


def overlap_depth(a: Rect, b: Rect) -> float:
    """How deep two rectangles overlap (m): the shortest move that separates them
    (separating axis theorem over the four edge normals); <= 0 when they are apart."""
    dx, dy = b.cx - a.cx, b.cy - a.cy
    depth = math.inf
    for axis in a.axes() + b.axes():
        gap = abs(dx * axis[0] + dy * axis[1])
        depth = min(depth, a.radius_along(axis) + b.radius_along(axis) - gap)
    return depth


@dataclass(frozen=True)
class Part:
    """A box of a solid: its footprint and its height range ``[z0, z1]`` (m)."""

    rect: Rect
    z0: float
    z1: float
    label: str


@dataclass(frozen=True)
class Solid:
    """An object (or the robot, or a wall) as boxes, with the top others may rest on."""

    name: str
    parts: tuple[Part, ...]
    top: Rect | None = None
    top_z: float | None = None


@dataclass(frozen=True)
class StartFootprint:
    """The robot standing at its start pose (the world origin, facing +x), from above.

    ``x_m``/``y_m`` are the (min, max) extents in the world frame (m), ``height_m`` the
    top of the robot (m), ``source`` where the numbers come from (shown in hints).
    """

    x_m: tuple[float, float]
    y_m: tuple[float, float]
    height_m: float
    source: str = "the robot's description"

    def solid(self) -> Solid:
        (x0, x1), (y0, y1) = self.x_m, self.y_m
        rect = Rect((x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2)
        return Solid("the robot", (Part(rect, 0.0, self.height_m, "robot"),))


def _in_frame(pose_xy: tuple[float, float], yaw: float, x0: float, x1: float,
              y0: float, y1: float) -> Rect:
    """The rectangle ``[x0, x1] x [y0, y1]`` of an object frame at ``pose_xy``, ``yaw``."""
    c, s = math.cos(yaw), math.sin(yaw)
    mx, my = (x0 + x1) / 2, (y0 + y1) / 2
    return Rect(pose_xy[0] + c * mx - s * my, pose_xy[1] + s * mx + c * my,
                (x1 - x0) / 2, (y1 - y0) / 2, yaw)


def object_solid(name: str, obj) -> Solid | None:
    """The solid of a validated object: its kind's ``solid`` function
    (:mod:`csgc.object_kinds`), None for a kind without one (not checked)."""
    fn = object_kinds.get(obj.kind).solid_function()
    return None if fn is None else fn(name, obj)


def _in_wall(obj) -> bool:
    """Whether the object stands in a room wall (a door: its kind's ``stands_in_wall``)."""
    return object_kinds.get(obj.kind).stands_in_wall


def _frame(obj) -> tuple[float, tuple[float, float], float]:
    x, y, z = obj.pose.xyz
    return z, (x, y), math.radians(obj.pose.yaw_deg)


def cart_solid(name: str, obj) -> Solid:
    """A cart: the body ``size_m`` x/y from the floor to the deck; the handle bar and its
    posts behind the -x face up to ``handle_height_m``; its top is the deck."""
    z, xy, yaw = _frame(obj)
    r = HANDLE_RADIUS_M
    ln, wd = obj.size_m[0] / 2, obj.size_m[1] / 2
    deck = obj.deck_height_m
    body = _in_frame(xy, yaw, -ln, ln, -wd, wd)
    hw = max(obj.handle_width_m / 2, r)
    bar = -ln - CART_HANDLE_BEHIND_M
    handle = _in_frame(xy, yaw, bar - r, -ln + CART_HANDLE_BRACKET_IN_M, -hw, hw)
    hz0 = min(deck - CART_HANDLE_BRACKET_M, obj.handle_height_m - r)
    parts = (Part(body, z, z + deck, "body"),
             Part(handle, z + hz0, z + max(deck, obj.handle_height_m + r), "handle"))
    return Solid(name, parts, body, z + deck)


def basket_solid(name: str, obj) -> Solid:
    """A basket: the body ``size_m`` from its pose z; the two handle bars on +-y at
    ``handles.height_m``; its top is its rim."""
    z, xy, yaw = _frame(obj)
    r = HANDLE_RADIUS_M
    ln, wd, h = obj.size_m[0] / 2, obj.size_m[1] / 2, obj.size_m[2]
    body = _in_frame(xy, yaw, -ln, ln, -wd, wd)
    spread = obj.handles.spacing_m / 2 + r
    hl = BASKET_HANDLE_HALF_M
    handles = _in_frame(xy, yaw, -hl, hl, -spread, spread)
    hz = obj.handles.height_m
    parts = (Part(body, z, z + h, "body"), Part(handles, z + hz - r, z + hz + r, "handles"))
    return Solid(name, parts, body, z + h)


def shelf_solid(name: str, obj) -> Solid:
    """A shelf: the body ``size_m``; the two grip bars in front of its -x face; its top."""
    z, xy, yaw = _frame(obj)
    r = HANDLE_RADIUS_M
    dp, wd, h = obj.size_m[0] / 2, obj.size_m[1] / 2, obj.size_m[2]
    body = _in_frame(xy, yaw, -dp, dp, -wd, wd)
    gy = wd - SHELF_GRIP_INSET_M + r
    grips = _in_frame(xy, yaw, -dp - SHELF_GRIP_STANDOFF_M - r, -dp, -gy, gy)
    gz = obj.grasp_height_m
    parts = (Part(body, z, z + h, "body"),
             Part(grips, z + gz - SHELF_GRIP_HALF_M, z + gz + SHELF_GRIP_HALF_M, "grips"))
    return Solid(name, parts, body, z + h)


BOX_BAR_STANDOFF_M = 0.05
"""A box's bar axis lies this far in front of its -x face (``csgc.sim.objects.box``)."""
BOX_BAR_HALF_M = 0.21
"""Half the length of a box's bar along y (m)."""


def box_solid(name: str, obj) -> Solid:
    """A box: the body ``size_m``; the bar in front of its -x face at ``bar_height_m``;
    its top."""
    z, xy, yaw = _frame(obj)
    r = HANDLE_RADIUS_M
    dp, wd, h = obj.size_m[0] / 2, obj.size_m[1] / 2, obj.size_m[2]
    body = _in_frame(xy, yaw, -dp, dp, -wd, wd)
    bar = _in_frame(xy, yaw, -dp - BOX_BAR_STANDOFF_M - r, -dp, -BOX_BAR_HALF_M, BOX_BAR_HALF_M)
    bz = obj.bar_height_m
    parts = (Part(body, z, z + h, "body"), Part(bar, z + bz - r, z + bz + r, "bar"))
    return Solid(name, parts, body, z + h)


def door_solid(name: str, obj) -> Solid:
    """A door: the frame (jambs and lintel) ``width_m`` + 2 x (gap + jamb) wide, the knobs
    on both faces; nothing rests on a door."""
    z, xy, yaw = _frame(obj)
    r = HANDLE_RADIUS_M
    half_w = obj.width_m / 2 + DOOR_GAP_M + DOOR_JAMB_M
    top = obj.height_m + DOOR_GAP_M + DOOR_JAMB_M
    d = DOOR_FRAME_HALF_DEPTH_M
    frame = _in_frame(xy, yaw, -d, d, -half_w, half_w)
    # the knobs: centred knob_offset_m from the free edge, on both faces
    free_sign = -1.0 if obj.hinge_side == "left" else 1.0
    ky = free_sign * (obj.width_m / 2 - obj.knob_offset_m)
    kx = obj.thickness_m / 2 + DOOR_KNOB_STANDOFF_M + r
    knobs = _in_frame(xy, yaw, -kx, kx, ky - DOOR_KNOB_HALF_M - r, ky + DOOR_KNOB_HALF_M + r)
    kz = obj.knob_height_m
    return Solid(name, (Part(frame, z, z + top, "frame"),
                        Part(knobs, z + kz - r, z + kz + r, "knobs")))


@dataclass(frozen=True)
class Overlap:
    """How two solids overlap (m): ``sideways`` the shortest horizontal move that
    separates their worst pair of parts, ``vertical`` how far those parts' heights
    overlap; ``depth`` the smaller (<= 0 when the solids are apart)."""

    sideways: float
    vertical: float

    @property
    def depth(self) -> float:
        return min(self.sideways, self.vertical)

    def describe(self) -> str:
        text = f"{self.depth * 100:.1f} cm"
        if self.vertical < self.sideways:
            text += f" in height ({self.sideways * 100:.1f} cm sideways)"
        return text

    def move_hint(self) -> str:
        text = f"{self.sideways + 0.01:.2f} m sideways"
        if self.vertical < self.sideways:
            text += f" or {self.vertical + 0.01:.2f} m up or down"
        return text


_APART = Overlap(-math.inf, -math.inf)


def solids_overlap(a: Solid, b: Solid) -> Overlap:
    """The worst overlap of any part of ``a`` with any part of ``b`` (:class:`Overlap`)."""
    worst = _APART
    for pa in a.parts:
        for pb in b.parts:
            vertical = min(pa.z1, pb.z1) - max(pa.z0, pb.z0)
            if vertical <= OVERLAP_EPS_M:
                continue
            found = Overlap(overlap_depth(pa.rect, pb.rect), vertical)
            if found.depth > worst.depth:
                worst = found
    return worst


def _inside(rect: Rect, x: float, y: float) -> bool:
    (ux, uy), (vx, vy) = rect.axes()
    dx, dy = x - rect.cx, y - rect.cy
    return (abs(dx * ux + dy * uy) <= rect.hx + 1e-9
            and abs(dx * vx + dy * vy) <= rect.hy + 1e-9)


def rests_on(obj, supporter: Solid) -> bool:
    """Whether ``obj`` (a validated object) rests on ``supporter``'s top: its pose z is
    within :data:`REST_TOL_M` of the top and its frame origin lies over the top face."""
    if supporter.top is None or supporter.top_z is None:
        return False
    x, y, z = obj.pose.xyz
    return abs(z - supporter.top_z) <= REST_TOL_M and _inside(supporter.top, x, y)


# --------------------------------------------------------------------------- walls
@dataclass(frozen=True)
class _Wall:
    name: str  # "west", "east", "south", "north"
    along_x: bool  # the wall runs along x (south, north) or along y (west, east)
    line: float  # its centre line: y for south/north, x for west/east
    lo: float  # its span along the line, corners included
    hi: float

    def describe(self) -> str:
        return f"the {self.name} wall ({'y' if self.along_x else 'x'} = {self.line:g} m)"


def _walls(room) -> list[_Wall]:
    (x0, y0), (x1, y1) = room.min_xy_m, room.max_xy_m
    t = WALL_THICKNESS_M / 2
    return [_Wall("south", True, y0, x0 - t, x1 + t), _Wall("north", True, y1, x0 - t, x1 + t),
            _Wall("west", False, x0, y0 - t, y1 + t), _Wall("east", False, x1, y0 - t, y1 + t)]


def _door_opening(obj, wall: _Wall) -> tuple[float, float, float] | None:
    """The doorway ``(s0, s1, height)`` a door cuts out of ``wall`` (spans along the wall,
    m), or None when the door does not stand in it (as ``build_room`` decides)."""
    x, y, _ = obj.pose.xyz
    yaw = math.radians(obj.pose.yaw_deg)
    leaf = (-math.sin(yaw), math.cos(yaw))  # the leaf's direction (object y)
    along = (1.0, 0.0) if wall.along_x else (0.0, 1.0)
    off_line = abs((y if wall.along_x else x) - wall.line)
    parallel = abs(leaf[0] * along[0] + leaf[1] * along[1]) > math.cos(
        math.radians(DOOR_IN_WALL_DEG))
    if off_line > WALL_THICKNESS_M / 2 + 1e-6 or not parallel:
        return None
    s = x if wall.along_x else y
    half = obj.width_m / 2 + DOOR_GAP_M + DOOR_JAMB_M
    return s - half, s + half, obj.height_m + DOOR_GAP_M + DOOR_JAMB_M


def _wall_solids(room, doors: Sequence) -> list[tuple[_Wall, Solid]]:
    """Each wall as a solid of pieces: whole spans, and lintels over doorways."""
    height = room.wall_height_m
    t = WALL_THICKNESS_M / 2
    out = []
    for wall in _walls(room):
        cuts = sorted(op for op in (_door_opening(d, wall) for d in doors) if op is not None)
        spans, s = [], wall.lo
        for c0, c1, h in cuts:
            if c0 > s:
                spans.append((s, c0, 0.0))
            if h < height:
                spans.append((c0, c1, h))
            s = max(s, c1)
        if s < wall.hi:
            spans.append((s, wall.hi, 0.0))
        parts = []
        for s0, s1, z0 in spans:
            if s1 - s0 <= 1e-9:
                continue
            mid, half = (s0 + s1) / 2, (s1 - s0) / 2
            rect = Rect(mid, wall.line, half, t) if wall.along_x else \
                Rect(wall.line, mid, t, half)
            parts.append(Part(rect, z0, height, "lintel" if z0 > 0 else "wall"))
        out.append((wall, Solid(wall.describe(), tuple(parts))))
    return out


# --------------------------------------------------------------------------- the check
def _pose_location(source_map: SourceMap, name: str) -> tuple[YamlPath, Location]:
    """Where an object's pose was written; its ``xyz`` when only that came from ``--set``."""
    path: YamlPath = ("objects", name, "pose")
    loc = source_map.locate(path)
    xyz = source_map.locate(path + ("xyz",))
    if xyz.file != loc.file:
        return path + ("xyz",), xyz
    return path, loc


def _cm(depth: float) -> str:
    return f"{depth * 100:.1f} cm"


def check_placement(model, source_map: SourceMap,
                    robot: StartFootprint | None = None) -> list[Diagnostic]:
    """Overlaps at the start of a validated :class:`~csgc.spec.models.TaskFile` (see the
    module docstring); ``robot=None`` skips the robot's start pose. All errors."""
    out: list[Diagnostic] = []
    objs = model.objects
    solids = {n: object_solid(n, objs[n]) for n in objs}
    names = [n for n in objs if solids[n] is not None]  # a kind without a solid: unchecked
    where = {n: _pose_location(source_map, n) for n in names}

    def add(name: str, message: str, hint: str) -> None:
        path, loc = where[name]
        out.append(Diagnostic("error", loc.file, loc.line, loc.col, format_yaml_path(path),
                              message, hint))

    supporters: dict[str, str] = {}
    for n in names:
        z = objs[n].pose.xyz[2]
        on = [m for m in names if m != n and rests_on(objs[n], solids[m])]
        if on:
            supporters[n] = on[0]
        elif z < -OVERLAP_EPS_M:
            add(n, f"'{n}' starts below the floor (pose z = {z:g} m)",
                "objects stand on the floor: pose z = 0")
        elif z > REST_TOL_M:
            below = [m for m in names if m != n and solids[m].top is not None
                     and _inside(solids[m].top, *objs[n].pose.xyz[:2])]
            tops = ", ".join(f"'{m}' at {solids[m].top_z:g} m" for m in below)
            add(n, f"'{n}' starts {z:g} m above the floor resting on nothing (it would "
                "fall or hang in the air)",
                f"put pose z at the top of what it stands on ({tops})" if below else
                "pose z = 0 stands it on the floor; to stand it on a cart, put its pose "
                "over the deck with z = the cart's deck_height_m")

    for j, second in enumerate(names):
        for first in names[:j]:
            if supporters.get(first) == second or supporters.get(second) == first:
                continue
            lap = solids_overlap(solids[first], solids[second])
            if lap.depth <= OVERLAP_EPS_M:
                continue
            # reported at the one placed higher (it was meant to stand on the other),
            # else at the later one in the file
            a, b = first, second
            if objs[first].pose.xyz[2] > objs[second].pose.xyz[2] + REST_TOL_M:
                a, b = second, first
            a_path, a_loc = where[a]
            hint = (f"move '{b}' at least {lap.move_hint()} away from '{a}' "
                    f"({format_yaml_path(a_path)} at {a_loc.file}:{a_loc.line})")
            sup = solids[a]
            if sup.top is not None and _inside(sup.top, *objs[b].pose.xyz[:2]):
                hint += f", or rest it on '{a}': pose z = {sup.top_z:g} m"
            add(b, f"'{b}' overlaps '{a}' by {lap.describe()}", hint)

    if robot is not None:
        body = robot.solid()
        (x0, x1), (y0, y1) = robot.x_m, robot.y_m
        for n in names:
            lap = solids_overlap(body, solids[n])
            if lap.depth > OVERLAP_EPS_M:
                add(n, f"'{n}' overlaps the robot's start pose by {lap.describe()} (the robot "
                    f"stands at the origin facing +x in x [{x0:g}, {x1:g}] m, "
                    f"y [{y0:g}, {y1:g}] m: {robot.source})",
                    f"move '{n}' at least {lap.move_hint()} away from the robot; "
                    f"objects it handles stand in front of it (beyond x = {x1:g} m)")

    room = model.room
    if room is not None and room.wall_height_m > 0:
        doors = [objs[n] for n in names if _in_wall(objs[n])]
        (rx0, ry0), (rx1, ry1) = room.min_xy_m, room.max_xy_m
        t = WALL_THICKNESS_M / 2
        inside = (f"inside the walls' inner faces: x in [{rx0 + t:g}, {rx1 - t:g}] m, "
                  f"y in [{ry0 + t:g}, {ry1 - t:g}] m")
        for wall, solid in _wall_solids(room, doors):
            for n in names:
                if _in_wall(objs[n]) and _door_opening(objs[n], wall) is not None:
                    continue  # a door standing in this wall: its doorway is cut out
                lap = solids_overlap(solid, solids[n])
                if lap.depth <= OVERLAP_EPS_M:
                    continue
                if _in_wall(objs[n]):
                    hint = (f"a door stands in a wall with its pose on the wall's centre line "
                            f"({'y' if wall.along_x else 'x'} = {wall.line:g} m) and its leaf "
                            f"along it (yaw_deg {'90 or -90' if wall.along_x else '0 or 180'})"
                            f"; or keep it {inside}")
                else:
                    hint = f"keep the object {inside} (move it {lap.sideways + 0.01:.2f} m)"
                add(n, f"'{n}' crosses {solid.name} by {_cm(lap.sideways)}", hint)
            if robot is not None:
                lap = solids_overlap(solid, robot.solid())
                if lap.depth > OVERLAP_EPS_M:
                    path: YamlPath = ("room", "max_xy_m" if wall.name in ("east", "north")
                                      else "min_xy_m")
                    loc = source_map.locate(path)
                    out.append(Diagnostic(
                        "error", loc.file, loc.line, loc.col, format_yaml_path(path),
                        f"the robot's start pose crosses {solid.name} by {_cm(lap.sideways)} (the "
                        f"robot stands at the origin in x [{robot.x_m[0]:g}, "
                        f"{robot.x_m[1]:g}] m, y [{robot.y_m[0]:g}, {robot.y_m[1]:g}] m)",
                        "the room must hold the origin with the robot's footprint clear of "
                        "the walls' inner faces"))
    return out
