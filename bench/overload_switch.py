"""Joint-overload switch bench: figures of runs of ``tasks/cart-overload.yaml``.

Usage:
  python bench/overload_switch.py DIR [DIR ...] [--json]

Each ``DIR`` is a run directory (``csgc run``) or a sweep folder (``csgc sweep``: its
``runs/*``). For every run and task it prints, from the run's ``summary.json`` and
``events.jsonl``: the cart's true resistance force (N, from the summary's truth), whether
the task switched primitive on joint overload, the time from the start of the
single-arm push (its ``dbl-f-manip`` entered) to the overload (s), the watched joint
that overloaded, the peak torque ratio ``|tau| / effort`` of each primitive's push
(``peak_torque_ratio_single_arm`` / ``_dual_arm``), the objective's error in the
simulator's truth (position m, angle deg, met), and the simulated time (s). Nothing here
runs physics: run the tasks first, e.g.

  csgc sweep tasks/cart-overload.yaml --seeds 0..5 \\
      --vary objects.cart.sim.resistance_force_n=58..70 \\
      --vary objects.cart.sim.resistance_moment_nm=1..2.5 --jobs 1 --out OUT
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any


def _run_dirs(path: Path) -> list[Path]:
    if (path / "summary.json").is_file():
        return [path]
    return sorted(p for p in (path / "runs").glob("*") if (p / "summary.json").is_file())


def figures(run: Path) -> list[dict[str, Any]]:
    """One row per task of the run (see the module docstring)."""
    summary = json.loads((run / "summary.json").read_text())
    events = [json.loads(line) for line in (run / "events.jsonl").read_text().splitlines()]
    rows = []
    for task in summary["tasks"]:
        name = task["name"]
        push_t0 = next((e["t"] for e in events if e["type"] == "phase_entered"
                        and e.get("task") == name
                        and e["phase"].endswith("dbl-f-manip")), None)
        overload = next((e for e in events if e["type"] == "joint_overload"
                         and e.get("task") == name), None)
        est, obj = task.get("estimates", {}), task.get("objective_truth") or {}
        switched = any(p["outcome"] == "switch" for p in task["phases"])
        rows.append({
            "run": run.name,
            "task": name,
            "resistance_force_n": (task.get("truth") or {}).get("resistance_force_n"),
            "switched": switched,
            "time_to_overload_s": (None if overload is None or push_t0 is None
                                   else overload["t"] - push_t0),
            "overload_joint": None if overload is None else overload["joint"],
            "peak_single": est.get("peak_torque_ratio_single_arm"),
            "peak_dual": est.get("peak_torque_ratio_dual_arm"),
            "error_m": obj.get("position_error_m"),
            "error_deg": obj.get("angle_error_deg"),
            "met": obj.get("met"),
            "success": task["success"],
            "fell": summary.get("fell"),
            "sim_s": max((p["t_end"] for p in task["phases"] if p.get("t_end") is not None),
                         default=None),
        })
    return rows


def _fmt(v: Any, spec: str) -> str:
    return "–" if v is None else format(v, spec)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+", type=Path)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    rows = [r for d in args.dirs for run in _run_dirs(d) for r in figures(run)]
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    print("| run | resistance N | switched | to overload s | joint | peak 1 arm | peak 2 arms "
          "| error cm / deg | met | sim s |")
    print("|---|---:|---|---:|---|---:|---:|---:|---|---:|")
    for r in rows:
        err = ("–" if r["error_m"] is None
               else f"{100 * r['error_m']:.1f} / {r['error_deg']:.1f}")
        print(f"| {r['run']} | {_fmt(r['resistance_force_n'], '.1f')} | "
              f"{'yes' if r['switched'] else 'no'} | {_fmt(r['time_to_overload_s'], '.2f')} | "
              f"{r['overload_joint'] or '–'} | {_fmt(r['peak_single'], '.3f')} | "
              f"{_fmt(r['peak_dual'], '.3f')} | {err} | {r['met']} | {_fmt(r['sim_s'], '.1f')} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
