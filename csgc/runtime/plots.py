"""Pictures of a run directory a person reads at a glance (``csgc plot``, after ``csgc run``).

``plot_run(run_dir)`` reads the run directory through :func:`csgc.report.rundir.load_run`
(summary, events, time series, plan) and writes PNG files into ``run_dir/plots/``
(matplotlib, Agg backend, no display):

- ``phases.png``: one band per task in run order, each on its own time axis (sim time s,
  from the task's start to its end), a bar per phase visit coloured by the Manipulation
  Strategy that ran it (the legend names the strategies), the phase's name on the bar
  when it fits. Visits of 0 s draw nothing; a task none of whose phases lasted is a band
  with its reason written in it, never an empty row.
- ``forces-<task>.png``: per task, the wrist (hands) and ankle (feet) force magnitudes
  (N, the F/T sensors' force norm) over the task, each phase boundary a vertical line
  with the phase's name at the top.
- ``estimates-<task>.png``: per task with estimates that matter
  (:func:`csgc.report.key_estimates.key_estimates`), one panel per estimate: its value
  over time (the estimator's running output dotted until it is first published) against
  its truth (dashed), the final value and the error in the title. Standard errors and
  sample counts stay in ``summary.json``.

Task names go into file names as they are, with characters other than letters, digits,
``-`` and ``_`` replaced by ``_``.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Callable

import numpy as np

from csgc.report.phase_bands import status, task_span

PHASES_FILE = "phases.png"
FORCES_PREFIX = "forces-"
ESTIMATES_PREFIX = "estimates-"
_DPI = 110


def task_file_part(name: str) -> str:
    """A task name as it goes into a plot's file name."""
    return re.sub(r"[^A-Za-z0-9_-]", "_", name) or "_"


