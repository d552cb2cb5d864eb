"""Each task's outcome in the report: the robot's verdict, the objective in the
simulator's truth, and the recoveries on the way (paper Sec. V-C and VI-B).

Recoveries are read from the run's events: a failed grasp released and grasped again
(b: re-try), a switch of primitive (c: the shelf's tumbling), an unexpected contact the
push absorbed without changing its Objective Motion (a: the cart meeting the door), an
obstacle that blocked the push and the Objective Motion re-planned around it (b-1), a
walk refused or planned round known objects. Next to them, from the summary's
``contacts_truth``, what the task's object really touched (the simulator's truth, to
tell a missed detection from no contact at all).
"""

from __future__ import annotations

import math
from typing import Any

from csgc.report.rundir import RunData

_OBJECTIVE_KEYS = (("position_error_m", "{:.1f} cm", 100.0), ("angle_error_deg", "{:.1f}°", 1.0),
                   ("distance_m", "moved {:.3f} m", 1.0))


def objective_text(check: dict[str, Any]) -> str:
    """``met (1.2 cm, 0.4°)`` from an ``objective_truth`` dict; '–' when not checked."""
    if not check or "met" not in check:
        return "–"
    parts = [fmt.format(float(check[k]) * scale) for k, fmt, scale in _OBJECTIVE_KEYS
             if check.get(k) is not None]
    if check.get("outside_room"):
        parts.append("outside the room")
    for name, kept in (check.get("loads") or {}).items():
        parts.append(f"{name} {'still on board' if kept else 'FELL OFF'}")
    return ("met" if check["met"] else "NOT met") + (f" ({', '.join(parts)})" if parts else "")


def recovery_rows(run: RunData) -> list[dict[str, Any]]:
    """One row per recovery event, in run order: ``{"t", "task", "kind", "text"}``."""
    rows: list[dict[str, Any]] = []
    for e in run.events:
        t, task, kind = float(e.get("t", 0.0)), e.get("task"), e.get("type")
        if kind == "phase_left" and e.get("outcome") in ("grasp-failed", "tumbling",
                                                          "contact-lost", "switch", "retry"):
            text = f"{e.get('phase')} -> {e.get('next')} ({e['outcome']})"
            rows.append({"t": t, "task": task, "kind": e["outcome"], "text": text})
        elif kind == "unexpected_contact":
            text = (f"unexpected contact: pushing {float(e.get('push_force_n', 0)):.1f} N where "
                    f"{float(e.get('expected_n', 0)):.1f} N were needed; the hands yielded, "
                    "the Objective Motion was not changed")
            rows.append({"t": t, "task": task, "kind": "unexpected-contact", "text": text})
        elif kind == "unexpected_contact_ended":
            text = f"the unexpected contact ended after {float(e.get('duration_s', 0)):.1f} s"
            rows.append({"t": t, "task": task, "kind": "unexpected-contact", "text": text})
        elif kind == "push_blocked":
            text = (f"push blocked: pushing {float(e.get('push_force_n', 0)):.1f} N where "
                    f"{float(e.get('expected_n', 0)):.1f} N were needed, the object not "
                    "advancing; stopped without letting go")
            rows.append({"t": t, "task": task, "kind": "obstacle", "text": text})
        elif kind == "obstacle_estimated":
            xy = e.get("xy") or [math.nan, math.nan]
            text = (f"obstacle estimated at ({float(xy[0]):.2f}, {float(xy[1]):.2f}) m, "
                    f"within {float(e.get('along_bound_m', 0)):.2f} m along the push and "
                    f"{float(e.get('lateral_bound_m', 0)):.2f} m across")
            rows.append({"t": t, "task": task, "kind": "obstacle", "text": text})
        elif kind == "push_replanned":
            text = (f"the Objective Motion re-planned around it (b-1): passing on the "
                    f"{e.get('side')}, {len(e.get('waypoints') or [])} legs, to the same goal")
            rows.append({"t": t, "task": task, "kind": "obstacle", "text": text})
        elif kind == "walk_refused":
            rows.append({"t": t, "task": task, "kind": "way-blocked",
                         "text": f"walk refused: blocked by {e.get('blocked_by')}"})
    for task in run.tasks:
        for c in task.get("contacts_truth") or []:
            other = next((p for p in c["parts"] if not p.startswith(task["object"] + "/")),
                         c["parts"][-1])
            rows.append({"t": float(c["t_start_s"]), "task": task["name"],
                         "kind": "truth-contact",
                         "text": (f"truth: {task['object']} touched {other} until "
                                  f"{float(c['t_end_s']):.1f} s (peak "
                                  f"{float(c['peak_normal_n']):.0f} N)")})
    rows.sort(key=lambda r: r["t"])
    return rows


def task_rows(run: RunData) -> list[dict[str, Any]]:
    """Per task: name, object, the robot's verdict and reason, the truth's objective check."""
    out = []
    for t in run.tasks:
        phases = t.get("phases") or []
        t0 = phases[0]["t_start"] if phases else None
        t1 = phases[-1]["t_end"] if phases else None
        out.append({"task": t.get("name"), "object": t.get("object"),
                    "success": bool(t.get("success")), "reason": t.get("reason"),
                    "objective": objective_text(t.get("objective_truth") or {}),
                    "duration_s": None if t0 is None or t1 is None else float(t1) - float(t0)})
    return out
