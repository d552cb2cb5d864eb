"""Run bundled task files end to end and print success, estimates vs truth and speed.

Usage:
  python bench/run_tasks.py [FILES...] [--set PATH=VALUE ...] [--sweep PATH=V1,V2,...]
                            [--seed S] [--json] [--out DIR]

Default files: tasks/cart-push.yaml, tasks/basket-carry.yaml, tasks/shelf-move.yaml,
tasks/door-open.yaml. ``--sweep`` runs each file once per value (e.g.
``--sweep objects.cart.sim.resistance_force_n=4,7.5,15``); a file that does not have the
swept path is run as it is. Every run is a ``csgc run --json`` subprocess; its summary
gives, per task: success, each estimate against the truth (absolute and relative error),
sim time, wall time and the real-time factor.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_FILES = ["tasks/cart-push.yaml", "tasks/basket-carry.yaml", "tasks/shelf-move.yaml",
                 "tasks/door-open.yaml"]


def run_one(file: str, sets: list[str], seed: int, out: Path) -> dict:
    cmd = [sys.executable, "-m", "csgc.cli", "run", file, "--json", "--no-plots",
           "--seed", str(seed), "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    lines = [l for l in proc.stdout.splitlines() if l.startswith("{")]
    summary = json.loads(lines[-1]) if lines else None
    if summary is None or summary.get("type") != "summary":
        return {"file": file, "sets": sets, "exit": proc.returncode,
                "error": proc.stderr.strip().splitlines()[-1:] or ["no output"]}
    return {"file": file, "sets": sets, "exit": proc.returncode, "summary": summary}


def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return str(v)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*", default=DEFAULT_FILES)
    ap.add_argument("--set", dest="sets", action="append", default=[])
    ap.add_argument("--sweep", default=None, help="PATH=V1,V2,...")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--out", type=Path, default=None, help="keep the run directories here")
    args = ap.parse_args(argv)

    variants: list[list[str]] = [[]]
    if args.sweep:
        path, values = args.sweep.split("=", 1)
        variants = [[f"{path}={v}"] for v in values.split(",")]
    base = args.out or Path(tempfile.mkdtemp(prefix="csgc-bench-"))
    results = []
    for file in args.files:
        for i, extra in enumerate(variants):
            sets = args.sets + extra
            out = base / f"{Path(file).stem}-{i}"
            r = run_one(file, sets, args.seed, out)
            if r.get("exit") == 2 and extra:  # the swept path is not in this file
                r = run_one(file, args.sets, args.seed, out)
            results.append(r)
            if args.json:
                print(json.dumps(r), flush=True)
            else:
                _print(r)
    ok = sum(1 for r in results if r.get("exit") == 0)
    print(f"runs: {ok} succeeded, {len(results) - ok} did not")
    return 0


def _print(r: dict) -> None:
    head = f"{r['file']} {' '.join(r['sets'])}".strip()
    if "summary" not in r:
        print(f"{head}: ERROR exit {r.get('exit')}: {r.get('error')}")
        return
    s = r["summary"]
    print(f"{head}: exit {r['exit']}, sim {s['sim_time_s']:.1f} s, wall {s['wall_time_s']:.1f} s, "
          f"rtf {s.get('rtf') or 0:.2f}, fell {s['fell']}")
    for t in s["tasks"]:
        print(f"  {t['name']}: {'success' if t['success'] else 'FAILED'} ({t['reason']})")
        check = t.get("objective_truth") or {}
        if "met" in check:
            errs = {k: round(v, 4) for k, v in check.items()
                    if k in ("position_error_m", "angle_error_deg", "distance_m", "tilt_deg")
                    and v is not None}
            print(f"    objective (simulator truth): {'met' if check['met'] else 'NOT met'} {errs}")
        for key, err in t.get("errors", {}).items():
            rel = f"{100 * err['rel']:.2f}%" if err.get("rel") is not None else "-"
            print(f"    {key}: estimate {_fmt(t['estimates'][key])}  truth {_fmt(t['truth'][key])}"
                  f"  error {err['abs']:.4g} ({rel})")


if __name__ == "__main__":
    sys.exit(main())