def plot_run(run_dir: str | Path,
             on_figure: Callable[[Path, Any], None] | None = None) -> list[Path]:
    """Write the run's plots into ``run_dir/plots``; returns the files written.

    ``on_figure(path, figure)`` sees each matplotlib figure just before it is saved to
    ``path`` (its panels, titles and texts, e.g. for tests).

    Raises :class:`csgc.report.rundir.RunDirError` if ``run_dir`` has no readable summary.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from csgc.report.rundir import load_run

    run = load_run(run_dir)
    out = Path(run_dir) / "plots"
    out.mkdir(exist_ok=True)
    from csgc.report.phase_bands import phase_bands

    figures = [(out / PHASES_FILE, phase_bands(plt, run))]
    for task in run.tasks:
        fig = _forces(plt, run, task)
        if fig is not None:
            figures.append((out / f"{FORCES_PREFIX}{task_file_part(task['name'])}.png", fig))
    from csgc.report.key_estimates import key_estimates

    chosen = key_estimates(run.series, run.summary)
    for task in run.tasks:
        items = [e for e in chosen.get(task["name"], []) if len(e.history)]
        if items:
            figures.append((out / f"{ESTIMATES_PREFIX}{task_file_part(task['name'])}.png",
                            _estimates(plt, run, task, items)))
    written = []
    for path, fig in figures:
        if on_figure is not None:
            on_figure(path, fig)
        fig.savefig(path, dpi=_DPI)
        plt.close(fig)
        written.append(path)
    return written


# ------------------------------------------------------------------------------ helpers
# ------------------------------------------------------------------------------ phases
def _window(s: np.ndarray, t0: float, t1: float) -> np.ndarray:
    return s[(s[:, 0] >= t0) & (s[:, 0] <= t1)]


def _boundaries(run, task: dict[str, Any], t0: float, t1: float) -> list[tuple[float, str]]:
    out = []
    for p in task.get("phases") or []:
        if p.get("t_start") is not None and t0 <= float(p["t_start"]) <= t1:
            out.append((float(p["t_start"]), str(p["phase"]).split("/")[-1]))
    return out


def _mark_phases(ax, marks: list[tuple[float, str]], span: float, axis_w_in: float,
                 labels: bool) -> None:
    """Vertical lines at the phase boundaries; with ``labels``, each phase's name at the
    top, left out when it would overlap the previous label."""
    last_x = -np.inf
    min_gap = 0.16 / axis_w_in * span  # a rotated 7 pt label is about 0.12 in wide
    for t, name in marks:
        ax.axvline(t, color="0.45", lw=0.6, ls=":", zorder=1)
        if labels and t - last_x >= min_gap:
            ax.text(t, 1.0, " " + name, rotation=90, ha="center", va="bottom", fontsize=6.5,
                    transform=ax.get_xaxis_transform(), clip_on=False, color="0.25")
            last_x = t


def _forces(plt, run, task: dict[str, Any]) -> Any | None:
    t0, t1 = task_span(run, task)
    if t1 <= t0:
        return None
    panels = (("wrist |force| (N)", ("left_hand", "right_hand")),
              ("ankle |force| (N)", ("left_foot", "right_foot")))
    if not any(f"wrench_{k}" in run.series for _, keys in panels for k in keys):
        return None
    marks = _boundaries(run, task, t0, t1)
    label_h = max([len(n) for _, n in marks] or [4]) * 0.55 * 6.5 / 72 + 0.15
    fig, axes = plt.subplots(2, 1, figsize=(11, 5.2 + label_h), sharex=True)
    for row, (ax, (ylabel, keys)) in enumerate(zip(axes, panels)):
        for key in keys:
            s = run.series.get(f"wrench_{key}")
            if s is None or len(s) == 0:
                continue
            w = _window(s, t0, t1)
            ax.plot(w[:, 0], np.linalg.norm(w[:, 1:4], axis=1), lw=0.8,
                    label=key.replace("_", " "))
        _mark_phases(ax, marks, t1 - t0, 9.4, labels=row == 0)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.legend(loc="upper right", fontsize=7)
        ax.grid(alpha=0.25)
    axes[-1].set_xlim(t0, t1)
    axes[-1].set_xlabel("sim time (s)", fontsize=8)
    fig.suptitle(f"forces — {task['name']} ({status(task)})", fontsize=10, x=0.01,
                 ha="left")
    fig.tight_layout()
    return fig


# ------------------------------------------------------------------------------ estimates
def _fmt(v: float) -> str:
    return f"{v:.4g}"


def _estimates(plt, run, task: dict[str, Any], items) -> Any:
    t0, t1 = task_span(run, task)
    marks = _boundaries(run, task, t0, t1)
    fig, axes = plt.subplots(len(items), 1, figsize=(11, 2.3 * len(items) + 0.8),
                             squeeze=False, sharex=True)
    for ax, est in zip(axes[:, 0], items):
        h = est.history
        if est.live_until is not None:
            live, pub = h[h[:, 0] < est.live_until], h[h[:, 0] >= est.live_until]
        else:
            live, pub = h, h[:0]
        if len(live):
            ax.plot(live[:, 0], live[:, 1], lw=0.9, ls=":", color="C0",
                    label="estimator output (not yet published)")
        if len(pub):
            ax.plot(pub[:, 0], pub[:, 1], lw=1.2, color="C0", label="estimate")
        title = f"{est.key}: {_fmt(float(h[-1, 1]))}"
        if est.truth is not None:
            ax.axhline(est.truth, color="black", ls="--", lw=0.9, label="truth")
            err = float(h[-1, 1]) - est.truth
            rel = f", {100 * abs(err) / abs(est.truth):.1f}%" if est.truth else ""
            title += f" vs truth {_fmt(est.truth)} (error {err:+.3g}{rel})"
        _mark_phases(ax, marks, max(t1 - t0, 1e-6), 9.4, labels=False)
        ax.set_title(title, fontsize=9, loc="left")
        ax.set_ylabel(est.key, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.legend(loc="best", fontsize=7)
        ax.grid(alpha=0.25)
    if t1 > t0:
        axes[-1, 0].set_xlim(t0, t1)
    axes[-1, 0].set_xlabel("sim time (s); dotted lines: phase boundaries", fontsize=8)
    fig.suptitle(f"estimates vs truth — {task['name']} ({status(task)})", fontsize=10,
                 x=0.01, ha="left")
    fig.tight_layout()
    return fig
