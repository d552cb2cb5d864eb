"""How far the current task's objective motion still has to go, for the progress display.

Evaluation side: measured on the simulator's truth by the same
:func:`csgc.runtime.evaluation.objective_check` that judges the task at its end, and
shown to the person watching only (the display says "(truth)"); the robot never sees
it. ``to_go`` is the check's error now: a position in m and/or an angle in deg (a door's
hinge angle to go); ``fraction`` the share of the error at the task's start already
done, 0..1, from the position error when there is one, else the angle error.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from csgc.runtime.evaluation import objective_check, task_objective_check


@dataclass
class ObjectiveProgress:
    """The objective of one task, against the task object's truth at the task's start."""

    objective: Any
    object_name: str
    truth_start: dict[str, Any]
    kind: str | None = None
    """The object's kind: its own objective check if it has one (None: the generic)."""
    _start_error: float | None = None

    def update(self, truth_now: dict[str, dict[str, Any]]) -> tuple[str, float | None]:
        """(text of what is left, fraction done or None) for every object's truth now."""
        try:
            args = (self.objective, self.truth_start, truth_now.get(self.object_name, {}),
                    truth_now)
            check = (objective_check(*args) if self.kind is None
                     else task_objective_check(self.kind, *args))
        except (KeyError, TypeError, ValueError, IndexError):
            return "", None  # a truth this objective needs is not there (yet)
        parts, error = [], None
        if check.get("position_error_m") is not None:
            error = float(check["position_error_m"])
            parts.append(f"{100 * error:.1f} cm")
        if check.get("angle_error_deg") is not None:
            angle = float(check["angle_error_deg"])
            error = angle if error is None else error
            parts.append(f"{angle:.1f} deg")
        if error is None:
            return "", None
        if self._start_error is None:
            self._start_error = error
        fraction = (min(1.0, max(0.0, 1.0 - error / self._start_error))
                    if self._start_error > 1e-9 else 1.0)
        return "to go " + ", ".join(parts) + " (truth)", fraction
