"""Whole-run speed of the bundled task files: real-time factor and where the time goes.

    python bench/run_speed.py [FILE ...] [--include-paper] [--set PATH=VALUE ...] [--json]

Runs each FILE (default: every ``tasks/*.yaml`` but ``paper-experiment.yaml``, which
takes minutes; ``--include-paper`` adds it) once, each in its own process (a fresh
interpreter: one run's caches and imports do not help the next), with seed 0 and the
file's settings (``--set run.control_hz=250`` to try another control rate), and prints
one table: sim time (s), wall time (s), process CPU time (s), the real-time factor on
wall and on CPU time, and each part's share of the run's time.

How the shares are measured: instrumented timers (``time.perf_counter`` and
``time.process_time``) wrapped around the calls of each part, exclusive of the parts
called inside them (a timer stack: an estimator's ``update`` called from a strategy's
``tick`` counts as estimator time, not strategy time):

- ``controller``: ``ContactForceController.step``;
- ``strategies``: ``TaskExecutor.tick`` (the phase's strategy: Motion Generator,
  Transition Condition, beliefs), minus the estimators;
- ``estimators``: every public method of every ``csgc.estimators`` estimator class
  (``update``, ``estimate``, ``classify``, ...), wherever it is called from;
- ``physics``: ``World.step`` (MuJoCo's ``mj_step``, the objects' before-step hooks),
  without the grasp supervisor;
- ``grasp``: the simulator-side grasp supervisor (``GraspSupervisor.update``, every
  physics step);
- ``sensors``: ``World.sensors`` and the wrist zeroing's ``correct``;
- ``logging``: the time series, the replay rows, events and summaries
  (``Runner._log_sample``, ``ReplayRecorder.maybe_record``, ``RunLog.event``,
  ``RunLog.write_summary``, ``RunLog.close``);
- ``other``: the rest of the run loop (fault schedule, sightings, the odometry map,
  progress).

The shares are of the instrumented run's wall time (``wall_share``) and CPU time
(``cpu_share``); the timers cost about 1-2 us a call, a few per cent of the run, so the
RTF columns come from the same instrumented run and are slightly pessimistic. On a
shared machine wall time includes waiting for a core: the CPU figures are the steadier.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAPER = "paper-experiment.yaml"
PARTS = ("controller", "strategies", "estimators", "physics", "grasp", "sensors", "logging",
         "other")


class _Timers:
    """Exclusive wall and CPU time per part, with a stack for nested calls."""

    def __init__(self) -> None:
        self.wall = dict.fromkeys(PARTS, 0.0)
        self.cpu = dict.fromkeys(PARTS, 0.0)
        self._stack: list[list] = []  # [part, wall0, cpu0, child wall, child cpu]

    def wrap(self, fn, part: str):
        stack, wall, cpu = self._stack, self.wall, self.cpu
        pc, pt = time.perf_counter, time.process_time

        def timed(*args, **kwargs):
            stack.append([part, pc(), pt(), 0.0, 0.0])
            try:
                return fn(*args, **kwargs)
            finally:
                _, w0, c0, cw, cc = stack.pop()
                dw, dc = pc() - w0, pt() - c0
                wall[part] += dw - cw
                cpu[part] += dc - cc
                if stack:
                    stack[-1][3] += dw
                    stack[-1][4] += dc

        timed.__wrapped__ = fn
        return timed


def _instrument(timers: _Timers) -> None:
    """Wrap the parts' classes (this process only: a benchmark, not the product)."""
    import inspect

    import csgc.estimators as est_pkg
    from csgc.control.controller import ContactForceController
    from csgc.control.wrist_offsets import WristOffsets
    from csgc.estimators.base import Estimator
    from csgc.runtime.executor import TaskExecutor
    from csgc.runtime.replay_log import ReplayRecorder
    from csgc.runtime.run_log import RunLog
    from csgc.runtime.runner import Runner
    from csgc.sim.grasp import GraspSupervisor
    from csgc.sim.world import World

    def patch(cls, name, part):
        setattr(cls, name, timers.wrap(getattr(cls, name), part))

    patch(ContactForceController, "step", "controller")
    patch(TaskExecutor, "tick", "strategies")
    patch(World, "step", "physics")
    patch(GraspSupervisor, "update", "grasp")
    patch(World, "sensors", "sensors")
    patch(WristOffsets, "correct", "sensors")
    for name in ("_log_sample",):
        patch(Runner, name, "logging")
    patch(ReplayRecorder, "maybe_record", "logging")
    for name in ("event", "write_summary", "close"):
        patch(RunLog, name, "logging")
    seen = set()
    for mod_name in dir(est_pkg):
        obj = getattr(est_pkg, mod_name)
        mods = [obj] if inspect.ismodule(obj) else []
        for mod in mods:
            for _, cls in inspect.getmembers(mod, inspect.isclass):
                if not cls.__module__.startswith("csgc.estimators") or cls in seen:
                    continue
                seen.add(cls)
                for attr, value in list(vars(cls).items()):
                    if attr.startswith("_") or not inspect.isfunction(value):
                        continue
                    setattr(cls, attr, timers.wrap(value, "estimators"))
    assert Estimator in seen


