"""The executor traces a CSG with scripted strategy doubles (no physics)."""

from types import SimpleNamespace

import pytest

from csgc.plan import ArcPlan, PhasePlan, TaskPlan
from csgc.runtime.executor import ExecutorLimits, TaskExecutor
from csgc.strategies.base import EXIT_FAILED, EXIT_INTERRUPTED, ManipulationStrategy

DT = 0.01


def _push_pull_plan() -> TaskPlan:
    names = [("start", "start"), ("sep1-manip", "steady"), ("sep1->dbl-f", "transition"),
             ("dbl-f-manip", "steady"), ("dbl-f->sep2", "transition"),
             ("sep2-manip", "steady"), ("final", "final")]
    arcs = [("start", "sep1-manip", "begin"), ("sep1-manip", "sep1->dbl-f", "done"),
            ("sep1->dbl-f", "dbl-f-manip", "contact"),
            ("sep1->dbl-f", "dbl-f->sep2", "grasp-failed"),
            ("dbl-f-manip", "dbl-f->sep2", "done"), ("dbl-f->sep2", "sep2-manip", "released"),
            ("sep2-manip", "final", "done"), ("sep2-manip", "sep1-manip", "retry")]
    return TaskPlan(
        name="t", object="door", primitives=(), objective={},
        phases=tuple(PhasePlan(name=n, kind=k) for n, k in names),
        arcs=tuple(ArcPlan(source=s, target=d, outcome=o) for s, d, o in arcs))


class Scripted(ManipulationStrategy):
    """Returns ``outcome`` after ``after`` ticks (None = never); logs its exits."""

    def __init__(self, outcome, after=3):
        self.outcome, self.after, self.n = outcome, after, 0

    def enter(self, ctx):
        ctx.entered.append(ctx.phase.name)

    def exit(self, ctx, outcome):
        ctx.exited.append((ctx.phase.name, outcome))

    def tick(self, ctx):
        self.n += 1
        return self.outcome if self.after is not None and self.n >= self.after else None


def _run(plan, script, limits=ExecutorLimits(), fell=lambda: False, max_ticks=10_000):
    events = []
    ctx = SimpleNamespace(entered=[], exited=[], phase=None)
    visits = {}

    def make(phase):
        visits[phase.name] = visits.get(phase.name, 0) + 1
        outcome = script(phase.name, visits[phase.name])
        return Scripted(outcome) if not isinstance(outcome, Scripted) else outcome

    ex = TaskExecutor(plan, make, ctx, lambda t, type_, **f: events.append((t, type_, f)),
                      limits, fell)
    ex.start(0.0)
    t = 0.0
    for _ in range(max_ticks):
        t += DT
        result = ex.tick(t)
        if result:
            return result, ctx.entered, events
    raise AssertionError("executor did not finish")


def _happy(name, visit):
    return {"sep1-manip": "done", "sep1->dbl-f": "contact", "dbl-f-manip": "done",
            "dbl-f->sep2": "released", "sep2-manip": "done"}[name]


def test_happy_path_visits_the_chain_in_order():
    result, entered, events = _run(_push_pull_plan(), _happy)
    assert result.success, result.reason
    assert entered == ["sep1-manip", "sep1->dbl-f", "dbl-f-manip", "dbl-f->sep2", "sep2-manip"]
    assert [r.outcome for r in result.phases] == ["done", "contact", "done", "released", "done"]
    assert all(r.t_end > r.t_start for r in result.phases)
    assert events[0][1] == "task_started" and events[-1][1] == "task_finished"


def test_failed_grasp_releases_and_regrasps():
    def script(name, visit):
        if name == "sep1->dbl-f" and visit == 1:
            return "grasp-failed"
        if name == "sep2-manip" and visit == 1:
            return "retry"
        return _happy(name, visit)

    result, entered, _ = _run(_push_pull_plan(), script)
    assert result.success
    assert entered == ["sep1-manip", "sep1->dbl-f", "dbl-f->sep2", "sep2-manip",
                       "sep1-manip", "sep1->dbl-f", "dbl-f-manip", "dbl-f->sep2", "sep2-manip"]


def test_retry_budget_ends_an_endless_regrasp_loop():
    def script(name, visit):
        return {"sep1->dbl-f": "grasp-failed", "sep2-manip": "retry"}.get(name) or _happy(name, visit)

    result, entered, _ = _run(_push_pull_plan(), script, ExecutorLimits(retry_budget=2))
    assert not result.success
    assert "retry budget of 2 exhausted" in result.reason
    assert entered.count("sep1-manip") == 3


