"""Reading a run directory (docs/architecture.md, "The run directory") for the report.

:func:`load_run` reads ``summary.json`` (required), ``events.jsonl``, the time series
(:func:`csgc.runtime.timeseries.read_timeseries`)
and the plan the run executed: ``plan.json`` when the run wrote it, else the task file
named in the summary compiled again (relative to the working directory, then to the run
directory's parent), else none (the report then leaves the graphs out and guesses each
object's kind from its truth keys). Every part but the summary may be missing or cut
short (an interrupted run): what cannot be read is listed in :attr:`RunData.notes`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np


class RunDirError(ValueError):
    """The path is not a readable run directory (the message says why)."""


@dataclass
class RunData:
    """What a run directory holds.

    Attributes:
        path: the run directory.
        summary: ``summary.json``.
        events: the events of ``events.jsonl`` in file order (sim time ``t`` in s).
        series: the time series by name (rows ``[t, values...]``).
        plan: the compiled plan as a JSON dict (``Plan.to_json_dict``) or None.
        plan_source: where the plan came from (``plan.json``, a task file, or None).
        notes: what could not be read, for the report's reader.
    """

    path: Path
    summary: dict[str, Any]
    events: list[dict[str, Any]] = field(default_factory=list)
    series: dict[str, np.ndarray] = field(default_factory=dict)
    plan: dict[str, Any] | None = None
    plan_source: str | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def tasks(self) -> list[dict[str, Any]]:
        """The summary's tasks in run order."""
        return list(self.summary.get("tasks") or [])

    def object_kind(self, name: str) -> str | None:
        """The kind (the task file's ``kind:``) of object ``name``."""
        if self.plan is not None:
            obj = (self.plan.get("objects") or {}).get(name)
            if isinstance(obj, dict) and obj.get("kind"):
                return str(obj["kind"])
        for task in self.tasks:  # no plan: guess from the truth keys each kind reports
            if task.get("object") == name:
                return _kind_from_truth(task.get("truth") or {})
        return None

    def task_plan(self, name: str) -> dict[str, Any] | None:
        """The compiled task ``name`` (phases, arcs) from the plan, or None."""
        for task in (self.plan or {}).get("tasks", []):
            if task.get("name") == name:
                return task
        return None

    def events_of(self, type_: str, task: str | None = None) -> list[dict[str, Any]]:
        """Events of one type (optionally of one task) in run order."""
        return [e for e in self.events if e.get("type") == type_
                and (task is None or e.get("task") == task)]


def _kind_from_truth(truth: dict[str, Any]) -> str | None:
    from csgc.object_kinds import kind_from_truth

    return kind_from_truth(truth)


def load_run(path: str | Path) -> RunData:
    """Read the run directory ``path``; :class:`RunDirError` if it has no readable summary."""
    run_dir = Path(path)
    if not run_dir.is_dir():
        raise RunDirError(f"{run_dir} is not a directory")
    summary_path = run_dir / "summary.json"
    if not summary_path.is_file():
        raise RunDirError(f"{run_dir} is not a run directory (no summary.json)")
    try:
        summary = json.loads(summary_path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise RunDirError(f"{summary_path} cannot be read: {exc}") from None
    if not isinstance(summary, dict) or not isinstance(summary.get("tasks", []), list):
        raise RunDirError(f"{summary_path} is not a csgc run summary (no task list)")
    run = RunData(path=run_dir, summary=summary)
    run.events = _read_events(run_dir / "events.jsonl", run.notes)
    run.series = _read_series(run_dir, run.notes)
    run.plan, run.plan_source = _read_plan(run_dir, summary, run.notes)
    return run


def _read_events(path: Path, notes: list[str]) -> list[dict[str, Any]]:
    if not path.is_file():
        notes.append("no events.jsonl")
        return []
    events, bad = [], 0
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            bad += 1  # a line cut short by a killed run
            continue
        if isinstance(record, dict):
            events.append(record)
    if bad:
        notes.append(f"events.jsonl: {bad} unreadable line(s) skipped")
    return events


def _read_series(run_dir: Path, notes: list[str]) -> dict[str, np.ndarray]:
    from csgc.runtime.timeseries import TimeseriesReadError, read_timeseries

    try:
        return read_timeseries(run_dir, notes=notes)
    except TimeseriesReadError as exc:  # a damaged file leaves the plots out
        notes.append(str(exc))
        return {}


def _read_plan(run_dir: Path, summary: dict[str, Any],
               notes: list[str]) -> tuple[dict[str, Any] | None, str | None]:
    plan_path = run_dir / "plan.json"
    if plan_path.is_file():
        try:
            return json.loads(plan_path.read_text(encoding="utf-8")), "plan.json"
        except (OSError, json.JSONDecodeError) as exc:
            notes.append(f"plan.json cannot be read ({exc})")
    source = summary.get("file")
    if source:
        for candidate in (Path(source), run_dir.parent / source):
            if candidate.is_file():
                try:
                    from csgc.compiler import compile_file

                    plan = compile_file(candidate)
                    notes.append(f"no plan.json: the graphs are {candidate} compiled again "
                                 "(without the run's --set overrides, if it had any)")
                    return plan.to_json_dict(), str(candidate)
                except Exception as exc:  # noqa: BLE001 - then the report has no graphs
                    notes.append(f"no plan.json and {candidate} does not compile ({exc})")
                    return None, None
    notes.append("no plan.json and the task file is not found: graphs left out")
    return None, None
