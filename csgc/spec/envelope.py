"""The envelope check: values of a task file outside what the robot and the object kinds
were shown to manage, reported before the robot moves.

Two sources of ranges, both read here and by ``docs/envelope.md``:

* the robot's, from ``robots/<name>/robot.yaml`` ``envelope`` (measured by
  ``bench/envelope.py`` and ``bench/walk_grid.py``; the compiler passes them in as a
  :class:`RobotEnvelope`): each has a ``supported`` range (measured to work) and a
  ``limit`` (beyond it the robot cannot). A value outside ``limit`` is an error, a value
  between the two a warning (the robot may still manage);
* each object kind's, from its model's ``envelope`` (``csgc.spec.models``,
  :class:`~csgc.spec.models.KindRange`): geometry, mass and resistance values that runs
  have shown to work. Outside one is a warning.

What is checked, for the objects a task manipulates (scenery is not checked), with the
grasp geometry of ``csgc.strategies.object_frames`` (the cart's grips sit
:data:`CART_GRIP_INSET_M` in from the handle's ends, the shelf's bars
:data:`SHELF_BAR_INSET_M` in from its sides):

* a door: the knob's height (pose z + ``knob_height_m``) against ``one_hand_height_m``
  for single-arm tasks; the force on the knob that holds the hinge's friction and
  closer at the objective's angle, ``(hinge_friction_nm + hinge_stiffness_nm_per_rad x
  angle) / (width_m - knob_offset_m)``, against ``push_force_per_hand_n``;
* a cart: the handle's height against ``two_hand_height_m`` (dual-arm) or
  ``one_hand_height_m`` (single-arm), the grips' spread ``handle_width_m - 0.2``
  against ``front_grip_spread_m`` (dual-arm), its ``resistance_force_n`` per hand
  against ``push_force_per_hand_n`` (tasks that push it);
* a shelf: ``grasp_height_m`` against ``two_hand_height_m``, the bars' spread
  ``size_m[1] - 0.12`` against ``front_grip_spread_m``;
* a basket: its handles' height (pose z + ``handles.height_m``) against
  ``side_grip_height_m``, also where a ``place_on`` objective puts it (the support's
  top + ``offset_xyz`` z + ``handles.height_m``), ``handles.spacing_m`` against
  ``side_grip_spread_m``, ``sim.mass_kg`` against ``payload_kg``;
* every kind's own ranges;
* an ``obstacle`` fault in a task that pushes: its footprint (``size_m[0]``,
  ``size_m[1]``) against :data:`OBSTACLE_SIZE_M`, the largest obstacle the push's detour
  plans for (a bigger one is met again and re-planned around, or not passed).

Each finding is located at the value (file:line:col), or at the object when the value is
a default the file does not write. Units: metres, kilograms, newtons, degrees. Imports
nothing of csgc outside the spec layer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from csgc.spec.diagnostics import Diagnostic, YamlPath, format_yaml_path
from csgc.spec.yaml_source import SourceMap

GRAVITY_MPS2 = 9.81
CART_GRIP_INSET_M = 0.2
"""The cart's grips are this much shorter than its handle (``object_frames.GRIP_INSET_M``)."""
SHELF_BAR_INSET_M = 0.06
"""The shelf's bars stand this far in from each side (``object_frames.SHELF_BAR_INSET_M``)."""
OBSTACLE_SIZE_M = 0.35
"""The largest obstacle a push's detour plans for, across (m)
(``csgc.strategies.detour.ASSUMED_OBSTACLE_SIZE_M``)."""


@dataclass(frozen=True)
class Range:
    """A robot range (its unit in its name): ``supported`` and ``limit``, (low, high)."""

    supported: tuple[float, float]
    limit: tuple[float, float]


@dataclass(frozen=True)
class RobotEnvelope:
    """The robot's ranges by name (robot.yaml ``envelope``) and where they come from."""

    ranges: dict[str, Range]
    source: str = "the robot's description"


_UNITS = {"m": "m", "kg": "kg", "n": "N", "nm": "N m", "deg": "deg"}
"""The unit a range's name ends with (``_m``, ``_kg``, ``_n``, ...), as printed."""