def measure_one(file: Path, sets: list[str]) -> dict:
    """Run ``file`` in this process with the timers; the figures of its table row."""
    import csgc.estimators  # noqa: F401
    import pkgutil
    import importlib

    for info in pkgutil.iter_modules(csgc.estimators.__path__):
        importlib.import_module(f"csgc.estimators.{info.name}")
    timers = _Timers()
    _instrument(timers)
    from csgc.compiler import CompileContext, compile_loaded, load_checked
    from csgc.runtime.runner import Runner, RunOptions

    ctx = CompileContext.default()
    loaded = load_checked(file, sets, ctx)
    plan = compile_loaded(loaded, ctx)
    out = Path(tempfile.mkdtemp(prefix="csgc-speed-"))
    runner = Runner(plan, loaded.model, RunOptions(out_dir=out))
    w0, c0 = time.perf_counter(), time.process_time()
    summary = runner.run()
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    timers.wall["other"] = wall - sum(v for k, v in timers.wall.items() if k != "other")
    timers.cpu["other"] = cpu - sum(v for k, v in timers.cpu.items() if k != "other")
    sim = float(summary["sim_time_s"])
    tasks = summary["tasks"]
    return {
        "file": file.name,
        "control_hz": float(plan.settings.get("control_hz", 500.0)) if plan.settings else 500.0,
        "sim_s": sim, "wall_s": wall, "cpu_s": cpu,
        "rtf_wall": sim / wall if wall > 0 else None,
        "rtf_cpu": sim / cpu if cpu > 0 else None,
        "wall_share": {k: v / wall for k, v in timers.wall.items()},
        "cpu_share": {k: v / cpu for k, v in timers.cpu.items()},
        "tasks_ok": sum(bool(t["success"]) for t in tasks), "tasks": len(tasks),
        "objectives_met": sum(bool(t.get("objective_truth", {}).get("met")) for t in tasks),
        "fell": bool(summary["fell"]),
        "quality": [{"task": t["name"], "success": bool(t["success"]),
                     "objective_truth": t.get("objective_truth", {}),
                     "estimate_rel_errors": {k: v.get("rel") for k, v in t["errors"].items()
                                             if isinstance(v, dict)},
                     "estimates": {k: v for k, v in t["estimates"].items()
                                   if isinstance(v, (int, float)) and not isinstance(v, bool)}}
                    for t in tasks],
        "run_dir": str(out),
    }


def _files(args) -> list[Path]:
    if args.files:
        return [Path(f) for f in args.files]
    files = sorted((ROOT / "tasks").glob("*.yaml"))
    return [f for f in files if f.name != PAPER or args.include_paper]


def _table(rows: list[dict]) -> str:
    parts = list(PARTS)
    head = ("| file | Hz | sim s | wall s | CPU s | RTF wall | RTF CPU | "
            + " | ".join(parts) + " | tasks ok / met |")
    lines = [head, "|---|" + "---:|" * (6 + len(parts)) + "---|"]
    for r in rows:
        sh = r["cpu_share"]
        lines.append(
            f"| {r['file']} | {r['control_hz']:g} | {r['sim_s']:.1f} | {r['wall_s']:.1f} | "
            f"{r['cpu_s']:.1f} | {r['rtf_wall']:.2f} | {r['rtf_cpu']:.2f} | "
            + " | ".join(f"{100 * sh[p]:.0f} %" for p in parts)
            + f" | {r['tasks_ok']}/{r['objectives_met']} of "
              f"{r['tasks']}{' FELL' if r['fell'] else ''} |")
    return "\n".join(lines)


def _quality(rows: list[dict]) -> str:
    """Per file and task: the objective's error in truth and each estimate's error."""
    lines = ["| file | task | objective in truth | estimate errors (absolute, relative to truth) |",
             "|---|---|---|---|"]
    for r in rows:
        for q in r["quality"]:
            o = q["objective_truth"]
            obj = ", ".join(f"{k.replace('_error', '')} {v:.3g}" for k, v in o.items()
                            if k.endswith("_error_m") or k.endswith("_error_deg"))
            obj = f"{'met' if o.get('met') else 'NOT met'}: {obj}"
            est = ", ".join(f"{k} {100 * v:.2f} %" if v is not None else f"{k} -"
                            for k, v in q["estimate_rel_errors"].items())
            lines.append(f"| {r['file']} | {q['task']} | {obj} | {est} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*", help="task files (default: tasks/*.yaml)")
    ap.add_argument("--include-paper", action="store_true",
                    help=f"also run tasks/{PAPER} (minutes)")
    ap.add_argument("--set", dest="sets", action="append", default=[],
                    help="--set PATH=VALUE for every file (e.g. run.control_hz=250)")
    ap.add_argument("--json", action="store_true", help="print the rows as one JSON list")
    ap.add_argument("--one", help=argparse.SUPPRESS)  # the child process: one file, JSON
    args = ap.parse_args(argv)
    if args.one:
        print(json.dumps(measure_one(Path(args.one), args.sets)))
        return 0
    rows = []
    for f in _files(args):
        cmd = [sys.executable, __file__, "--one", str(f)]
        for s in args.sets:
            cmd += ["--set", s]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            print(proc.stderr, file=sys.stderr)
            return 1
        rows.append(json.loads(proc.stdout.strip().splitlines()[-1]))
        if not args.json:
            print(f"{f.name}: RTF {rows[-1]['rtf_wall']:.2f} wall / "
                  f"{rows[-1]['rtf_cpu']:.2f} CPU", file=sys.stderr)
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        print("shares of the run's CPU time; RTF = sim s / wall s and sim s / CPU s")
        print(_table(rows))
        print()
        print(_quality(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
