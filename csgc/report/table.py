"""Table I of the paper next to the run's estimates and the simulator's truth.

Rows of :data:`PAPER_TABLE` are matched to the run's tasks by object kind and order:
"Cart Res. Force (Task 1)" is the estimate of the first task whose object is a cart,
"(Task 5)" that of the second one, the basket rows belong to the first basket task. A
paper row whose task the plan does not have is left out (a cart-push run shows only its
cart rows); one whose task the plan has but the run did not reach is shown as not run.

Errors: ``error_pct = 100 (estimate - truth) / truth`` for scalars (signed), and for a
vector the norm of the difference (``error_abs``, the estimate's unit) and that norm in
% of the truth's norm. The truth of each estimate is the one ``summary.json`` gives
(taken by the runner when the estimate was published, see
:class:`csgc.runtime.evaluation.EstimateTruth`).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from csgc.report.rundir import RunData


@dataclass(frozen=True)
class PaperRow:
    """One row of the paper's Table I: the ``order``-th task on a ``kind`` object."""

    label: str
    kind: str
    order: int
    key: str
    paper: float | tuple[float, ...]
    paper_truth: float | None = None


#: Table I of Nozawa et al. (paper.md Sec. VI); the basket's true mass was 7.7 kg.
PAPER_TABLE: tuple[PaperRow, ...] = (
    PaperRow("Cart Res. Force (Task 1)", "cart", 0, "resistance_force_n", 7.498),
    PaperRow("Cart Res. Moment (Task 1)", "cart", 0, "resistance_moment_nm", 0.790),
    PaperRow("Basket Mass (Task 2)", "basket", 0, "mass_kg", 7.637, paper_truth=7.7),
    PaperRow("Basket COM, root-link frame (Task 2)", "basket", 0, "com_root_m",
             (0.3250, 0.003875, 0.1007)),
    PaperRow("Cart Res. Force (Task 5)", "cart", 1, "resistance_force_n", 11.565),
    PaperRow("Cart Res. Moment (Task 5)", "cart", 1, "resistance_moment_nm", 8.859),
)

#: Published keys that describe another estimate (its uncertainty, sample counts...):
#: not rows of their own.
_AUXILIARY_SUFFIXES = ("_se_n", "_se_nm", "_std_kg", "_std_m", "_samples", "_model")

_UNITS = (("_kgm2", "kg m²"), ("_nm", "N m"), ("_n", "N"), ("_kg", "kg"), ("_deg", "deg"),
          ("_s", "s"), ("_m", "m"))


def unit_of(key: str) -> str:
    """The unit an estimate key names by its suffix (``resistance_force_n`` -> ``N``)."""
    for suffix, unit in _UNITS:
        if key.endswith(suffix):
            return unit
    return ""


@dataclass
class Row:
    """One compared estimate. Values are in :attr:`unit`; None where there is none."""

    label: str
    task: str | None
    key: str
    unit: str
    estimate: Any = None
    truth: Any = None
    error_pct: float | None = None
    error_abs: float | None = None
    paper: Any = None
    paper_truth: float | None = None
    paper_error_pct: float | None = None
    truth_t_s: float | None = None
    status: str = "ok"  # ok | no estimate | no truth | not run

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def _numeric(value: Any) -> np.ndarray | None:
    if value is None or isinstance(value, (str, bool, dict)):
        return None
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return None
    return arr if np.all(np.isfinite(arr)) else None


def compare(estimate: Any, truth: Any) -> tuple[float | None, float | None]:
    """(error in %, absolute error) of an estimate against its truth (module docstring)."""
    e, t = _numeric(estimate), _numeric(truth)
    if e is None or t is None or e.shape != t.shape:
        return None, None
    if e.ndim == 0:
        diff = float(e - t)
        return (100.0 * diff / float(t) if abs(float(t)) > 1e-12 else None), abs(diff)
    diff = float(np.linalg.norm(e - t))
    norm = float(np.linalg.norm(t))
    return (100.0 * diff / norm if norm > 1e-12 else None), diff


def _tasks_by_kind(run: RunData) -> dict[str, list[str]]:
    """Task names per object kind in plan order (the run's order when there is no plan)."""
    out: dict[str, list[str]] = {}
    if run.plan is not None:
        for task in run.plan.get("tasks", []):
            kind = run.object_kind(task.get("object", ""))
            if kind:
                out.setdefault(kind, []).append(task["name"])
        return out
    for task in run.tasks:
        kind = run.object_kind(task.get("object", ""))
        if kind:
            out.setdefault(kind, []).append(task["name"])
    return out


