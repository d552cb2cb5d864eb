"""The compiled Plan: frozen data the runtime executes (the resolved model).

A :class:`Plan` is what ``csgc compile`` writes as JSON and ``csgc run`` executes: one
:class:`TaskPlan` per task, in file order, each holding its Contact States Graph as
phases (with the Manipulation Strategy bound to each) and arcs (with outcome labels).

What the robot may know (object shape and kinematics, objectives) is kept apart from
what only the simulator may know (:class:`SimulationSetup`: the ``sim:`` ground truth of
every object and the fault injections). The controller side is handed ``Plan.tasks`` and
``Plan.objects``; only :mod:`csgc.sim` reads ``Plan.simulation``.
"""

from __future__ import annotations

from typing import Any, Literal

import networkx as nx
from pydantic import BaseModel, ConfigDict

PLAN_FORMAT = 1


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class PhasePlan(_Frozen):
    """One node of a CSG with its bound strategy."""

    name: str
    kind: Literal["start", "final", "steady", "transition"]
    key: str | None = None
    states: tuple[str, ...] = ()
    role: str | None = None
    primitive: str | None = None
    primitive_index: int | None = None
    arms: str | None = None
    hand: str | None = None
    strategy: str | None = None
    estimators: tuple[str, ...] = ()
    outcomes: tuple[str, ...] = ()


class ArcPlan(_Frozen):
    """One arc of a CSG: ``source`` returns ``outcome`` -> go to ``target``."""

    source: str
    target: str
    outcome: str


class TaskPlan(_Frozen):
    """One task: its object, its primitives by priority, objective and CSG."""

    name: str
    object: str
    primitives: tuple[dict[str, Any], ...]
    objective: dict[str, Any]
    phases: tuple[PhasePlan, ...]
    arcs: tuple[ArcPlan, ...]

    def phase(self, name: str) -> PhasePlan:
        for p in self.phases:
            if p.name == name:
                return p
        raise KeyError(name)

    def next_phase(self, source: str, outcome: str) -> str | None:
        """The phase the arc ``source --outcome-->`` leads to, or None if there is none."""
        for a in self.arcs:
            if a.source == source and a.outcome == outcome:
                return a.target
        return None

    def graph(self) -> nx.MultiDiGraph:
        """The CSG as a networkx MultiDiGraph (node attributes = PhasePlan fields)."""
        g = nx.MultiDiGraph(task=self.name)
        for p in self.phases:
            g.add_node(p.name, **p.model_dump(exclude={"name"}))
        for a in self.arcs:
            g.add_edge(a.source, a.target, key=a.outcome, outcome=a.outcome)
        return g


class SimulationSetup(_Frozen):
    """Simulator-only data: ground truth of objects and fault injections.

    Never handed to the controller, the strategies or the estimators.
    """

    objects_truth: dict[str, dict[str, Any]]
    faults: tuple[dict[str, Any], ...] = ()


class Plan(_Frozen):
    """The whole compiled task file."""

    format: int = PLAN_FORMAT
    source: str
    robot: str
    objects: dict[str, dict[str, Any]]
    tasks: tuple[TaskPlan, ...]
    simulation: SimulationSetup
    settings: dict[str, Any] = {}

    def task(self, name: str) -> TaskPlan:
        for t in self.tasks:
            if t.name == name:
                return t
        raise KeyError(f"unknown task '{name}'; known: {', '.join(t.name for t in self.tasks)}")

    def to_json_dict(self) -> dict[str, Any]:
        return self.model_dump(mode="json")
