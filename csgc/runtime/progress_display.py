"""The progress display of ``csgc run``: a rich progress bar, or JSON lines for machines.

The bar shows the task count, the current task and phase, sim time and the real-time
factor. ``--json`` prints ``{"type": "progress", ...}`` lines (about once a second of
wall time) and a final ``{"type": "summary", ...}`` line on stdout.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any


class _Display:
    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def update(self, progress) -> None: ...

    def close(self) -> None: ...

    def finish(self, summary: dict[str, Any], out_dir: Path) -> None: ...


class JsonLinesProgress(_Display):
    """Progress and summary as JSON lines on stdout."""

    def __init__(self, period_s: float = 1.0) -> None:
        self.period_s = period_s
        self._last = 0.0

    def update(self, p) -> None:
        now = time.monotonic()
        if now - self._last < self.period_s:
            return
        self._last = now
        sys.stdout.write(json.dumps({
            "type": "progress", "task": p.task, "task_index": p.task_index,
            "n_tasks": p.n_tasks, "phase": p.phase, "sim_time_s": round(p.sim_time_s, 3),
            "wall_time_s": round(p.wall_time_s, 3), "rtf": round(p.rtf, 2)}) + "\n")
        sys.stdout.flush()

    def finish(self, summary: dict[str, Any], out_dir: Path) -> None:
        sys.stdout.write(json.dumps({"type": "summary", "out_dir": str(out_dir), **summary})
                         + "\n")
        sys.stdout.flush()


class RichProgress(_Display):
    """A rich progress bar on stderr; a task table at the end."""

    def __init__(self, console) -> None:
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

        self.console = console
        self.bar = Progress(TextColumn("[bold]{task.fields[name]}"), BarColumn(),
                            MofNCompleteColumn(), TextColumn("{task.fields[info]}"),
                            console=console, transient=False, refresh_per_second=8)
        self._id = None
        self._last = 0.0

    def __enter__(self):
        self.bar.__enter__()
        return self

    def update(self, p) -> None:
        now = time.monotonic()
        if now - self._last < 0.1:
            return
        self._last = now
        if self._id is None:
            self._id = self.bar.add_task("run", total=p.n_tasks, name="", info="")
        info = f"{p.phase}  sim {p.sim_time_s:7.2f} s  {p.rtf:5.1f}x real time"
        self.bar.update(self._id, completed=p.task_index - 1, name=p.task, info=info)

    def close(self) -> None:
        self.bar.__exit__(None, None, None)

    def finish(self, summary: dict[str, Any], out_dir: Path) -> None:
        from rich.table import Table

        table = Table(title=f"run {out_dir}", title_justify="left")
        for col in ("task", "success", "objective (truth)", "phases", "estimates vs truth",
                    "reason"):
            table.add_column(col)
        for t in summary["tasks"]:
            rows = []
            for key, err in t.get("errors", {}).items():
                rel = f" ({100 * err['rel']:.2f}%)" if err.get("rel") is not None else ""
                rows.append(f"{key}: {_fmt(t['estimates'][key])} vs {_fmt(t['truth'][key])}{rel}")
            table.add_row(t["name"], "yes" if t["success"] else "NO",
                          _objective_text(t.get("objective_truth", {})), str(len(t["phases"])),
                          "\n".join(rows), t["reason"])
        self.console.print(table)
        rtf = summary.get("rtf") or 0.0
        self.console.print(f"sim {summary['sim_time_s']:.2f} s, wall {summary['wall_time_s']:.2f} s, "
                           f"{rtf:.1f}x real time; fell: {summary['fell']}"
                           + ("; INTERRUPTED" if summary["interrupted"] else ""), markup=False)
        if summary.get("skipped_tasks"):
            self.console.print("not run after the failure (--keep-going runs them): "
                               + ", ".join(summary["skipped_tasks"]), markup=False)


def _objective_text(check: dict[str, Any]) -> str:
    if "met" not in check:
        return "-"
    parts = []
    if "position_error_m" in check:
        parts.append(f"{100 * check['position_error_m']:.1f} cm")
    if "angle_error_deg" in check:
        parts.append(f"{check['angle_error_deg']:.1f} deg")
    return ("met" if check["met"] else "NOT met") + (" (" + ", ".join(parts) + ")" if parts else "")


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return str(v)


def make_progress(as_json: bool, console) -> _Display:
    return JsonLinesProgress() if as_json else RichProgress(console)