def _row_for(run: RunData, label: str, task: dict[str, Any] | None, task_name: str,
             key: str) -> Row:
    row = Row(label=label, task=task_name, key=key, unit=unit_of(key))
    if task is None:
        row.status = "not run"
        return row
    estimates, truth = task.get("estimates") or {}, task.get("truth") or {}
    row.estimate = estimates.get(key)
    row.truth = truth.get(key)
    row.truth_t_s = (task.get("truth_t_s") or {}).get(key)
    row.error_pct, row.error_abs = compare(row.estimate, row.truth)
    if row.estimate is None:
        row.status = "no estimate"
    elif row.truth is None:
        row.status = "no truth"
    return row


def paper_rows(run: RunData) -> list[Row]:
    """Table I: the paper's rows matched to this run's tasks (module docstring)."""
    by_kind = _tasks_by_kind(run)
    ran = {t["name"]: t for t in run.tasks}
    rows = []
    for p in PAPER_TABLE:
        names = by_kind.get(p.kind, [])
        if p.order >= len(names):
            continue
        name = names[p.order]
        row = _row_for(run, p.label, ran.get(name), name, p.key)
        row.paper = list(p.paper) if isinstance(p.paper, tuple) else p.paper
        row.paper_truth = p.paper_truth
        if p.paper_truth is not None:
            row.paper_error_pct, _ = compare(p.paper, p.paper_truth)
        rows.append(row)
    return rows


def other_rows(run: RunData, exclude: list[Row]) -> list[Row]:
    """Every other estimate of the run that has a truth, task by task in run order."""
    taken = {(r.task, r.key) for r in exclude}
    rows = []
    for task in run.tasks:
        estimates, truth = task.get("estimates") or {}, task.get("truth") or {}
        for key, value in estimates.items():
            if (task["name"], key) in taken or key.endswith(_AUXILIARY_SUFFIXES):
                continue
            if _numeric(value) is None or _numeric(truth.get(key)) is None:
                continue
            rows.append(_row_for(run, key, task, task["name"], key))
    return rows


def untested_estimates(run: RunData) -> dict[str, list[str]]:
    """Per task, the numeric estimates that have no truth in the simulator."""
    out = {}
    for task in run.tasks:
        estimates, truth = task.get("estimates") or {}, task.get("truth") or {}
        keys = [k for k, v in estimates.items() if _numeric(v) is not None
                and not k.endswith(_AUXILIARY_SUFFIXES) and _numeric(truth.get(k)) is None]
        if keys:
            out[task["name"]] = keys
    return out


def grasp_rows(run: RunData) -> list[dict[str, Any]]:
    """Every grasp classification (label, distances) next to the simulator's grasp.

    The simulator welds a hand to an object only while its fingers enclose the handle
    (``sim_grasp`` events, weld-on / weld-off): a hand is truly holding at the
    classification time if its last such event before then was a weld-on. ``agrees``:
    the classifier said ``success`` exactly when the hand was truly holding.
    """
    out = []
    for ev in run.events:
        if ev.get("type") != "estimate" or not isinstance(ev.get("grasp_state"), dict):
            continue
        distances = ev.get("grasp_distances") or {}
        for hand, label in ev["grasp_state"].items():
            held = _held_at(run, hand, float(ev["t"]))
            out.append({
                "task": ev.get("task"), "phase": ev.get("phase"), "t": float(ev["t"]),
                "hand": hand, "label": label, "distances_rad": distances.get(hand, {}),
                "sim_holding": held,
                "agrees": None if held is None else (label == "success") == held,
            })
    return out


def _held_at(run: RunData, hand: str, t: float) -> bool | None:
    state = None
    for ev in run.events:
        if ev.get("type") != "sim_grasp" or ev.get("hand") != hand:
            continue
        if float(ev.get("t", math.inf)) > t + 1e-9:
            break
        state = ev.get("event") == "weld-on"
    if state is None and any(e.get("type") == "sim_grasp" for e in run.events):
        return False  # the simulator logs its welds; none for this hand yet
    return state
