"""Pivoting bench: how far and how fast each pivot step moves the shelf, in truth.

Usage:
  python bench/pivot.py [--mass KG] [--goal X,Y,YAW_DEG] [--friction MU] [--seed S]
                        [--file tasks/shelf-move.yaml] [--pivot-only] [--set PATH=VALUE ...]
                        [--out DIR] [--json]

Runs the shelf task (default ``tasks/shelf-move.yaml``: dual-arm push-pull until
tumbling, then dual-arm pivot) in this process through the runner ``csgc run`` uses, with
the objective replaced by a relative move ``--goal`` of the shelf: (x, y) in metres in
the shelf's own frame at its start pose (x = away from its front, the robot's side), yaw
in degrees; the tolerance is 0.1 m / 10 deg unless ``--tol M,DEG`` says otherwise.
Default: (+0.45 m, 0, 0 deg), the paper experiment's move of the shelf.

The bench reads the simulator's truth (evaluation only, never fed to the controller):
the shelf body's pose and its centre of mass, sampled every log period (20 ms). It
reports, per pivot step (from the tick the step is planned, ``pivot_step`` event, to the
next one; the last to the end of the check after it): the true translation of the shelf
frame's origin (m), the true rotation about the vertical (deg), the seconds (tilt, turn,
put-down, and the check / re-grip between steps, re-grip included), whether the robot
re-gripped (walked) before the next step. Over the whole task: the largest true tilt
(deg) and the smallest static tipping margin, the signed horizontal distance (m) from the
true COM's floor projection to the nearest edge of the projected bottom face (positive
inside: the shelf let go there would stand; negative: it would fall over); the time from
the first grasp (first weld of a hand on the shelf) to the pivot's ``done`` and the true
pose error at the end.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def _hull_margin(points: np.ndarray, p: np.ndarray) -> float:
    """Signed distance (m) from ``p`` (2,) to the boundary of the convex polygon
    ``points`` ((n, 2), counter-clockwise or not): positive inside."""
    c = points.mean(axis=0)
    ang = np.arctan2(points[:, 1] - c[1], points[:, 0] - c[0])
    poly = points[np.argsort(ang)]  # counter-clockwise
    best = math.inf
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        e = b - a
        n = np.array([-e[1], e[0]]) / np.linalg.norm(e)  # inward normal (ccw)
        best = min(best, float((p - a) @ n))
    return best


def _yaw(R: np.ndarray) -> float:
    return math.atan2(R[1, 0], R[0, 0])


def run(mass: float, goal: tuple[float, float, float], seed: int = 0,
        friction: float | None = None, file: str = "tasks/shelf-move.yaml",
        sets: list[str] | None = None, tol: tuple[float, float] = (0.1, 10.0),
        out: Path | None = None) -> dict[str, Any]:
    """Run one shelf task and measure its pivot steps in truth (see the module docstring)."""
    from csgc.compiler import CompileContext, compile_loaded, load_checked
    from csgc.runtime.runner import Runner, RunOptions

    ctx = CompileContext.default()
    base = load_checked(str(ROOT / file) if not Path(file).is_absolute() else file, (), ctx)
    task = base.model.tasks[0]
    obj_name = task.object
    obj = base.model.objects[obj_name]
    x0, y0, _ = (float(v) for v in obj.pose.xyz)
    yaw0 = math.radians(float(obj.pose.yaw_deg))
    dx, dy, dyaw_deg = goal
    gx = x0 + math.cos(yaw0) * dx - math.sin(yaw0) * dy
    gy = y0 + math.sin(yaw0) * dx + math.cos(yaw0) * dy
    gyaw = float(obj.pose.yaw_deg) + dyaw_deg
    overrides = [f"objects.{obj_name}.sim.mass_kg={mass}",
                 f"tasks.0.objective.pose.xyz=[{gx:.4f},{gy:.4f},0.0]",
                 f"tasks.0.objective.pose.yaw_deg={gyaw:.3f}",
                 f"tasks.0.objective.tolerance_m={tol[0]}",
                 f"tasks.0.objective.tolerance_deg={tol[1]}"]
    if friction is not None:
        overrides.append(f"objects.{obj_name}.sim.friction={friction}")
    overrides += list(sets or ())
    loaded = load_checked(str(ROOT / file) if not Path(file).is_absolute() else file,
                          tuple(overrides), ctx)
    plan = compile_loaded(loaded, ctx)
    out = out or Path(tempfile.mkdtemp(prefix="csgc-pivot-"))
    runner = Runner(plan, loaded.model, RunOptions(out_dir=out, seed=seed))

    # truth sampler (evaluation): the shelf body's pose and COM at the log period
    m, d = runner.world.model, runner.world.data
    bid = m.body(obj_name).id
    L, W, _ = (float(v) for v in loaded.model.objects[obj_name].size_m)
    corners = np.array([[sx * L / 2, sy * W / 2, 0.0] for sx in (1, -1) for sy in (1, -1)])
    samples: list[tuple[float, float, float, float, float, float]] = []
    original = runner._log_sample
    next_t = [0.0]

    def log_sample(pctx, ptask):
        original(pctx, ptask)
        t = float(d.time)
        if t + 1e-9 < next_t[0]:
            return
        next_t[0] = t + 0.02
        R = d.xmat[bid].reshape(3, 3)
        pos = d.xpos[bid]
        feet = (corners @ R.T + pos)[:, :2]
        com = d.xipos[bid][:2]
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, float(R[2, 2])))))
        samples.append((t, float(pos[0]), float(pos[1]), _yaw(R), tilt,
                        _hull_margin(feet, np.asarray(com, float))))

    runner._log_sample = log_sample
    summary = runner.run()
    events = [json.loads(line) for line in (out / "events.jsonl").read_text().splitlines()]
    S = np.array(samples)
    return _analyse(summary, events, S, (gx, gy, math.radians(gyaw)), mass, goal, seed, out)


def _at(S: np.ndarray, t: float) -> np.ndarray:
    i = int(np.searchsorted(S[:, 0], t))
    return S[min(i, len(S) - 1)]


def _analyse(summary, events, S, goal_world, mass, goal_rel, seed, out) -> dict[str, Any]:
    task = summary["tasks"][0] if summary.get("tasks") else {}
    welds = [e["t"] for e in events if e["type"] == "sim_grasp" and e.get("event") == "weld-on"]
    t_grasp = welds[0] if welds else None
    left = [e for e in events if e["type"] == "phase_left"]
    steps_t = [e["t"] for e in events if e["type"] == "pivot_step"]
    checks = [e for e in left if e["phase"].endswith("dbl-f2-manip")]
    pivot_done = next((e["t"] for e in checks if e.get("outcome") == "done"), None)
    t_end = summary.get("sim_time_s")
    steps = []
    for k, t0 in enumerate(steps_t):
        if k + 1 < len(steps_t):
            t1 = steps_t[k + 1]
        else:
            t1 = next((e["t"] for e in checks if e["t"] > t0), t_end)
        a, b = _at(S, t0), _at(S, t1)
        phases = {}
        for e in left:
            if t0 - 1e-6 <= e["t"] <= t1 + 1e-6:
                ent = next(x["t"] for x in reversed(events) if x["type"] == "phase_entered"
                           and x["phase"] == e["phase"] and x["t"] <= e["t"])
                key = e["phase"].split("/")[-1]
                key = ("tilt" if "->dbl-p" in key or "->dbl-l" in key else
                       "turn" if key.endswith("-manip") and "dbl-p" in key else
                       "put_down" if "->dbl-f2" in key else
                       "check_regrip" if "dbl-f2-manip" in key else key)
                phases[key] = round(phases.get(key, 0.0) + e["t"] - max(ent, t0), 2)
        regrip = any(e["type"] == "walk_planned" and t0 <= e["t"] <= t1 for e in events)
        planned = next(e for e in events if e["type"] == "pivot_step" and e["t"] == t0)
        mask = (S[:, 0] >= t0) & (S[:, 0] <= t1)
        steps.append({
            "step": k + 1, "t_start_s": round(t0, 2), "corner": planned["corner"],
            "planned_turn_deg": planned["turn_deg"],
            "translation_m": round(math.hypot(b[1] - a[1], b[2] - a[2]), 4),
            "rotation_deg": round(math.degrees(math.remainder(b[3] - a[3], math.tau)), 2),
            "seconds": round(t1 - t0, 2), "regrip": regrip, "phases_s": phases,
            "max_tilt_deg": round(float(S[mask, 4].max()), 2) if mask.any() else None,
            "min_margin_m": round(float(S[mask, 5].min()), 4) if mask.any() else None,
        })
    end = S[-1]
    gx, gy, gyaw = goal_world
    err_m = math.hypot(end[1] - gx, end[2] - gy)
    err_deg = abs(math.degrees(math.remainder(end[3] - gyaw, math.tau)))
    first_pivot = steps_t[0] if steps_t else None
    pre = S[S[:, 0] < first_pivot] if first_pivot else S
    return {
        "mass_kg": mass, "goal_rel": list(goal_rel), "seed": seed, "out": str(out),
        "success": bool(task.get("success")), "reason": task.get("reason"),
        "fell": summary.get("fell"), "sim_time_s": round(t_end, 2),
        "wall_time_s": round(summary.get("wall_time_s") or 0.0, 1),
        "t_first_grasp_s": t_grasp,
        "t_pivot_done_s": pivot_done,
        "grasp_to_done_s": round(pivot_done - t_grasp, 2) if pivot_done and t_grasp else None,
        "push_moved_m": round(math.hypot(pre[-1, 1] - S[0, 1], pre[-1, 2] - S[0, 2]), 4)
        if len(pre) else None,
        "final_error_m": round(err_m, 4), "final_error_deg": round(err_deg, 2),
        "objective_truth": task.get("objective_truth"),
        "max_tilt_deg": round(float(S[:, 4].max()), 2),
        "min_tipping_margin_m": round(float(S[:, 5].min()), 4),
        "steps": steps,
        "step_summary": _step_summary(steps),
    }


STEP_GOAL_M, STEP_GOAL_DEG, STEP_GOAL_S = 0.10, 12.0, 15.0
"""Issue 11's goal for one pivot step: at least 0.10 m or 12 deg, in at most 15 s."""


