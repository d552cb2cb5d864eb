"""Each task's Contact States Graph with the run's path through it (the paper's Fig. 8).

The graph is the task of the plan the run executed (:mod:`csgc.report.rundir`); the path
is the summary's phase visits in order. The arc taken after a visit is the plan's arc
from that phase with the visit's outcome (``start`` enters the first phase; the last
visit's outcome leads to ``final`` when the task succeeded). Visited phases are drawn as
the paper's red ellipses, the arcs taken bold red with their step numbers in run order
(:func:`csgc.graph.export.to_dot`). PNG through Graphviz ``dot``; without it, the steps
as a text list only.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from csgc.report.rundir import RunData


@dataclass
class Step:
    """One arc taken: step ``number`` (1 = from ``start``), at sim time ``t`` (s)."""

    number: int
    source: str
    outcome: str
    target: str | None
    t: float | None

    def text(self) -> str:
        when = f" at {self.t:.2f} s" if self.t is not None else ""
        return f"{self.number}. {self.source} --{self.outcome}--> {self.target or '(no arc)'}{when}"


@dataclass
class GraphDrawing:
    """A task's graph: ``path`` (PNG) or None with ``missing``; ``steps`` in run order."""

    task: str
    steps: list[Step] = field(default_factory=list)
    path: Path | None = None
    missing: str | None = None


def run_path(task_plan: dict[str, Any], task: dict[str, Any]) -> list[Step]:
    """The arcs a task took, in run order (module docstring)."""
    arcs = {(a["source"], a["outcome"]): a["target"] for a in task_plan.get("arcs", [])}
    start = next((p["name"] for p in task_plan.get("phases", []) if p.get("kind") == "start"),
                 "start")
    visits = task.get("phases") or []
    steps: list[Step] = []
    if visits:
        begin = next(((s, o) for (s, o), t in arcs.items()
                      if s == start and t == visits[0]["phase"]), (start, "begin"))
        steps.append(Step(1, start, begin[1], visits[0]["phase"], visits[0].get("t_start")))
    for i, visit in enumerate(visits):
        outcome = visit.get("outcome")
        if not outcome:
            break  # the task ended inside this phase (time limit, fall, interruption)
        target = arcs.get((visit["phase"], outcome))
        steps.append(Step(len(steps) + 1, visit["phase"], outcome, target, visit.get("t_end")))
    return steps


def draw_task_graph(run: RunData, task: dict[str, Any], out_dir: Path) -> GraphDrawing:
    """Draw one task's graph with its path into ``out_dir/graph-<task>.png``."""
    from csgc.graph.export import GraphvizNotFoundError, GraphvizRenderError, render, to_dot
    from csgc.plan import TaskPlan

    drawing = GraphDrawing(task["name"])
    task_plan = run.task_plan(task["name"])
    if task_plan is None:
        drawing.missing = "the run's plan is not available (no plan.json, task file not found)"
        return drawing
    drawing.steps = run_path(task_plan, task)
    visited = {s.source for s in drawing.steps} | {s.target for s in drawing.steps if s.target}
    taken: dict[tuple[str, str, str], list[int]] = {}
    for s in drawing.steps:
        if s.target is not None:
            taken.setdefault((s.source, s.target, s.outcome), []).append(s.number)
    try:
        graph = TaskPlan.model_validate(task_plan).graph()
        png = render(to_dot(graph, visited=visited, taken=taken), "png")
    except GraphvizNotFoundError:
        drawing.missing = "Graphviz 'dot' is not installed: the path is given as text"
        return drawing
    except (GraphvizRenderError, ValueError) as exc:
        drawing.missing = f"the graph could not be drawn ({exc})"
        return drawing
    out_dir.mkdir(parents=True, exist_ok=True)
    safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in task["name"])
    drawing.path = out_dir / f"graph-{safe}.png"
    drawing.path.write_bytes(png)
    return drawing