def _fmt(v: float) -> str:
    return f"{v:.4g}"


def _span(low: float, high: float) -> str:
    """``"0.85-0.95"``, or one number when the range is a single value."""
    return _fmt(low) if low == high else f"{_fmt(low)}-{_fmt(high)}"


class _Checker:
    def __init__(self, model, source_map: SourceMap, robot: RobotEnvelope | None):
        self.model, self.source_map, self.robot = model, source_map, robot
        self.out: list[Diagnostic] = []

    def _add(self, level: str, path: YamlPath, message: str, hint: str) -> None:
        loc = self.source_map.locate(path)
        self.out.append(Diagnostic(level, loc.file, loc.line, loc.col,  # type: ignore[arg-type]
                                   format_yaml_path(path), message, hint))

    def robot_range(self, key: str, value: float, path: YamlPath, what: str) -> None:
        """Check ``value`` (what: a description of it) against the robot's range ``key``."""
        if self.robot is None or key not in self.robot.ranges:
            return
        r = self.robot.ranges[key]
        (s0, s1), (l0, l1) = r.supported, r.limit
        if s0 - 1e-9 <= value <= s1 + 1e-9:
            return
        unit = _UNITS.get(key.rsplit("_", 1)[-1], "")
        where = f"{key} in {self.robot.source}"
        if value < l0 - 1e-9 or value > l1 + 1e-9:
            self._add("error", path,
                      f"{what} is {_fmt(value)} {unit}, beyond what the robot can do "
                      f"({_span(l0, l1)} {unit}; it was shown to manage "
                      f"{_span(s0, s1)} {unit})",
                      f"bring it within {_span(s0, s1)} {unit} ({where}, "
                      "docs/envelope.md)")
        else:
            self._add("warning", path,
                      f"{what} is {_fmt(value)} {unit}, outside the supported "
                      f"{_span(s0, s1)} {unit}; the robot may still manage (its "
                      f"limit is {_span(l0, l1)} {unit})",
                      f"{_span(s0, s1)} {unit} was measured to work ({where}, "
                      "docs/envelope.md)")

    def kind_ranges(self, name: str, obj) -> None:
        for kr in getattr(type(obj), "envelope", ()):
            value = obj
            for element in kr.path:
                value = value[element] if isinstance(element, int) else getattr(value, element)
            if kr.low - 1e-9 <= float(value) <= kr.high + 1e-9:
                continue
            span = _span(kr.low, kr.high)
            path = ("objects", name, *kr.path)
            self._add("warning", path,
                      f"'{name}': {format_yaml_path(kr.path)} = {_fmt(float(value))} is "
                      f"outside what {obj.kind} runs have shown to work ({span}); the robot "
                      "may still manage",
                      f"shown by {kr.evidence}; docs/envelope.md lists the ranges")


def _arms(model, name: str) -> set[str]:
    return {p.arms for t in model.tasks if t.object == name for p in t.primitives}


def _pushes(model, name: str) -> bool:
    return any(p.type == "push-pull" for t in model.tasks if t.object == name
               for p in t.primitives)


def _support_top(obj) -> float | None:
    """Height (m) of what another object rests on: a cart's deck, a shelf's or basket's top."""
    z = obj.pose.xyz[2]
    if obj.kind == "cart":
        return z + obj.deck_height_m
    if obj.kind in ("shelf", "basket"):
        return z + obj.size_m[2]
    return None


