"""The cart pushed around an unknown obstacle (``tasks/cart-obstacle.yaml``), its obstacle
drawn per seed: print what the detection, the estimate and the detour achieved.

Usage:
  python bench/cart_obstacle.py [--seeds A..B] [--out DIR] [--bundled]

Per seed the obstacle's box (0.2-0.3 m sides), its gap ahead of the cart's front face
(0.15-0.35 m) and lateral centre (-0.2..0.2 m) and the cart's resistance (6-10 N) are
drawn, and the goal is set 2.0 m plus the gap ahead, so that the robot behind the cart
can pass the obstacle (``--bundled``: the bundled file as it is, once). Each run is one
process-free ``Runner`` run in turn (one heavy process at a time). Printed per run:

- ``met``, ``err_m`` / ``err_deg``: the objective in truth (the cart's true pose);
- ``push_s``: the push phase's duration, ``task_s`` the task's (sim s);
- ``delay_s``: detection time minus the true contact's start (``contacts_truth`` in the
  summary: the cart and the obstacle's geom); ``touches``: how many times they touched;
- ``F_det``: the low-passed push at detection (N);
- ``est_m``: the estimated contact point's distance to the true box (summary), and
  ``bound_m``: its stated bound, ``hypot(along, lateral)``;
- ``clear_m``: the cart's true footprint's least distance to the true box after the
  re-plan's back-off (the robot's own clearance is not in the truth series).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path

import numpy as np

from csgc.benchkit.obstacle_draws import draw_obstacle_variant

ROOT = Path(__file__).resolve().parents[1]
BUNDLED = ROOT / "tasks" / "cart-obstacle.yaml"


def variant_text(v: dict) -> str:
    text = BUNDLED.read_text()
    for old, new in (("xyz: [1.9, 0.1, 0.0]", f"xyz: [{v['ox']}, {v['oy']}, 0.0]"),
                     ("size_m: [0.3, 0.3, 0.5]", f"size_m: [{v['sx']}, {v['sy']}, 0.5]"),
                     ("move_by: {xyz: [2.4, 0.0, 0.0]}",
                      f"move_by: {{xyz: [{v['move']}, 0.0, 0.0]}}"),
                     ("resistance_force_n: 7.5", f"resistance_force_n: {v['force']}")):
        assert old in text, old
        text = text.replace(old, new)
    return text


def box_clearance(pose_xyz_yaw, obstacle) -> float:
    """Least distance (m) of the cart's 0.8 x 0.5 footprint at a true pose to the box."""
    from csgc.strategies.detour import Rect, footprint_clearance

    x, y, _, yaw_deg = pose_xyz_yaw
    box = Rect(np.asarray(obstacle["xyz"][:2], float), math.radians(obstacle["yaw_deg"]),
               np.asarray(obstacle["size_m"][:2], float) / 2)
    return footprint_clearance((x, y, math.radians(yaw_deg)), (-0.4, 0.4, -0.25, 0.25), [box])


def run_one(path: Path, out: Path) -> dict:
    from csgc.compiler import CompileContext, compile_loaded, load_checked
    from csgc.runtime.runner import Runner, RunOptions
    from csgc.runtime.timeseries import read_timeseries

    ctx = CompileContext.default()
    loaded = load_checked(str(path), (), ctx)
    plan = compile_loaded(loaded, ctx)
    summary = Runner(plan, loaded.model, RunOptions(out_dir=out, seed=0)).run()
    events = [json.loads(line) for line in (out / "events.jsonl").read_text().splitlines()]
    task = summary["tasks"][0]
    obstacle = next(e for e in events if e["type"] == "fault_injected")
    blocked = next((e for e in events if e["type"] == "push_blocked"), None)
    est = next((e for e in events if e["type"] == "obstacle_estimated"), None)
    pose = np.asarray(read_timeseries(out)["truth/cart/pose_xyz_yaw"])
    touches = [c for c in task["contacts_truth"]
               if any(p.startswith("world/" + obstacle["slot"]) for p in c["parts"])]
    push = next((p for p in task["phases"] if p["phase"] == "dbl-f-manip"), None)
    row = {"met": task["objective_truth"].get("met"),
           "err_m": task["objective_truth"].get("position_error_m"),
           "err_deg": task["objective_truth"].get("angle_error_deg"),
           "push_s": None if push is None else push["t_end"] - push["t_start"],
           "task_s": task["phases"][-1]["t_end"] - task["phases"][0]["t_start"],
           "fell": summary["fell"], "replans": sum(e["type"] == "push_replanned" for e in events),
           "touches": len(touches)}
    if blocked is not None and touches:
        row.update(delay_s=blocked["t"] - touches[0]["t_start_s"], F_det=blocked["push_force_n"])
        back_off_end = next((e["t"] for e in events if e["type"] == "detour_leg"), blocked["t"])
        after = pose[pose[:, 0] >= back_off_end]
        row["clear_m"] = min(box_clearance(p[1:], obstacle) for p in after[::5])
    if est is not None:
        row["est_m"] = task["errors"].get("obstacle_xy_m", {}).get("abs")
        row["bound_m"] = math.hypot(est["along_bound_m"], est["lateral_bound_m"])
    return row


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0..4", help="A..B (inclusive)")
    ap.add_argument("--out", default=None, help="keep the runs here (default: a temp dir)")
    ap.add_argument("--bundled", action="store_true", help="the bundled file once, as it is")
    args = ap.parse_args(argv)
    out = Path(args.out or tempfile.mkdtemp(prefix="cart-obstacle-"))
    out.mkdir(parents=True, exist_ok=True)
    if args.bundled:
        cases = [("bundled", BUNDLED, {"ox": 1.9, "oy": 0.1, "sx": 0.3, "sy": 0.3,
                                       "force": 7.5, "move": 2.4})]
    else:
        a, b = (int(v) for v in args.seeds.split(".."))
        cases = []
        for seed in range(a, b + 1):
            v = draw_obstacle_variant(seed)
            f = out / f"variant-{seed}.yaml"
            f.write_text(variant_text(v))
            cases.append((str(seed), f, v))
    cols = ["met", "err_m", "err_deg", "push_s", "task_s", "delay_s", "F_det", "est_m",
            "bound_m", "clear_m", "touches", "replans", "fell"]
    print("| case | obstacle (x, y; sides) | F_res | " + " | ".join(cols) + " |")
    print("|---|---|---:|" + "---:|" * len(cols))
    for name, f, v in cases:
        row = run_one(f, out / f"run-{name}")
        cells = []
        for c in cols:
            x = row.get(c)
            cells.append("-" if x is None else (f"{x:.3f}" if isinstance(x, float) else str(x)))
        print(f"| {name} | {v['ox']:.3f}, {v['oy']:+.3f}; {v['sx']:.2f} x {v['sy']:.2f} | "
              f"{v['force']:.1f} | " + " | ".join(cells) + " |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
