"""The report's figures (PNG, matplotlib Agg): the phase timeline and Fig. 9 of the paper.

Each function takes a :class:`~csgc.report.rundir.RunData` and an output path and
returns a :class:`Figure`: the file written, or ``path = None`` and a ``missing`` line
saying why there is nothing to draw (a run without a basket has no rising plot).

- :func:`phase_timeline`: the run's phase bands (``phases.png``), one band per task in
  run order, each on its own time axis, a bar per phase visit coloured by its strategy;
- :func:`rising_figure` (Fig. 9 alpha): the lifting force the hands feel and the OE
  reaction force ``W - L`` (N) of each basket lift, with the detected rising instant;
- :func:`tumbling_figure` (Fig. 9 beta): the shelf inclination estimated from the hands
  (deg) against the detector's threshold, the true tilt, and the tumbling instant;
- :func:`grasp_figure` (Fig. 9 gamma/delta): the door's first failed and first
  successful grasp: the finger joint angles (rad) while the hand closed against the
  reference postures, and the classifier's distances to them.

Series names follow the run log: ``estimator/<task>/<estimator>/<key>`` (the live
output of the task's estimators), ``truth/<object>/<key>``, ``fingers_<hand>``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from csgc.report.rundir import RunData

#: Colours of the grasp references (also used for unknown labels in order).
LABEL_COLOURS = {"success": "#2a9d3f", "fail1": "#d62728", "fail2": "#ff7f0e"}
_PHASE_PALETTE = ("#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#edc948",
                  "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac", "#2f4b7c", "#d4a6c8")


@dataclass
class Figure:
    """A figure of the report: ``path`` written, or None and ``missing`` says why."""

    key: str
    title: str
    path: Path | None = None
    missing: str | None = None
    caption: str = ""


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: Path, laid_out: bool = False) -> Path:
    """Write ``fig`` to ``path`` and close it; ``laid_out``: the figure placed its
    panels and legend itself (no ``tight_layout`` over it)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if not laid_out:
        fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    _plt().close(fig)
    return path


def _series(run: RunData, name: str) -> np.ndarray | None:
    arr = run.series.get(name)
    if arr is None or arr.ndim != 2 or arr.shape[0] == 0 or arr.shape[1] < 2:
        return None
    return arr


def _window(arr: np.ndarray, t0: float, t1: float) -> np.ndarray:
    return arr[(arr[:, 0] >= t0) & (arr[:, 0] <= t1)]


def local_phase(name: str) -> str:
    """A phase's name inside its primitive (``dual-pivot/dbl-f1-manip`` -> ``dbl-f1-manip``)."""
    return name.split("/", 1)[1] if "/" in name else name


def _tasks_of_kind(run: RunData, kind: str) -> list[dict[str, Any]]:
    return [t for t in run.tasks if run.object_kind(t.get("object", "")) == kind]


# --- the phase timeline ----------------------------------------------------------------


def phase_timeline(run: RunData, path: Path) -> Figure:
    """The phase bands of :mod:`csgc.report.phase_bands` (the run's ``phases.png``)."""
    from csgc.report.phase_bands import phase_bands

    fig_info = Figure("timeline", "Phase timeline",
                      caption="One band per task in run order, each on its own time axis "
                              "(sim time); one bar per phase visit, coloured by the "
                              "Manipulation Strategy that ran it.")
    if not any(p.get("t_start") is not None for t in run.tasks for p in t.get("phases") or []):
        fig_info.missing = "no phase was entered in this run"
        return fig_info
    fig_info.path = _save(phase_bands(_plt(), run), path, laid_out=True)
    return fig_info


# --- Fig. 9 alpha: rising -------------------------------------------------------------------


