"""Arms the task file's faults and injects each when its task is in its phase.

A fault fires ``at_s`` seconds after its phase is entered, once per entry of the phase,
for at most ``count`` entries (default 1: the paper's single failed door grasp, after
which the re-grasp succeeds). Injection itself is simulator-side
(:func:`csgc.sim.faults.apply_fault`); this schedule only decides when.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Sequence


@dataclass
class _Armed:
    fault: Any
    task_object: str | None
    hands: tuple[str, ...]
    entries_fired: int = 0
    current_entry_t0: float | None = None
    fired_this_entry: bool = False


class FaultSchedule:
    """Faults of a task file, injected into ``world`` at their phase.

    Args:
        faults: spec fault models (``csgc.spec.models`` faults).
        world: the simulated world.
        task_info: task name -> (object name, hands that grasp) for the faults' tasks.
        emit: ``emit(t, type, **fields)`` for the run log.
    """

    def __init__(self, faults: Sequence[Any], world: Any,
                 task_info: dict[str, tuple[str, tuple[str, ...]]],
                 emit: Callable[..., Any]) -> None:
        self.world = world
        self.emit = emit
        self._armed = [_Armed(f, *task_info.get(f.task, (None, ()))) for f in faults]
        self._last_phase: dict[str, str | None] = {}

    def tick(self, t: float, task: str, phase: str | None) -> None:
        entered = phase != self._last_phase.get(task)
        self._last_phase[task] = phase
        for a in self._armed:
            f = a.fault
            if f.task != task:
                continue
            if phase != f.phase:
                a.current_entry_t0, a.fired_this_entry = None, False
                continue
            if entered or a.current_entry_t0 is None:
                a.current_entry_t0, a.fired_this_entry = t, False
            count = getattr(f, "count", 1)
            if a.fired_this_entry or a.entries_fired >= count:
                continue
            if t - a.current_entry_t0 + 1e-9 < f.at_s:
                continue
            self._fire(t, a)

    def _fire(self, t: float, a: _Armed) -> None:
        from csgc.sim.faults import apply_fault

        a.fired_this_entry = True
        a.entries_fired += 1
        f = a.fault
        if f.kind == "early-grasp":
            for hand in a.hands:
                info = apply_fault(self.world, f, task_object=a.task_object, hand=hand)
                self.emit(t, "fault_injected", task=f.task, phase=f.phase, kind=f.kind,
                          **_without_time(info))
            return
        if f.kind == "grasp-slip":
            hand = f"{f.hand}_hand" if f.hand is not None else (a.hands[0] if a.hands else None)
            info = apply_fault(self.world, f, task_object=a.task_object, hand=hand)
        else:
            info = apply_fault(self.world, f, task_object=a.task_object)
        self.emit(t, "fault_injected", task=f.task, phase=f.phase, kind=f.kind,
                  **_without_time(info))


def _without_time(info: dict) -> dict:
    """The hook's description minus its own ``t`` (the event carries the time)."""
    return {k: v for k, v in info.items() if k != "t"}
