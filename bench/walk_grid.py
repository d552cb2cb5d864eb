"""Walking under combined loads: a grid of push force per hand x payload, several seeds.

    python bench/walk_grid.py                       # push 0,10,20,30,40 N x payload 0,4,8,12 kg
    python bench/walk_grid.py --push 0 40 --payload 0 12 --seeds 0 1 --distance 1.0 --json

Each cell runs :func:`csgc.benchkit.walk_scenario` (a straight walk of ``--distance`` m,
``--push`` N per hand opposing the walk, a welded box of ``--payload`` kg between the hands
handed over before the walk) once per seed, and prints per cell: runs, falls, the smallest
ZMP margin over all its runs (mm; the ZMP the foot sensors measure, placed with the true
sensor poses, inside the true support polygon: >= 0 is inside), the worst seed, the
largest path error (cm) and the wall time. The last line checks the goal of issue 16
part 4: no falls, margin >= 0 in every cell, >= +5 mm where the push is at most 30 N.
``--json`` prints one JSON line per run instead. Exit status 1 when the goal is missed.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import warnings

GOAL_MARGIN_M = 0.0
"""Every cell: the measured ZMP stays inside the support polygon."""
GOAL_MARGIN_LIGHT_M = 0.005
"""Cells with a push of at most :data:`LIGHT_PUSH_N` per hand: 5 mm inside."""
LIGHT_PUSH_N = 30.0


def run_cell(desc, push_n: float, payload_kg: float, seeds, distance_m: float) -> list[dict]:
    """One grid cell: the bench metrics of one walk per seed, with the cell's parameters."""
    from csgc.benchkit import walk_scenario

    rows = []
    for seed in seeds:
        metrics, _ = walk_scenario(desc, distance_m, push_n, payload_kg, seed)
        rows.append({"push_n": push_n, "payload_kg": payload_kg, "seed": seed, **metrics})
    return rows


def summarise(rows: list[dict]) -> dict:
    """Falls, the smallest margin (m) and its seed, the largest path error (m) of a cell."""
    worst = min(rows, key=lambda r: r["zmp_margin_min_m"])
    return {"runs": len(rows), "falls": sum(r["fell"] for r in rows),
            "margin_min_m": worst["zmp_margin_min_m"], "worst_seed": worst["seed"],
            "path_error_max_m": max(r["path_error_m"] for r in rows),
            "wall_s": sum(r["wall_time_s"] for r in rows)}


def cell_meets_goal(push_n: float, cell: dict) -> bool:
    need = GOAL_MARGIN_LIGHT_M if push_n <= LIGHT_PUSH_N else GOAL_MARGIN_M
    return cell["falls"] == 0 and cell["margin_min_m"] >= need


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--push", type=float, nargs="+", default=[0, 10, 20, 30, 40],
                    help="push forces per hand (N), opposing the walk")
    ap.add_argument("--payload", type=float, nargs="+", default=[0, 4, 8, 12],
                    help="payloads held between the hands (kg)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2],
                    help="seeds of the sensor noise")
    ap.add_argument("--distance", type=float, default=1.0, help="m, straight ahead")
    ap.add_argument("--robot", default="hrp2box")
    ap.add_argument("--json", action="store_true", help="one JSON line per run")
    args = ap.parse_args(argv)

    from csgc.robots import load_robot

    warnings.filterwarnings("ignore", message="Attaching a spec with an empty prefix")
    desc = load_robot(args.robot)
    t0 = time.perf_counter()
    ok = True
    if not args.json:
        print(f"walk {args.distance:g} m, seeds {args.seeds}; margin = min measured-ZMP "
              "margin inside the true support polygon")
        print(f"{'push N':>7} {'payload kg':>10} {'runs':>4} {'falls':>5} "
              f"{'margin mm':>9} {'seed':>4} {'path cm':>7} {'goal':>4}")
    for push in args.push:
        for payload in args.payload:
            rows = run_cell(desc, push, payload, args.seeds, args.distance)
            cell = summarise(rows)
            met = cell_meets_goal(push, cell)
            ok &= met
            if args.json:
                for r in rows:
                    print(json.dumps(r), flush=True)
                continue
            print(f"{push:7g} {payload:10g} {cell['runs']:4d} {cell['falls']:5d} "
                  f"{cell['margin_min_m'] * 1000:+9.1f} {cell['worst_seed']:4d} "
                  f"{cell['path_error_max_m'] * 100:7.1f} {'yes' if met else 'NO':>4}",
                  flush=True)
    if not args.json:
        print(f"goal (no falls; margin >= {GOAL_MARGIN_M * 1000:+.0f} mm everywhere, >= "
              f"{GOAL_MARGIN_LIGHT_M * 1000:+.0f} mm at <= {LIGHT_PUSH_N:g} N): "
              f"{'met' if ok else 'NOT met'}; {time.perf_counter() - t0:.0f} s wall")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