def rising_figure(run: RunData, path: Path) -> Figure:
    """Fig. 9 (alpha): the basket's lifting force and OE reaction with the rising instant."""
    info = Figure("alpha", "Fig. 9 (α): rising of the basket",
                  caption="Lifting force L the hands apply upwards (estimated from the wrist "
                          "sensors) and the OE reaction force W − L, W the robot's estimate "
                          "of the weight; the vertical line is the instant rising was "
                          "detected (saturation of L).")
    panels = []
    for task in _tasks_of_kind(run, "basket"):
        base = f"estimator/{task['name']}/oe_reaction"
        lift = _series(run, f"{base}/lifting_force_n")
        rising = (task.get("estimates") or {}).get("rising_time_s")
        if lift is not None and rising is not None:
            panels.append((task, lift, _series(run, f"{base}/weight_n"), float(rising)))
    if not panels:
        info.missing = ("no basket lift with a logged lifting force and a detected rising in "
                        "this run")
        return info
    plt = _plt()
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 3.4), squeeze=False)
    for ax, (task, lift, weight, rising) in zip(axes[0], panels):
        start = next((float(p["t_start"]) for p in task.get("phases") or []
                      if local_phase(p["phase"]).endswith("->co")), rising - 3.0)
        w = _window(lift, start - 0.5, rising + 3.0)
        ax.plot(w[:, 0], w[:, 1], color="#1f77b4", label="lifting force L")
        if weight is not None:
            W = float(weight[-1, 1])
            ax.plot(w[:, 0], W - w[:, 1], color="#d62728", label="OE reaction W − L")
            ax.axhline(W, color="gray", lw=0.8, ls=":", label=f"W = {W:.1f} N")
        ax.axvline(rising, color="black", ls="--", lw=1.2)
        ax.annotate(f"rising detected\n{rising:.2f} s", (rising, ax.get_ylim()[1]),
                    xytext=(4, -4), textcoords="offset points", va="top", fontsize=8)
        ax.set_xlabel("sim time (s)")
        ax.set_ylabel("force (N)")
        ax.set_title(task["name"], fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="center left")
    info.path = _save(fig, path)
    return info


# --- Fig. 9 beta: tumbling ------------------------------------------------------------------


def _estimator_param(run: RunData, task: str, estimator: str, key: str) -> float | None:
    for ev in run.events_of("estimator_params", task):
        if ev.get("estimator") == estimator and key in (ev.get("params") or {}):
            return float(ev["params"][key])
    return None


