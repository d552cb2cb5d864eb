"""Record the controller's inputs and commands on three seeded walks; replay them later.

    python bench/controller_replay.py record FILE.pkl     # with the code to compare against
    python bench/controller_replay.py check FILE.pkl [--repeats 3]

A refactoring or speed-up of the controller should not change what it commands. ``record``
runs three seeded bench walks (1 m plain, 1 m against 20 N per hand, 1 m carrying 7.7 kg;
``csgc.runtime.closed_loop.walk_scenario``, seed 0) and keeps, per walk, the sensor
frame the controller was reset on, every input switch and every tick's sensor frame with
the joint command it produced. ``check`` feeds the same frames and input switches to a
fresh controller of the current code (no physics: the frames are the recorded ones) and
prints, per walk, the largest joint-command difference (rad) and the tick's CPU time
(median / mean / p99 of the per-tick minimum over ``--repeats`` replays, µs). The file is
a pickle of this machine's own run: load only files you recorded yourself.
"""

from __future__ import annotations

import argparse
import pickle
import sys
import time

import numpy as np

WALKS = ({"distance_m": 1.0}, {"distance_m": 1.0, "push_force_n": 20.0},
         {"distance_m": 1.0, "payload_kg": 7.7})


def record(path: str) -> None:
    from csgc.control.controller import ContactForceController
    from csgc.robots import load_robot
    from csgc.runtime.closed_loop import walk_scenario

    desc = load_robot("hrp2box")
    cls = ContactForceController
    original = cls.reset, cls.set_inputs, cls.step
    out = []
    try:
        for walk in WALKS:
            log: list = []
            resets: list = []

            def reset(self, frame, *args, _resets=resets, **kwargs):
                _resets.append((frame, args, kwargs))
                return original[0](self, frame, *args, **kwargs)

            def set_inputs(self, inputs, _log=log):
                _log.append(("inputs", inputs, None))
                return original[1](self, inputs)

            def step(self, frame, _log=log):
                q = original[2](self, frame)
                _log.append(("step", frame, np.array(q, copy=True)))
                return q

            cls.reset, cls.set_inputs, cls.step = reset, set_inputs, step
            metrics, _ = walk_scenario(desc, seed=0, **walk)
            print(walk, {k: round(v, 4) if isinstance(v, float) else v for k, v in metrics.items()})
            out.append((walk, resets[-1], log))
    finally:
        cls.reset, cls.set_inputs, cls.step = original
    with open(path, "wb") as f:
        pickle.dump(out, f)


def check(path: str, repeats: int) -> float:
    from csgc.control.controller import ContactForceController
    from csgc.robots import load_robot

    desc = load_robot("hrp2box")
    with open(path, "rb") as f:
        walks = pickle.load(f)
    worst = 0.0
    for walk, (frame0, args, kwargs), log in walks:
        runs, diff = [], 0.0
        for _ in range(max(repeats, 1)):
            ctl = ContactForceController(desc, 0.002)
            ctl.reset(frame0, *args, **kwargs)
            times = []
            for kind, obj, q_recorded in log:
                if kind == "inputs":
                    ctl.set_inputs(obj)
                    continue
                c0 = time.thread_time()
                q = ctl.step(obj)
                times.append(time.thread_time() - c0)
                diff = max(diff, float(np.max(np.abs(q - q_recorded))))
            runs.append(times)
        best = np.min(np.array(runs), axis=0) * 1e6
        worst = max(worst, diff)
        print(f"{walk}: {len(best)} ticks, max |dq| {diff:.3g} rad, tick CPU median "
              f"{np.median(best):.1f} / mean {np.mean(best):.1f} / p99 {np.percentile(best, 99):.1f} us")
    print(f"largest command difference: {worst:.3g} rad")
    return worst


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode", choices=("record", "check"))
    ap.add_argument("file")
    ap.add_argument("--repeats", type=int, default=3, help="replays per walk (check)")
    args = ap.parse_args(argv)
    if args.mode == "record":
        record(args.file)
    else:
        check(args.file, args.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
