"""The executor: traces one task's Contact States Graph tick by tick (paper Sec. V-A).

(1) trace the CSG from ``start``; (2) on entering a phase, switch to the phase's
Manipulation Strategy (``enter``); (3) every control tick run the strategy (``tick``:
estimators, Motion Generator, Transition Condition); an outcome label selects the arc
to the next phase. ``final`` ends the task with success. Whenever a phase ends (its
outcome, a failure, an interruption), its strategy's ``exit(ctx, outcome)`` runs once,
before anything else happens (see :mod:`csgc.strategies.base`).

The executor never hangs: every phase has a time limit, the task has one too, the
``retry``/``switch`` arcs share a retry budget, and a fall check runs every tick. Any of
these ending the task makes it fail with the reason. An outcome with no arc from the
current phase is a failure too (the compiler makes this impossible for the built-in
strategies; a plug-in strategy could still do it).

The executor knows nothing of physics: the caller steps the world and the controller and
calls :meth:`TaskExecutor.tick` once per control tick.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Protocol

from csgc.plan import PhasePlan, TaskPlan
from csgc.strategies.base import EXIT_FAILED, EXIT_INTERRUPTED

RECOVERY_OUTCOMES = frozenset({"retry", "switch"})


class RunnableStrategy(Protocol):
    """What the executor needs of a strategy (:class:`csgc.strategies.base.ManipulationStrategy`)."""

    failure_reason: str | None

    def enter(self, ctx: Any) -> None: ...

    def tick(self, ctx: Any) -> str | None: ...

    def exit(self, ctx: Any, outcome: str) -> None: ...


@dataclass(frozen=True)
class ExecutorLimits:
    """Bounds that guarantee every task ends.

    Attributes:
        steady_time_limit_s: longest a steady phase may run (sim s).
        transition_time_limit_s: longest a transition phase may run (sim s).
        task_time_limit_s: longest the whole task may run (sim s).
        retry_budget: how many ``retry``/``switch`` arcs a task may take.
        phase_time_limits_s: per-phase overrides by phase name.
    """

    steady_time_limit_s: float = 120.0
    transition_time_limit_s: float = 30.0
    task_time_limit_s: float = 600.0
    retry_budget: int = 3
    phase_time_limits_s: dict[str, float] = field(default_factory=dict)

    def for_phase(self, phase: PhasePlan) -> float:
        if phase.name in self.phase_time_limits_s:
            return self.phase_time_limits_s[phase.name]
        return self.steady_time_limit_s if phase.kind == "steady" else self.transition_time_limit_s


@dataclass
class PhaseRecord:
    phase: str
    t_start: float
    t_end: float | None = None
    outcome: str | None = None


@dataclass
class TaskResult:
    name: str
    success: bool
    reason: str
    phases: list[PhaseRecord]
    t_start: float
    t_end: float


EventSink = Callable[..., Any]


class TaskExecutor:
    """Runs one :class:`TaskPlan`.

    Args:
        task: the compiled task.
        make_strategy: builds the strategy instance for a phase (called on every entry,
            so a re-entered phase starts fresh).
        ctx: the object handed to the strategies (the runtime's phase context); the
            executor sets ``ctx.phase`` and ``ctx.phase_t0`` (s) before ``enter``.
        emit: ``emit(t, type, **fields)`` for the run log.
        limits: time limits and retry budget.
        fell: ``fell() -> bool`` checked every tick.
        explain: ``explain() -> str | None``, asked when the retry budget runs out: what
            the attempts showed (e.g. "object not found where believed: ..."), which then
            is the task's reason; None keeps "retry budget exhausted".
    """

    def __init__(self, task: TaskPlan, make_strategy: Callable[[PhasePlan], RunnableStrategy],
                 ctx: Any, emit: EventSink, limits: ExecutorLimits = ExecutorLimits(),
                 fell: Callable[[], bool] = lambda: False,
                 explain: Callable[[], str | None] = lambda: None) -> None:
        self.task = task
        self._make = make_strategy
        self._ctx = ctx
        self._emit = emit
        self.limits = limits
        self._fell = fell
        self._explain = explain
        self.records: list[PhaseRecord] = []
        self.retries_used = 0
        self.result: TaskResult | None = None
        self._current: PhasePlan | None = None
        self._strategy: RunnableStrategy | None = None
        self._t_task0 = 0.0

    @property
    def current_phase(self) -> str | None:
        return self._current.name if self._current else None

    def start(self, t: float) -> None:
        """Enter ``start`` and follow its ``begin`` arc."""
        self._t_task0 = t
        self._emit(t, "task_started", task=self.task.name)
        target = self.task.next_phase("start", "begin")
        if target is None:
            self._finish(t, False, "the graph has no 'begin' arc from 'start'")
            return
        self._enter(t, target)

    def tick(self, t: float) -> TaskResult | None:
        """One control tick; returns the result once the task has ended."""
        if self.result is not None:
            return self.result
        if self._current is None:
            raise RuntimeError("TaskExecutor.tick() before start()")
        if self._fell():
            self._emit(t, "fall_detected", task=self.task.name, phase=self._current.name)
            return self._finish(t, False, f"the robot fell in phase '{self._current.name}'")
        if t - self._t_task0 > self.limits.task_time_limit_s:
            return self._finish(t, False, f"task time limit {self.limits.task_time_limit_s:g} s "
                                f"exceeded in phase '{self._current.name}'")
        record = self.records[-1]
        if t - record.t_start > self.limits.for_phase(self._current):
            return self._finish(t, False, f"phase '{self._current.name}' exceeded its time "
                                f"limit {self.limits.for_phase(self._current):g} s")
        outcome = self._strategy.tick(self._ctx)
        if outcome is None:
            return None
        return self._follow(t, outcome)

    def abort(self, t: float, reason: str) -> TaskResult:
        """End the task now as failed (e.g. the controller could not go on)."""
        if self.result is not None:
            return self.result
        return self._finish(t, False, reason)

    def interrupt(self, t: float) -> None:
        """The run is being stopped: the current phase's strategy exits
        (:data:`~csgc.strategies.base.EXIT_INTERRUPTED`); the task gets no result."""
        self._exit(t, EXIT_INTERRUPTED)

    def _exit(self, t: float, outcome: str) -> None:
        strategy, self._strategy = self._strategy, None
        if strategy is not None:
            strategy.exit(self._ctx, outcome)

    def _follow(self, t: float, outcome: str) -> TaskResult | None:
        source = self._current.name
        target = self.task.next_phase(source, outcome)
        record = self.records[-1]
        record.t_end, record.outcome = t, outcome
        self._emit(t, "phase_left", task=self.task.name, phase=source, outcome=outcome,
                   next=target)
        # a strategy may say why it ended that way (``failure_reason``, a sentence)
        why = self._strategy.failure_reason
        self._exit(t, outcome)
        if target is None:
            return self._finish(t, False, f"phase '{source}' returned '{outcome}', which has "
                                "no arc in the graph" + (f": {why}" if why else ""))
        if outcome in RECOVERY_OUTCOMES:
            self.retries_used += 1
            if self.retries_used > self.limits.retry_budget:
                budget = (f"retry budget of {self.limits.retry_budget} exhausted "
                          f"('{outcome}' from '{source}')")
                why = self._explain()
                return self._finish(t, False, f"{why} ({budget})" if why else budget)
        if target == "final":
            return self._finish(t, True, "final reached")
        self._enter(t, target)
        return None

    def _enter(self, t: float, name: str) -> None:
        phase = self.task.phase(name)
        self._current = phase
        self.records.append(PhaseRecord(phase=name, t_start=t))
        self._emit(t, "phase_entered", task=self.task.name, phase=name,
                   strategy=phase.strategy)
        self._ctx.phase = phase
        self._ctx.phase_t0 = t
        self._strategy = self._make(phase)
        self._strategy.enter(self._ctx)

    def _finish(self, t: float, success: bool, reason: str) -> TaskResult:
        self._exit(t, EXIT_FAILED)  # a phase still running ends with the task
        if self.records and self.records[-1].t_end is None:
            self.records[-1].t_end = t
        self.result = TaskResult(self.task.name, success, reason, list(self.records),
                                 self._t_task0, t)
        self._emit(t, "task_finished", task=self.task.name, success=success, reason=reason)
        return self.result
