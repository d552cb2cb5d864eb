"""Checks across fields that the per-field models cannot make, all reported together.

They run on the raw YAML data (not the validated model), so they still run when some
other part of the file has type errors: a file with a typo in one task and a priority
collision in another gets both diagnostics in one go. Each check looks only at values
of the right type and leaves type errors to pydantic.

Rules:
* task names are unique; ``task.object`` names an object;
* within a task: ``hand`` is required for single-arm and forbidden for dual-arm
  primitives; priorities are given for all primitives or none, and do not collide; the
  same primitive (type, arms, hand) is not listed twice;
* the objective fits the object and primitives: ``hinge_deg`` only for a door (and a door
  only takes ``hinge_deg``, within its ``max_open_deg``); ``place_on`` needs a lift-up
  primitive and another existing object; ``velocity`` only with push-pull;
* ``fault.task`` names a task, a mass-change fault's ``object`` names an object;
* warning: an object no task uses.
"""

from __future__ import annotations

from typing import Any

from csgc import object_kinds
from csgc.spec.diagnostics import Diagnostic, YamlPath, did_you_mean, format_yaml_path
from csgc.spec.yaml_source import Location, SourceMap

DEFAULT_DOOR_MAX_OPEN_DEG = 100.0


class _Report:
    def __init__(self, source_map: SourceMap):
        self.source_map = source_map
        self.items: list[Diagnostic] = []

    def add(self, path: YamlPath, message: str, hint: str | None = None, *,
            level: str = "error", at_key: bool = False) -> None:
        loc: Location = (self.source_map.locate_key(path) if at_key
                         else self.source_map.locate(path))
        self.items.append(Diagnostic(level, loc.file, loc.line, loc.col,  # type: ignore[arg-type]
                                     format_yaml_path(path), message, hint))


def _dict(value: Any) -> dict:
    return value if isinstance(value, dict) else {}


def _list(value: Any) -> list:
    return value if isinstance(value, list) else []


def _str(value: Any) -> str | None:
    return value if isinstance(value, str) else None


def _int(value: Any) -> int | None:
    return value if isinstance(value, int) and not isinstance(value, bool) else None


def _number(value: Any) -> float | None:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) \
        else None


def check_semantics(data: Any, source_map: SourceMap) -> list[Diagnostic]:
    """All cross-field problems of a raw task-file document (see the module docstring)."""
    report = _Report(source_map)
    root = _dict(data)
    objects = _dict(root.get("objects"))
    tasks = _list(root.get("tasks"))
    kinds_by_name = {name: _str(_dict(obj).get("kind")) for name, obj in objects.items()}
    used_objects: set[str] = set()

    first_task_index: dict[str, int] = {}
    for i, task_raw in enumerate(tasks):
        task = _dict(task_raw)
        name = _str(task.get("name"))
        if name is not None:
            if name in first_task_index:
                report.add(("tasks", i, "name"),
                           f"duplicate task name '{name}' (also tasks[{first_task_index[name]}])",
                           "task names must be unique; rename one")
            else:
                first_task_index[name] = i
        object_name = _str(task.get("object"))
        if object_name is not None:
            used_objects.add(object_name)
            if object_name not in objects and objects:
                report.add(("tasks", i, "object"), f"unknown object '{object_name}'",
                           did_you_mean(object_name, objects))
        _check_primitives(report, ("tasks", i), task)
        _check_kind_primitives(report, ("tasks", i), task, kinds_by_name)
        _check_objective(report, ("tasks", i), task, objects, kinds_by_name, used_objects)

    task_names = list(first_task_index)
    for j, fault_raw in enumerate(_list(root.get("faults"))):
        fault = _dict(fault_raw)
        task_name = _str(fault.get("task"))
        if task_name is not None and task_name not in first_task_index:
            report.add(("faults", j, "task"), f"fault names unknown task '{task_name}'",
                       did_you_mean(task_name, task_names))
        target = _str(fault.get("object"))
        if fault.get("kind") == "mass-change" and target is not None and target not in objects:
            report.add(("faults", j, "object"), f"unknown object '{target}'",
                       did_you_mean(target, objects))

    if tasks:
        for name in objects:
            if isinstance(name, str) and name not in used_objects:
                report.add(("objects", name), f"object '{name}' is not used by any task",
                           "remove it, or keep it as scenery", level="warning", at_key=True)
    return report.items


