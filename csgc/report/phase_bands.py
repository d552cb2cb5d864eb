"""The phase bands of a run: one band per task in run order, each on its own time axis,
a bar per phase visit coloured by the Manipulation Strategy that ran it.

Drawn for ``phases.png`` (:mod:`csgc.runtime.plots`) and the report's timeline
(:mod:`csgc.report.figures`): the same figure in both. Each band spans its task, from
its start to its end (sim time, s); the legend names the strategies; a phase's name is
written on its bar when it fits. Visits of 0 s draw nothing; a task none of whose phases
lasted is a band with its reason written in it, never an empty row.
"""

from __future__ import annotations

from typing import Any

OTHER = "(no strategy)"
"""The legend's name for a phase no strategy is known for."""


def strategies_of(run) -> dict[tuple[str, str], str]:
    """(task, phase) -> the strategy that ran it (events, else the plan)."""
    out: dict[tuple[str, str], str] = {}
    for task in (run.plan or {}).get("tasks", []):
        for p in task.get("phases", []):
            if p.get("strategy"):
                out[(task["name"], p["name"])] = p["strategy"]
    for e in run.events_of("phase_entered"):
        if e.get("strategy"):
            out[(e.get("task"), e.get("phase"))] = e["strategy"]
    return out


def task_span(run, task: dict[str, Any]) -> tuple[float, float]:
    """The task's start and end (sim time s): its phase visits, else its events."""
    times = [float(x) for p in task.get("phases") or [] for x in (p.get("t_start"), p.get("t_end"))
             if x is not None]
    times += [float(e["t"]) for e in run.events if e.get("task") == task["name"]
              and e.get("type") in ("task_started", "task_finished")]
    if not times:
        t = float(run.summary.get("sim_time_s") or 0.0)
        return t, t
    return min(times), max(times)


def _visits(task: dict[str, Any], t_end: float) -> list[tuple[str, float, float, str | None]]:
    """(phase, t0, t1, outcome) of the task's visits that lasted (t1 > t0)."""
    out = []
    for p in task.get("phases") or []:
        if p.get("t_start") is None:
            continue
        t0 = float(p["t_start"])
        t1 = float(p["t_end"]) if p.get("t_end") is not None else t_end
        if t1 > t0:
            out.append((str(p["phase"]), t0, t1, p.get("outcome")))
    return out


def _colours(names: list[str]) -> dict[str, Any]:
    import matplotlib

    cmap = matplotlib.colormaps["tab10" if len(names) <= 10 else "tab20"]
    out = {n: cmap(i % cmap.N) for i, n in enumerate(n for n in names if n != OTHER)}
    out[OTHER] = (0.75, 0.75, 0.75, 1.0)
    return out


def _label_fits(text: str, width_in: float, fontsize: float) -> bool:
    """Whether ``text`` at ``fontsize`` pt fits in ``width_in`` inches (mean glyph width
    0.55 em, a little padding)."""
    return len(text) * 0.55 * fontsize / 72.0 + 0.06 <= width_in


def status(task: dict[str, Any]) -> str:
    """``ok`` or ``FAILED``: the robot's verdict on the task."""
    return "ok" if task.get("success") else "FAILED"


def phase_bands(plt, run, strategies: dict[tuple[str, str], str] | None = None) -> Any:
    """The figure (matplotlib, not saved) of ``run``'s phase bands; ``strategies``:
    (task, phase) -> strategy name, by default :func:`strategies_of` the run."""
    strategies = strategies_of(run) if strategies is None else strategies
    tasks = run.tasks
    n = max(1, len(tasks))
    fig_w, axis_w = 11.0, 8.6
    used: list[str] = []
    for task in tasks:  # every strategy first: one colour per strategy in every band
        for phase, _, _, _ in _visits(task, task_span(run, task)[1]):
            strategy = strategies.get((task["name"], phase), OTHER)
            if strategy not in used:
                used.append(strategy)
    colours = _colours(used)
    ncol = max(1, min(7, len(used)))
    top_in = 0.1 + (0.17 * (1 + -(-len(used) // ncol)) if used else 0.2)
    fig_h = 0.95 * n + 0.45 + top_in
    fig, axes = plt.subplots(n, 1, figsize=(fig_w, fig_h), squeeze=False)
    for ax, task in zip(axes[:, 0], tasks):
        t0, t1 = task_span(run, task)
        visits = _visits(task, t1)
        span = max(t1 - t0, 1e-6)
        for phase, a, b, outcome in visits:
            strategy = strategies.get((task["name"], phase), OTHER)
            ax.barh(0, b - a, left=a, height=0.8, color=colours[strategy], edgecolor="white",
                    linewidth=0.5)
            label = phase.split("/")[-1]
            if _label_fits(label, (b - a) / span * axis_w, 7):
                ax.text((a + b) / 2, 0, label, ha="center", va="center", fontsize=7,
                        color="black", clip_on=True)
        ax.set_xlim(t0, t0 + span)
        if not visits:
            ax.text(0.5, 0.5, f"no phase lasted: {task.get('reason', '')} (at {t0:.1f} s)",
                    ha="center", va="center", transform=ax.transAxes, fontsize=8)
            ax.set_xticks([])
        ax.set_ylim(-0.5, 0.5)
        ax.set_yticks([])
        ax.set_title(f"{task['name']}  ({status(task)}, {len(task.get('phases') or [])} phase "
                     f"visits, {t1 - t0:.1f} s)", fontsize=9, loc="left", pad=3)
        ax.tick_params(axis="x", labelsize=7, pad=1)
        ax.grid(axis="x", alpha=0.3)
    if not tasks:
        axes[0, 0].text(0.5, 0.5, "no task ran", ha="center", va="center",
                        transform=axes[0, 0].transAxes)
        axes[0, 0].set_axis_off()
    axes[-1, 0].set_xlabel("sim time (s)", fontsize=8)
    if used:
        handles = [plt.Rectangle((0, 0), 1, 1, color=colours[s]) for s in used]
        fig.legend(handles, used, title="Manipulation Strategy", ncol=ncol, fontsize=8,
                   title_fontsize=8, loc="upper center", frameon=False,
                   bbox_to_anchor=(0.5, 1 - 0.22 / fig_h), borderaxespad=0.0)
    fig.suptitle(f"phases — {run.summary.get('file', '')}", fontsize=10, x=0.01, ha="left",
                 y=0.995)
    fig.tight_layout(rect=(0, 0, 1, 1 - top_in / fig_h))
    return fig


# ------------------------------------------------------------------------------ forces