def check_envelope(model, source_map: SourceMap,
                   robot: RobotEnvelope | None = None) -> list[Diagnostic]:
    """Warnings and errors for a validated :class:`~csgc.spec.models.TaskFile`'s values
    outside the envelope (the module docstring); ``robot=None`` checks the kinds only."""
    c = _Checker(model, source_map, robot)
    used = [n for n in model.objects if any(t.object == n for t in model.tasks)]
    for name in used:
        obj = model.objects[name]
        base: YamlPath = ("objects", name)
        arms = _arms(model, name)
        z = obj.pose.xyz[2]
        hands = 2 if "dual" in arms else 1
        if obj.kind == "door":
            if "single" in arms:
                c.robot_range("one_hand_height_m", z + obj.knob_height_m,
                              base + ("knob_height_m",), f"'{name}': the knob's height")
            radius = obj.width_m - obj.knob_offset_m  # <= 0: a knob off the leaf
            for ti, task in enumerate(model.tasks):
                if task.object != name or task.objective.hinge_deg is None or radius <= 0:
                    continue
                torque = (obj.sim.hinge_friction_nm + obj.sim.hinge_stiffness_nm_per_rad
                          * math.radians(abs(task.objective.hinge_deg)))
                c.robot_range("push_force_per_hand_n", torque / radius / hands,
                              base + ("sim",),
                              f"'{name}': the force on the knob to turn the hinge to "
                              f"{task.objective.hinge_deg:g} deg (tasks[{ti}])")
        elif obj.kind == "cart":
            if "dual" in arms:
                c.robot_range("two_hand_height_m", z + obj.handle_height_m,
                              base + ("handle_height_m",), f"'{name}': the handle's height")
                c.robot_range("front_grip_spread_m", obj.handle_width_m - CART_GRIP_INSET_M,
                              base + ("handle_width_m",),
                              f"'{name}': the hands' spread on the handle (handle_width_m "
                              f"- {CART_GRIP_INSET_M:g})")
            if "single" in arms:
                c.robot_range("one_hand_height_m", z + obj.handle_height_m,
                              base + ("handle_height_m",), f"'{name}': the handle's height")
            if _pushes(model, name):
                c.robot_range("push_force_per_hand_n", obj.sim.resistance_force_n / hands,
                              base + ("sim", "resistance_force_n"),
                              f"'{name}': its resistance per hand")
        elif obj.kind == "shelf":
            c.robot_range("two_hand_height_m", z + obj.grasp_height_m,
                          base + ("grasp_height_m",), f"'{name}': the grips' height")
            c.robot_range("front_grip_spread_m", obj.size_m[1] - 2 * SHELF_BAR_INSET_M,
                          base + ("size_m",),
                          f"'{name}': the hands' spread on its bars (size_m[1] - "
                          f"{2 * SHELF_BAR_INSET_M:g})")
        elif obj.kind == "basket":
            c.robot_range("side_grip_height_m", z + obj.handles.height_m,
                          base + ("handles", "height_m"), f"'{name}': the handles' height")
            c.robot_range("side_grip_spread_m", obj.handles.spacing_m,
                          base + ("handles", "spacing_m"), f"'{name}': the handles' spacing")
            c.robot_range("payload_kg", obj.sim.mass_kg, base + ("sim", "mass_kg"),
                          f"'{name}': its mass")
            for ti, task in enumerate(model.tasks):
                place = task.objective.place_on
                if task.object != name or place is None or place.object not in model.objects:
                    continue
                top = _support_top(model.objects[place.object])
                if top is None:
                    continue
                c.robot_range("side_grip_height_m",
                              top + place.offset_xyz[2] + obj.handles.height_m,
                              ("tasks", ti, "objective", "place_on"),
                              f"'{name}': the handles' height where it is put down")
        c.kind_ranges(name, obj)
    for fi, fault in enumerate(model.faults or ()):
        task = next((t for t in model.tasks if t.name == fault.task), None)
        if fault.kind != "obstacle" or task is None or not _pushes(model, task.object):
            continue
        across = max(float(fault.size_m[0]), float(fault.size_m[1]))
        if across > OBSTACLE_SIZE_M + 1e-9:
            c._add("warning", ("faults", fi, "size_m"),
                   f"faults[{fi}]: the obstacle is {_fmt(across)} m across, more than the "
                   f"{_fmt(OBSTACLE_SIZE_M)} m the push's detour plans for; the robot may "
                   "meet it again (it re-plans around both contacts, twice at most)",
                   "csgc.strategies.detour.ASSUMED_OBSTACLE_SIZE_M, docs/envelope.md")
    return c.out