def tumbling_figure(run: RunData, path: Path) -> Figure:
    """Fig. 9 (beta): the shelf's inclination against the tumbling threshold."""
    info = Figure("beta", "Fig. 9 (β): tumbling of the shelf",
                  caption="Inclination of the shelf estimated from the hands' orientations "
                          "(low-passed, the detector's input) against the detector's "
                          "threshold, the simulator's true tilt of the shelf, and the instant "
                          "tumbling was detected.")
    panels = []
    for task in _tasks_of_kind(run, "shelf"):
        incl = _series(run, f"estimator/{task['name']}/inclination/inclination_deg")
        t_tumble = (task.get("estimates") or {}).get("tumbling_time_s")
        if incl is not None and t_tumble is not None:
            panels.append((task, incl, float(t_tumble)))
    if not panels:
        info.missing = ("no shelf push with a logged inclination and a detected tumbling in "
                        "this run")
        return info
    plt = _plt()
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 3.4), squeeze=False)
    for ax, (task, incl, t_tumble) in zip(axes[0], panels):
        start = max((float(p["t_start"]) for p in task.get("phases") or []
                     if local_phase(p["phase"]) == "dbl-f-manip"
                     and float(p["t_start"]) <= t_tumble), default=t_tumble - 5.0)
        t0, t1 = start - 0.5, t_tumble + 1.0
        w = _window(incl, t0, t1)
        ax.plot(w[:, 0], w[:, 1], color="#d62728", label="estimated inclination")
        true_tilt = _series(run, f"truth/{task['object']}/tilt_deg")
        if true_tilt is not None:
            tw = _window(true_tilt, t0, t1)
            ax.plot(tw[:, 0], tw[:, 1], color="black", lw=1, ls="--", label="true tilt (sim)")
        threshold = _estimator_param(run, task["name"], "inclination", "threshold_deg")
        if threshold is not None:
            ax.axhline(threshold, color="#2a9d3f", lw=1.5, label=f"threshold {threshold:g}°")
        ax.axvline(t_tumble, color="gray", ls=":", lw=1.2)
        ax.annotate(f"tumbling\ndetected\n{t_tumble:.2f} s", (t_tumble, ax.get_ylim()[1]),
                    xytext=(4, -4), textcoords="offset points", va="top", fontsize=8)
        ax.set_xlabel("sim time (s)")
        ax.set_ylabel("inclination (deg)")
        ax.set_title(task["name"], fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    info.path = _save(fig, path)
    return info


# --- Fig. 9 gamma / delta: grasp classification ---------------------------------------------


def door_grasps(run: RunData) -> list[dict[str, Any]]:
    """The door's first failed and first successful grasp classification after it.

    Each is ``{"task", "t", "t_close", "hand", "label", "distances_rad", "q_rad",
    "references_rad"}`` from the ``grasp_classified`` events (from the ``estimate`` events
    when the run predates them: no finger angles or references then).
    """
    doors = {t["name"] for t in _tasks_of_kind(run, "door")}
    found = []
    for ev in run.events:
        if ev.get("task") not in doors:
            continue
        if ev.get("type") == "grasp_classified":
            for hand, h in (ev.get("hands") or {}).items():
                found.append({"task": ev["task"], "t": float(ev["t"]),
                              "t_close": ev.get("t_close"), "hand": hand,
                              "label": h.get("label"), "distances_rad": h.get("distances_rad") or {},
                              "q_rad": h.get("q_rad"), "references_rad": h.get("references_rad")})
    if not found:  # older runs: the estimate events carry the distances
        for ev in run.events:
            if ev.get("task") in doors and ev.get("type") == "estimate" and \
                    isinstance(ev.get("grasp_distances"), dict):
                for hand, d in ev["grasp_distances"].items():
                    found.append({"task": ev["task"], "t": float(ev["t"]), "t_close": None,
                                  "hand": hand, "label": (ev.get("grasp_state") or {}).get(hand),
                                  "distances_rad": d, "q_rad": None, "references_rad": None})
    failed = next((g for g in found if g["label"] != "success"), None)
    after = failed["t"] if failed else -np.inf
    success = next((g for g in found if g["label"] == "success" and g["t"] > after), None)
    return [g for g in (failed, success) if g is not None]


def grasp_figure(run: RunData, path: Path) -> Figure:
    """Fig. 9 (gamma)/(delta): finger angles against the references, and the distances."""
    info = Figure("gamma_delta", "Fig. 9 (γ)/(δ): grasp classification at the door",
                  caption="Top: the hand's joint angles while it closed on the knob (lines) "
                          "and the reference postures (dashed: success, fail1, fail2). "
                          "Bottom: the classifier's distance to each reference when it "
                          "decided; the nearest one (outlined) is the grasp state.")
    grasps = door_grasps(run)
    if not grasps:
        info.missing = "no door grasp was classified in this run"
        return info
    plt = _plt()
    with_q = any(g["references_rad"] for g in grasps)
    rows = 2 if with_q else 1
    fig, axes = plt.subplots(rows, len(grasps), figsize=(4.6 * len(grasps), 2.8 * rows + 0.4),
                             squeeze=False)
    letters = iter(("γ", "δ"))
    for col, g in enumerate(grasps):
        letter = next(letters) if len(grasps) == 2 else ("δ" if g["label"] == "success" else "γ")
        title = f"({letter}) {g['task']}, {g['hand']}: {g['label']} at {g['t']:.1f} s"
        if with_q:
            _finger_panel(run, axes[0][col], g)
            axes[0][col].set_title(title, fontsize=9)
        bar_ax = axes[rows - 1][col]
        _distance_panel(bar_ax, g)
        if not with_q:
            bar_ax.set_title(title, fontsize=9)
    info.path = _save(fig, path)
    return info


def _finger_panel(run: RunData, ax: Any, g: dict[str, Any]) -> None:
    fingers = _series(run, f"fingers_{g['hand']}")
    t_close = g["t_close"] if g["t_close"] is not None else g["t"] - 1.0
    if fingers is not None:
        w = _window(fingers, float(t_close) - 0.3, g["t"] + 0.3)
        for j in range(1, w.shape[1]):
            ax.plot(w[:, 0], w[:, j], color="#1f77b4", lw=1.3,
                    label="current" if j == 1 else None)
    for k, (label, ref) in enumerate((g["references_rad"] or {}).items()):
        colour = LABEL_COLOURS.get(label, _PHASE_PALETTE[k % len(_PHASE_PALETTE)])
        for j, q in enumerate(ref):
            ax.axhline(q, color=colour, ls="--", lw=1, label=label if j == 0 else None)
    ax.axvline(g["t"], color="gray", ls=":", lw=1)
    ax.set_xlabel("sim time (s)")
    ax.set_ylabel("finger joint angle (rad)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")


def _distance_panel(ax: Any, g: dict[str, Any]) -> None:
    labels = list(g["distances_rad"])
    values = [float(g["distances_rad"][lab]) for lab in labels]
    colours = [LABEL_COLOURS.get(lab, _PHASE_PALETTE[k % len(_PHASE_PALETTE)])
               for k, lab in enumerate(labels)]
    bars = ax.bar(labels, values, color=colours, alpha=0.85)
    for lab, bar, v in zip(labels, bars, values):
        if lab == g["label"]:
            bar.set_edgecolor("black")
            bar.set_linewidth(2.0)
        ax.annotate(f"{v:.3f}", (bar.get_x() + bar.get_width() / 2, v), xytext=(0, 2),
                    textcoords="offset points", ha="center", fontsize=8)
    ax.set_ylabel("distance (rad)")
    ax.set_ylim(0, max(values + [0.1]) * 1.2)
    ax.grid(axis="y", alpha=0.3)
