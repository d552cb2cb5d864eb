"""Exceptions raised by the Contact-force Controller.

A failure carries its evidence (what was asked, what came out), so a caller can log it
and decide; the controller never silently keeps a stale posture.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


class ControllerError(RuntimeError):
    """Base class of every error raised by :mod:`csgc.control`."""


@dataclass
class WholeBodySolveError(ControllerError):
    """The whole-body (PlaCo) solve failed or left a task far from its target.

    Attributes:
        reason: human-readable cause ("QP infeasible", "left_foot error 0.031 m > 0.01 m").
        task_errors: task name -> error norm after the solve (m or rad, as the task).
        q: the configuration the solver was at (placo ordering, floating base first).
        t: controller time of the failure (s).
    """

    reason: str
    task_errors: dict[str, float] = field(default_factory=dict)
    q: np.ndarray | None = None
    t: float = float("nan")

    def __post_init__(self) -> None:
        super().__init__(str(self))

    def __str__(self) -> str:
        errs = ", ".join(f"{k}={v:.4g}" for k, v in sorted(self.task_errors.items()))
        return f"whole-body solve failed at t={self.t:.3f} s: {self.reason}" + (
            f" (task errors: {errs})" if errs else ""
        )


class InvalidControllerInput(ControllerError, ValueError):
    """An input given to the controller is malformed (wrong shape, unknown frame...)."""


class PlanningError(ControllerError):
    """A footstep or COM plan could not be built from the given command."""
