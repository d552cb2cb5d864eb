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

For each object a task manipulates (scenery is not checked), in the order of
``objects:``: first its kind's ``envelope_check`` (a part of the kind's bundle,
``csgc.object_kinds``; the built-in kinds' are in ``csgc.spec.kind_envelopes``), called
with the object's :class:`ObjectEnvelope`, which says which of the kind's values meet
which of the robot's ranges; then the kind's own ranges. A kind without an
``envelope_check`` meets none of the robot's ranges. Then each ``obstacle`` fault in a
task that pushes: its footprint (``size_m[0]``, ``size_m[1]``) against
:data:`OBSTACLE_SIZE_M`, the largest obstacle the push's detour plans for (a bigger one
is met again and re-planned around, or not passed).

Each finding is located at the value (file:line:col), or at the object when the value is
a default the file does not write. Units: metres, kilograms, newtons, degrees. Imports
nothing of csgc outside the spec layer.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from csgc import object_kinds
from csgc.spec.diagnostics import Diagnostic, YamlPath, format_yaml_path
from csgc.spec.placement import object_solid
from csgc.spec.yaml_source import SourceMap

GRAVITY_MPS2 = 9.81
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
        for kr in type(obj).envelope:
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


class ObjectEnvelope:
    """One object a task manipulates, as its kind's ``envelope_check`` sees it.

    Attributes:
        name: the object's key in ``objects:``.
        obj: its validated model (a ``csgc.spec.models.ObjectBase`` subclass).
        model: the whole validated :class:`~csgc.spec.models.TaskFile`.
        base: the object's YAML path, ``("objects", name)``.
        z: its pose z (m, world).
        arms: the ``arms`` of every primitive of the tasks on it (``"single"``,
            ``"dual"``).
        hands: 2 when a task on it may use both arms, else 1 (what a force divides by).
        pushed: a task on it may use the ``push-pull`` primitive.
    """

    def __init__(self, checker: _Checker, name: str):
        model = checker.model
        self._checker, self.name, self.model = checker, name, model
        self.obj = model.objects[name]
        self.base: YamlPath = ("objects", name)
        self.z: float = self.obj.pose.xyz[2]
        prims = [p for t in model.tasks if t.object == name for p in t.primitives]
        self.arms: set[str] = {p.arms for p in prims}
        self.hands = 2 if "dual" in self.arms else 1
        self.pushed = any(p.type == "push-pull" for p in prims)

    def robot_range(self, key: str, value: float, path: YamlPath, what: str) -> None:
        """Check ``value`` against the robot's range ``key`` (a robot.yaml ``envelope``
        name; its unit is the name's ending): a warning outside ``supported``, an error
        beyond ``limit``, located at ``path`` (a YAML path from the document's root);
        ``what`` starts the message ("'<name>': the handle's height"). Nothing when the
        robot has no such range."""
        self._checker.robot_range(key, value, path, what)

    def tasks(self) -> Iterator[tuple[int, Any]]:
        """``(index in tasks:, task)`` of the tasks on this object."""
        for ti, task in enumerate(self.model.tasks):
            if task.object == self.name:
                yield ti, task

    def support_top(self, name: str) -> float | None:
        """Height (m, world) of the top of object ``name`` that others rest on (its
        placement solid's top, ``csgc.spec.placement``), None when there is no such
        object or its kind supports nothing (bundle ``supports_objects``)."""
        support = self.model.objects.get(name)
        if support is None or not object_kinds.get(support.kind).supports_objects:
            return None
        solid = object_solid(name, support)
        return None if solid is None else solid.top_z


def _pushes(model, name: str) -> bool:
    """Whether a task on object ``name`` may use the ``push-pull`` primitive."""
    return any(p.type == "push-pull" for t in model.tasks if t.object == name
               for p in t.primitives)


def check_envelope(model, source_map: SourceMap,
                   robot: RobotEnvelope | None = None) -> list[Diagnostic]:
    """Warnings and errors for a validated :class:`~csgc.spec.models.TaskFile`'s values
    outside the envelope (the module docstring); ``robot=None`` checks the kinds only."""
    c = _Checker(model, source_map, robot)
    used = [n for n in model.objects if any(t.object == n for t in model.tasks)]
    for name in used:
        obj = model.objects[name]
        check = object_kinds.get(obj.kind).envelope_check_function()
        if check is not None:
            check(ObjectEnvelope(c, name))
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
