"""Pictures of a run directory: phase timeline, hand forces, estimates against truth.

``plot_run(run_dir)`` reads ``events.jsonl``, ``timeseries.npz`` and ``summary.json``
and writes PNG files into ``run_dir/plots/`` (matplotlib, Agg backend, no display):

- ``phases.png``: one row per task, a bar per phase visit, labelled with its outcome;
- ``forces.png``: wrist and ankle force magnitudes (N) with the phase changes;
- ``estimates.png``: every published numeric estimate over time, its truth dashed.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np


def _load(run_dir: Path):
    summary = json.loads((run_dir / "summary.json").read_text())
    events = [json.loads(line) for line in (run_dir / "events.jsonl").read_text().splitlines()
              if line.strip()]
    series = dict(np.load(run_dir / "timeseries.npz")) if (run_dir / "timeseries.npz").exists() \
        else {}
    return summary, events, series


def plot_run(run_dir: str | Path) -> list[Path]:
    """Write the run's plots; returns the files written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    run_dir = Path(run_dir)
    summary, events, series = _load(run_dir)
    out = run_dir / "plots"
    out.mkdir(exist_ok=True)
    written = [_phases(plt, summary, out), _forces(plt, events, series, out)]
    est = _estimates(plt, summary, series, out)
    if est:
        written.append(est)
    return written


def _phases(plt, summary, out: Path) -> Path:
    tasks = summary["tasks"]
    fig, ax = plt.subplots(figsize=(11, 1.2 + 0.7 * max(1, len(tasks))))
    cmap = plt.get_cmap("tab20")
    names: dict[str, int] = {}
    for row, task in enumerate(tasks):
        for p in task["phases"]:
            t0, t1 = p["t_start"], p["t_end"] if p["t_end"] is not None else p["t_start"]
            c = cmap(names.setdefault(p["phase"].split("/")[-1], len(names)) % 20)
            ax.barh(row, t1 - t0, left=t0, color=c, edgecolor="black", linewidth=0.4)
            if t1 - t0 > 0.02 * max(summary["sim_time_s"], 1e-9):
                ax.text((t0 + t1) / 2, row, p["phase"].split("/")[-1], ha="center",
                        va="center", fontsize=6, rotation=90 if t1 - t0 < 3 else 0)
    ax.set_yticks(range(len(tasks)))
    ax.set_yticklabels([f"{t['name']} ({'ok' if t['success'] else 'FAILED'})" for t in tasks])
    ax.set_xlabel("sim time (s)")
    ax.set_title(f"phases — {summary['file']}")
    ax.invert_yaxis()
    fig.tight_layout()
    path = out / "phases.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _forces(plt, events, series, out: Path) -> Path:
    fig, (ax_h, ax_f) = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
    for key, ax in (("wrench_left_hand", ax_h), ("wrench_right_hand", ax_h),
                    ("wrench_left_foot", ax_f), ("wrench_right_foot", ax_f)):
        if key in series:
            s = series[key]
            ax.plot(s[:, 0], np.linalg.norm(s[:, 1:4], axis=1), lw=0.8,
                    label=key.replace("wrench_", ""))
    for e in events:
        if e["type"] == "phase_entered":
            for ax in (ax_h, ax_f):
                ax.axvline(e["t"], color="grey", lw=0.4, ls=":")
    ax_h.set_ylabel("|force| at wrist (N)")
    ax_f.set_ylabel("|force| at ankle (N)")
    ax_f.set_xlabel("sim time (s)")
    for ax in (ax_h, ax_f):
        ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    path = out / "forces.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _estimates(plt, summary, series, out: Path) -> Path | None:
    keys = sorted(k for k in series if k.startswith("estimate/"))
    if not keys:
        return None
    fig, axes = plt.subplots(len(keys), 1, figsize=(11, 2.2 * len(keys)), squeeze=False)
    truths = {t["name"]: t.get("truth", {}) for t in summary["tasks"]}
    for ax, key in zip(axes[:, 0], keys):
        _, task, name = key.split("/", 2)
        s = series[key]
        ax.plot(s[:, 0], s[:, 1], lw=1.0, label=f"estimate {name}")
        truth = truths.get(task, {}).get(name)
        if isinstance(truth, (int, float)) and not isinstance(truth, bool):
            ax.axhline(truth, color="black", ls="--", lw=0.8, label="truth")
        ax.set_ylabel(name, fontsize=8)
        ax.set_title(task, fontsize=8, loc="left")
        ax.legend(loc="lower right", fontsize=7)
    axes[-1, 0].set_xlabel("sim time (s)")
    fig.tight_layout()
    path = out / "estimates.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
