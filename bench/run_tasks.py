"""Run bundled task files end to end and print success, estimates vs truth and speed.

Usage:
  python bench/run_tasks.py [FILES...] [--set PATH=VALUE ...] [--sweep PATH=V1,V2,...]
                            [--seed S | --seeds A..B] [--draw PATH=LO..HI ...]
                            [--json] [--out DIR]

Default files: tasks/cart-push.yaml, tasks/basket-carry.yaml, tasks/shelf-move.yaml,
tasks/door-open.yaml. ``--sweep`` runs each file once per value (e.g.
``--sweep objects.cart.sim.resistance_force_n=4,7.5,15``); a file that does not have the
swept path is run as it is. Every run is a ``csgc run --json`` subprocess; its summary
gives, per task: success, each estimate against the truth (absolute and relative error),
sim time, wall time and the real-time factor.

``--seeds 0..9`` runs each variant once per seed; ``--draw PATH=LO..HI`` (repeatable)
sets the hidden ``sim:`` value PATH to a value drawn uniformly in [LO, HI] from the
run's seed (numpy's default_rng(seed), one draw per ``--draw`` in the order given), so
that the seeds run different worlds: e.g. ``--draw objects.basket.sim.mass_kg=4.6..10.8``
(7.7 kg +-40 %). Without ``--draw`` or ``--noise`` the simulation is deterministic and
every seed runs the same world. A table of success per task closes the output.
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


def parse_seeds(text: str) -> list[int]:
    """``"3"`` -> [3]; ``"0..9"`` -> [0, ..., 9] (inclusive); ``"1,4,7"`` -> [1, 4, 7]."""
    if ".." in text:
        a, b = text.split("..", 1)
        return list(range(int(a), int(b) + 1))
    return [int(v) for v in text.split(",")]


def drawn_sets(draws: list[str], seed: int) -> list[str]:
    """``--set`` overrides for ``PATH=LO..HI`` draws, uniform from ``default_rng(seed)``."""
    import numpy as np

    rng = np.random.default_rng(seed)
    out = []
    for d in draws:
        path, rng_text = d.split("=", 1)
        lo, hi = (float(v) for v in rng_text.split("..", 1))
        out.append(f"{path}={round(float(rng.uniform(lo, hi)), 4)}")
    return out


def run_one(file: str, sets: list[str], seed: int, out: Path, noise: bool = False) -> dict:
    cmd = [sys.executable, "-m", "csgc.cli", "run", file, "--json", "--no-plots",
           "--seed", str(seed), "--out", str(out), "--overwrite"] + (
               ["--noise"] if noise else [])  # the bench owns its run folders: reruns replace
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
    ap.add_argument("--seeds", default=None, help="A..B (inclusive) or a comma list")
    ap.add_argument("--draw", action="append", default=[], help="PATH=LO..HI, per seed")
    ap.add_argument("--noise", action="store_true", help="pass --noise to csgc run")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--out", type=Path, default=None, help="keep the run directories here")
    args = ap.parse_args(argv)

    variants: list[list[str]] = [[]]
    if args.sweep:
        path, values = args.sweep.split("=", 1)
        variants = [[f"{path}={v}"] for v in values.split(",")]
    base = args.out or Path(tempfile.mkdtemp(prefix="csgc-bench-"))
    seeds = parse_seeds(args.seeds) if args.seeds else [args.seed]
    results = []
    for file in args.files:
        for i, extra in enumerate(variants):
            for seed in seeds:
                sets = args.sets + extra + drawn_sets(args.draw, seed)
                out = base / f"{Path(file).stem}-{i}-s{seed}"
                r = run_one(file, sets, seed, out, args.noise)
                if r.get("exit") == 2 and extra:  # the swept path is not in this file
                    r = run_one(file, args.sets + drawn_sets(args.draw, seed), seed, out,
                                args.noise)
                r["seed"] = seed
                results.append(r)
                if args.json:
                    print(json.dumps(r), flush=True)
                else:
                    _print(r)
    ok = sum(1 for r in results if r.get("exit") == 0)
    if not args.json:
        _print_table(results)
    print(f"runs: {ok} succeeded, {len(results) - ok} did not")
    return 0


def _print_table(results: list[dict]) -> None:
    """One row per run: seed, drawn values, per task success / truth objective / worst
    estimate error (%)."""
    rows = [r for r in results if "summary" in r]
    if not rows:
        return
    names = [t["name"] for t in rows[0]["summary"]["tasks"]]
    for r in rows[1:]:
        names += [t["name"] for t in r["summary"]["tasks"] if t["name"] not in names]
    print("\nseed | set | " + " | ".join(names) + " | sim s | fell")
    for r in rows:
        tasks = {t["name"]: t for t in r["summary"]["tasks"]}
        cells = []
        for n in names:
            t = tasks.get(n)
            if t is None:
                cells.append("not run")
                continue
            met = (t.get("objective_truth") or {}).get("met")
            rels = [abs(e["rel"]) for e in t.get("errors", {}).values() if e.get("rel") is not None]
            worst = f", est {100 * max(rels):.1f}%" if rels else ""
            cells.append(("ok" if t["success"] else "FAIL") + ("/met" if met else "/NOT met"
                                                               if met is False else "") + worst)
        s = r["summary"]
        print(f"{r.get('seed')} | {' '.join(x.split('.')[-2] + '=' + x.split('=')[1] for x in r['sets']) or '-'} | "
              + " | ".join(cells) + f" | {s['sim_time_s']:.0f} | {s['fell']}")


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
