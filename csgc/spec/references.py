"""Checks of names that other layers own: robots (robots/) and primitives (primitives/).

The spec layer does not know which robots and primitives exist; the compiler passes them
in. All problems are returned together, located in the task file.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping

from csgc.spec.diagnostics import Diagnostic, did_you_mean
from csgc.spec.loader import LoadedTaskFile


def check_references(loaded: LoadedTaskFile, known_primitives: Mapping[str, Collection[str]],
                     known_robots: Collection[str]) -> list[Diagnostic]:
    """Diagnostics for an unknown robot, unknown primitive types and disallowed arms.

    Args:
        loaded: a validated task file.
        known_primitives: primitive name -> the ``arms`` values it allows
            (e.g. ``{"push-pull": {"single", "dual"}, "pivot": {"dual"}}``).
        known_robots: robot names (folders under robots/).
    """
    out: list[Diagnostic] = []
    model = loaded.model
    if model.robot not in known_robots:
        out.append(loaded.diagnostic(("robot",), f"unknown robot '{model.robot}'",
                                     did_you_mean(model.robot, known_robots)
                                     or "no robots found; add one under robots/<name>/"))
    for i, task in enumerate(model.tasks):
        for k, primitive in enumerate(task.primitives):
            path = ("tasks", i, "primitives", k)
            allowed = known_primitives.get(primitive.type)
            if allowed is None:
                out.append(loaded.diagnostic(path + ("type",),
                                             f"unknown primitive '{primitive.type}'",
                                             did_you_mean(primitive.type, known_primitives)))
            elif primitive.arms not in allowed:
                out.append(loaded.diagnostic(
                    path + ("arms",),
                    f"primitive '{primitive.type}' cannot be done {primitive.arms}-arm",
                    f"allowed: {', '.join(sorted(allowed))}"))
    return out