def _check_primitives(report: _Report, task_path: YamlPath, task: dict) -> None:
    primitives = _list(task.get("primitives"))
    seen: dict[tuple, int] = {}
    priorities: dict[int, int] = {}
    with_priority = [k for k, p in enumerate(primitives) if "priority" in _dict(p)]
    for k, prim_raw in enumerate(primitives):
        prim = _dict(prim_raw)
        path = task_path + ("primitives", k)
        arms = _str(prim.get("arms"))
        hand = prim.get("hand")
        if arms == "single" and hand is None:
            report.add(path, "a single-arm primitive needs a hand",
                       "add 'hand: left' or 'hand: right'")
        if arms == "dual" and "hand" in prim and hand is not None:
            report.add(path + ("hand",), "'hand' is only for single-arm primitives "
                       "(this one is dual-arm)", "remove 'hand', or use 'arms: single'")
        identity = (prim.get("type"), arms, hand if arms == "single" else None)
        if all(isinstance(x, (str, type(None))) for x in identity) and identity[0] is not None:
            if identity in seen:
                report.add(path, f"the same primitive is listed twice (also primitives"
                           f"[{seen[identity]}])", "list each primitive once")
            else:
                seen[identity] = k
        priority = _int(prim.get("priority"))
        if priority is not None:
            if priority in priorities:
                report.add(path + ("priority",),
                           f"priority {priority} collides with primitives[{priorities[priority]}]",
                           "give each primitive of a task its own priority (1 = tried first)")
            else:
                priorities[priority] = k
        elif with_priority and "priority" not in prim and len(primitives) > 1:
            report.add(path, "priority missing: give every primitive of the task a priority, "
                       "or none (then list order counts)",
                       f"primitives[{with_priority[0]}] has one")


def _check_kind_primitives(report: _Report, task_path: YamlPath, task: dict,
                           object_kinds_by_name: dict[str, str | None]) -> None:
    """Each primitive must be one the task's object kind declares (``primitives`` of its
    bundle; None: any)."""
    object_name = _str(task.get("object"))
    bundle = _bundle(object_kinds_by_name.get(object_name) if object_name else None)
    if bundle is None or bundle.primitives is None:
        return
    for k, prim in enumerate(_list(task.get("primitives"))):
        kind = _str(_dict(prim).get("type"))
        if kind is not None and kind not in bundle.primitives:
            allowed = ", ".join(sorted(bundle.primitives)) or "none"
            report.add(task_path + ("primitives", k, "type"),
                       f"a {bundle.name} takes no '{kind}' primitive (it takes: {allowed})",
                       bundle.primitives_hint or None)


def _bundle(kind: str | None):
    """The registered bundle of ``kind``, or None (no kind, or one the models refuse)."""
    if kind is None or kind not in object_kinds.known():
        return None
    return object_kinds.get(kind)


def _check_objective(report: _Report, task_path: YamlPath, task: dict, objects: dict,
                     object_kinds_by_name: dict[str, str | None],
                     used_objects: set[str]) -> None:
    objective = _dict(task.get("objective"))
    path = task_path + ("objective",)
    object_name = _str(task.get("object"))
    kind = object_kinds_by_name.get(object_name) if object_name is not None else None
    types = [_str(_dict(p).get("type")) for p in _list(task.get("primitives"))]
    given = [k for k in ("pose", "move_by", "velocity", "hinge_deg", "place_on")
             if objective.get(k) is not None]

    bundle = _bundle(kind)
    if "hinge_deg" in given and bundle is not None and "hinge_deg" not in bundle.objectives:
        hinged = [b.name + "s" for b in object_kinds.bundles() if "hinge_deg" in b.objectives]
        report.add(path + ("hinge_deg",),
                   f"hinge_deg only applies to {' and '.join(hinged)}; "
                   f"'{object_name}' is a {kind}", "use pose, move_by or velocity to move it")
    if bundle is not None and "hinge_deg" in bundle.objectives:
        for other in given:
            if other not in bundle.objectives:
                what = ("only turns about its hinge" if bundle.objectives == {"hinge_deg"}
                        else f"takes only {', '.join(sorted(bundle.objectives))}")
                report.add(path + (other,), f"a {kind} {what}; '{other}' "
                           "does not apply", "use 'hinge_deg: <opening angle>'")
        angle = _number(objective.get("hinge_deg"))
        door = _dict(objects.get(object_name))
        limit = _number(door.get("max_open_deg"))
        limit = DEFAULT_DOOR_MAX_OPEN_DEG if limit is None else limit
        if angle is not None and abs(angle) > limit:
            report.add(path + ("hinge_deg",), f"hinge_deg {angle:g} is beyond the {kind}'s "
                       f"max_open_deg {limit:g}", f"use a value within +-{limit:g}")
    if "place_on" in given:
        place_on = objective.get("place_on")
        if "lift-up" not in types and all(t is not None for t in types):
            report.add(path + ("place_on",), "place_on needs a lift-up primitive (the object "
                       "must be carried)", "add '{type: lift-up, arms: dual}'")
        support = _str(_dict(place_on).get("object"))
        if support is not None:
            used_objects.add(support)
            if support == object_name:
                report.add(path + ("place_on", "object"),
                           f"an object cannot be placed on itself ('{support}')",
                           did_you_mean("", [n for n in objects if n != support]))
            elif support not in objects and objects:
                report.add(path + ("place_on", "object"), f"unknown object '{support}'",
                           did_you_mean(support, objects))
            elif (_bundle(object_kinds_by_name.get(support)) is not None
                  and not _bundle(object_kinds_by_name.get(support)).supports_objects):
                report.add(path + ("place_on", "object"), "cannot place an object on the "
                           f"{object_kinds_by_name.get(support)} '{support}'")
    if "velocity" in given:
        others = sorted({t for t in types if t is not None and t != "push-pull"})
        if others:
            report.add(path + ("velocity",), "a velocity objective needs push-pull "
                       f"primitives only; this task also has {', '.join(others)}",
                       "use pose or move_by with these primitives")