def test_an_exhausted_budget_ends_with_what_the_attempts_showed():
    # the runtime's explanation (here: the grasps closed on air) replaces the bare budget
    def script(name, visit):
        return "grasp-failed" if name == "sep1->dbl-f" else (
            "retry" if name == "sep2-manip" else _happy(name, visit))

    def run(explain):
        ex = TaskExecutor(_push_pull_plan(), lambda phase: Scripted(script(phase.name, 1)),
                          SimpleNamespace(entered=[], exited=[], phase=None), lambda *a, **f: None,
                          ExecutorLimits(retry_budget=1), explain=explain)
        ex.start(0.0)
        for k in range(1, 1000):
            result = ex.tick(k * DT)
            if result:
                return result
        raise AssertionError("executor did not finish")

    result = run(lambda: "object not found where believed: the evidence")
    assert not result.success
    assert result.reason.startswith("object not found where believed: the evidence")
    assert "retry budget of 1 exhausted" in result.reason
    assert run(lambda: None).reason.startswith("retry budget of 1 exhausted")


def test_phase_time_limit_fails_the_task():
    def script(name, visit):
        return None if name == "dbl-f-manip" else _happy(name, visit)

    result, _, _ = _run(_push_pull_plan(), script, ExecutorLimits(steady_time_limit_s=0.5))
    assert not result.success
    assert "'dbl-f-manip' exceeded its time limit 0.5 s" in result.reason
    assert result.t_end == pytest.approx(result.phases[-1].t_start + 0.5, abs=2 * DT)


def test_fall_ends_the_task_with_the_phase_named():
    ticks = {"n": 0}

    def fell():
        ticks["n"] += 1
        return ticks["n"] > 7

    result, _, events = _run(_push_pull_plan(), _happy, fell=fell)
    assert not result.success and "fell" in result.reason
    assert any(e[1] == "fall_detected" for e in events)


def test_outcome_without_arc_is_a_failure_not_a_hang():
    def script(name, visit):
        return "tumbling" if name == "dbl-f-manip" else _happy(name, visit)

    result, _, _ = _run(_push_pull_plan(), script)
    assert not result.success and "'tumbling', which has no arc" in result.reason


def test_an_outcome_without_arc_carries_the_strategys_reason():
    refusing = Scripted("way-blocked", after=1)
    refusing.failure_reason = "the walk would run into 'shelf'"

    def script(name, visit):
        return refusing if name == "sep1-manip" else _happy(name, visit)

    result, _, _ = _run(_push_pull_plan(), script)
    assert not result.success
    assert result.reason.endswith("which has no arc in the graph: the walk would run into 'shelf'")


def test_every_phase_exits_once_with_its_outcome():
    plan, exited = _push_pull_plan(), []
    ctx = SimpleNamespace(entered=[], exited=exited, phase=None)
    ex = TaskExecutor(plan, lambda p: Scripted(_happy(p.name, 1)), ctx, lambda *a, **k: None)
    ex.start(0.0)
    t = 0.0
    while ex.tick(t) is None:
        t += DT
    assert exited == [(n, o) for n, o in zip(ctx.entered, ["done", "contact", "done",
                                                          "released", "done"])]


def _held(plan, make, fell=lambda: False, limits=ExecutorLimits()):
    ctx = SimpleNamespace(entered=[], exited=[], phase=None)
    ex = TaskExecutor(plan, make, ctx, lambda *a, **k: None, limits, fell)
    ex.start(0.0)
    return ex, ctx


def test_a_failure_or_an_interruption_exits_the_running_phase():
    plan = _push_pull_plan()
    ex, ctx = _held(plan, lambda p: Scripted(None), limits=ExecutorLimits(steady_time_limit_s=0.05))
    t = 0.0
    while ex.tick(t) is None:
        t += DT
    assert ctx.exited == [("sep1-manip", EXIT_FAILED)]
    fallen = []
    ex, ctx = _held(plan, lambda p: Scripted(None), fell=lambda: bool(fallen))
    ex.tick(0.01)
    fallen.append(True)
    assert not ex.tick(0.02).success and ctx.exited == [("sep1-manip", EXIT_FAILED)]
    ex, ctx = _held(plan, lambda p: Scripted(None))
    ex.abort(0.01, "controller failed")
    ex.abort(0.02, "again")  # the task has ended: no second exit
    assert ctx.exited == [("sep1-manip", EXIT_FAILED)]
    ex, ctx = _held(plan, lambda p: Scripted(None))
    ex.tick(0.01)
    ex.interrupt(0.02)
    ex.interrupt(0.03)
    assert ctx.exited == [("sep1-manip", EXIT_INTERRUPTED)]


def test_an_outcome_without_an_arc_exits_with_it_and_fails():
    plan = _push_pull_plan()
    ex, ctx = _held(plan, lambda p: Scripted("nowhere", after=1))
    result = ex.tick(0.01)
    assert not result.success and ctx.exited == [("sep1-manip", "nowhere")]