def _step_summary(steps: list[dict[str, Any]]) -> dict[str, Any]:
    """Means and extremes over the steps (truth), and how many meet the step goal: moved
    ``STEP_GOAL_M`` or turned ``STEP_GOAL_DEG`` (size), and took at most ``STEP_GOAL_S``
    (time), re-grips included."""
    if not steps:
        return {"steps": 0}
    rot = [abs(s["rotation_deg"]) for s in steps]
    tr = [s["translation_m"] for s in steps]
    sec = [s["seconds"] for s in steps]
    big = [s for s in steps if s["translation_m"] >= STEP_GOAL_M
           or abs(s["rotation_deg"]) >= STEP_GOAL_DEG]
    return {"steps": len(steps), "regrips": sum(bool(s["regrip"]) for s in steps),
            "mean_rotation_deg": round(float(np.mean(rot)), 2),
            "max_rotation_deg": round(max(rot), 2),
            "mean_translation_m": round(float(np.mean(tr)), 4),
            "max_translation_m": round(max(tr), 4),
            "mean_seconds": round(float(np.mean(sec)), 2), "max_seconds": round(max(sec), 2),
            "steps_meeting_size": len(big),
            "steps_meeting_time": sum(x <= STEP_GOAL_S for x in sec)}


def _print(r: dict[str, Any]) -> None:
    print(f"mass {r['mass_kg']} kg, goal {r['goal_rel']} (shelf frame, m, m, deg), seed {r['seed']}: "
          f"{'success' if r['success'] else 'FAILED'} ({r['reason']}), fell {r['fell']}, "
          f"sim {r['sim_time_s']} s, wall {r['wall_time_s']} s")
    print(f"  first grasp {r['t_first_grasp_s']} s, pivot done {r['t_pivot_done_s']} s "
          f"-> {r['grasp_to_done_s']} s; push moved {r['push_moved_m']} m; "
          f"final error {r['final_error_m']} m / {r['final_error_deg']} deg (truth)")
    print(f"  max tilt {r['max_tilt_deg']} deg, min tipping margin {100 * r['min_tipping_margin_m']:.1f} cm")
    ss = r["step_summary"]
    if ss["steps"]:
        print(f"  {ss['steps']} steps, {ss['regrips']} re-grips: turn mean {ss['mean_rotation_deg']} / "
              f"max {ss['max_rotation_deg']} deg, move mean {100 * ss['mean_translation_m']:.1f} / "
              f"max {100 * ss['max_translation_m']:.1f} cm, time mean {ss['mean_seconds']} / max "
              f"{ss['max_seconds']} s; steps of >= {STEP_GOAL_M} m or >= {STEP_GOAL_DEG} deg: "
              f"{ss['steps_meeting_size']}/{ss['steps']}, of <= {STEP_GOAL_S} s: "
              f"{ss['steps_meeting_time']}/{ss['steps']}")
    print("  step  corner  plan_deg  trans_m  rot_deg  seconds  regrip  max_tilt  margin_cm  phases_s")
    for s in r["steps"]:
        print(f"  {s['step']:4d}  {s['corner']:6d}  {s['planned_turn_deg']:8.2f}  "
              f"{s['translation_m']:7.3f}  {s['rotation_deg']:7.2f}  {s['seconds']:7.2f}  "
              f"{'yes' if s['regrip'] else 'no':>6}  {s['max_tilt_deg']:8.2f}  "
              f"{100 * s['min_margin_m']:9.1f}  {s['phases_s']}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mass", type=float, default=15.0)
    ap.add_argument("--goal", default="0.45,0,0", help="relative move x,y,yaw_deg (shelf frame)")
    ap.add_argument("--tol", default="0.1,10", help="tolerance m,deg")
    ap.add_argument("--friction", type=float, default=None)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--file", default="tasks/shelf-move.yaml")
    ap.add_argument("--pivot-only", action="store_true",
                    help="the task's primitives replaced by the dual-arm pivot alone (no push)")
    ap.add_argument("--set", dest="sets", action="append", default=[])
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    goal = tuple(float(v) for v in args.goal.split(","))
    tol = tuple(float(v) for v in args.tol.split(","))
    sets = list(args.sets)
    if args.pivot_only:
        sets.append("tasks.0.primitives=[{type: pivot, arms: dual, priority: 1}]")
    r = run(args.mass, goal, args.seed, args.friction, args.file, sets, tol, args.out)
    if args.json:
        print(json.dumps(r))
    else:
        _print(r)
    return 0 if r["success"] else 3


if __name__ == "__main__":
    sys.exit(main())
