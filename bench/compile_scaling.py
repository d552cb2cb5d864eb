"""Compile task files of 10, 100, 1,000 and 10,000 tasks; print time and time per phase.

Usage: python bench/compile_scaling.py [--sizes 10 100 1000 10000] [--repeat 3] [--json]

Each generated task alternates the bundled primitive mixes (dual-arm push-pull,
single-arm push-pull, dual-arm lift-up, push-pull + pivot by priority) on four objects.
Reported per size: the best of ``--repeat`` wall times (s) of the whole compile (YAML
parse with positions, validation, CSG generation, strategy binding, static checks), the
phase count, seconds per phase, and the ratio of time to the previous size (linear
growth -> ratio ~ size ratio).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

HEADER = """csgc: 1
robot: hrp2box
objects:
  cart: {kind: cart, pose: {xyz: [1.0, 0.0, 0.0], yaw_deg: 0}, sim: {mass_kg: 12.0, resistance_force_n: 7.5, resistance_moment_nm: 0.8}}
  basket: {kind: basket, pose: {xyz: [1.0, 1.5, 0.0], yaw_deg: 0}, sim: {mass_kg: 7.7}}
  shelf: {kind: shelf, pose: {xyz: [2.5, -1.5, 0.0], yaw_deg: 0}, sim: {mass_kg: 15.0}}
  door: {kind: door, pose: {xyz: [4.0, 0.0, 0.0], yaw_deg: 180}}
tasks:
"""

TEMPLATES = [
    """  - name: push-{i}
    object: cart
    primitives: [{{type: push-pull, arms: dual}}]
    objective: {{move_by: {{xyz: [0.5, 0, 0]}}}}
""",
    """  - name: door-{i}
    object: door
    primitives: [{{type: push-pull, arms: single, hand: right}}]
    objective: {{hinge_deg: 60}}
""",
    """  - name: lift-{i}
    object: basket
    primitives: [{{type: lift-up, arms: dual}}]
    objective: {{move_by: {{xyz: [1.0, 0, 0]}}}}
""",
    """  - name: shelf-{i}
    object: shelf
    primitives:
      - {{type: push-pull, arms: dual, priority: 1}}
      - {{type: pivot, arms: dual, priority: 2}}
    objective: {{pose: {{xyz: [3.0, -1.5, 0.0], yaw_deg: 90}}}}
""",
]


def make_file(folder: Path, n_tasks: int) -> Path:
    path = folder / f"tasks-{n_tasks}.yaml"
    parts = [HEADER] + [TEMPLATES[i % len(TEMPLATES)].format(i=i) for i in range(n_tasks)]
    path.write_text("".join(parts))
    return path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000, 10000])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", action="store_true", help="one JSON object per size")
    args = ap.parse_args(argv)

    import dataclasses

    from csgc.compiler import CompileContext, compile_file
    from csgc.spec.yaml_source import YamlLimits

    # The default YAML caps (2 MiB, 50,000 nodes) protect the CLI from hostile input;
    # the largest generated files here exceed them, so the benchmark raises them.
    ctx = dataclasses.replace(CompileContext.default(),
                              yaml_limits=YamlLimits(max_bytes=64 << 20, max_nodes=2_000_000))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.sizes:
            path = make_file(Path(tmp), n)
            best = float("inf")
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                plan = compile_file(path, (), ctx)
                best = min(best, time.perf_counter() - t0)
            phases = sum(len(t.phases) for t in plan.tasks)
            rows.append({"tasks": n, "phases": phases, "lines": path.read_text().count("\n"),
                         "seconds": best, "us_per_phase": 1e6 * best / phases})
    prev = None
    if not args.json:
        print(f"{'tasks':>7} {'phases':>8} {'seconds':>9} {'us/phase':>9} {'x time':>7} {'x size':>7}")
    for r in rows:
        r["time_ratio"] = r["seconds"] / prev["seconds"] if prev else None
        r["size_ratio"] = r["phases"] / prev["phases"] if prev else None
        if args.json:
            print(json.dumps(r))
        else:
            tr = f"{r['time_ratio']:.2f}" if prev else "-"
            sr = f"{r['size_ratio']:.2f}" if prev else "-"
            print(f"{r['tasks']:>7} {r['phases']:>8} {r['seconds']:>9.3f} "
                  f"{r['us_per_phase']:>9.1f} {tr:>7} {sr:>7}")
        prev = r
    per_10k = min(r["us_per_phase"] for r in rows if r["phases"] >= 1000) * 1e4 / 1e6 \
        if any(r["phases"] >= 1000 for r in rows) else None
    if per_10k is not None and not args.json:
        print(f"time for 10,000 phases at the measured rate: {per_10k:.3f} s (goal < 1 s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
