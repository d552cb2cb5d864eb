"""Controller tick cost at 500 Hz and the whole closed loop's real-time factor.

    python bench/controller_tick.py [--seconds 8] [--control-dt 0.002] [--json]

Runs the closed loop (robot alone, walking 1 m) and reports the wall time of one
``ContactForceController.step`` (sensor frame in, joint targets out; the physics step and
sensor reading are not included): median, p99, their ratio to the control period, and the
real-time factor of the whole loop (physics + sensors + controller + recording). The
tick's CPU time (thread time) is printed too: on a shared machine the wall time includes
waiting for a core.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=8.0, help="sim time (s)")
    ap.add_argument("--control-dt", type=float, default=0.002, help="s")
    ap.add_argument("--robot", default="hrp2box")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    from csgc.control.inputs import ControllerInputs, WalkCommand
    from csgc.robots import load_robot
    from csgc.runtime.closed_loop import ClosedLoop

    import time

    loop = ClosedLoop(load_robot(args.robot), control_dt=args.control_dt)
    started = []
    cpu = []
    step = loop.controller.step

    def timed_step(frame):  # CPU time of the tick too: on a shared machine wall time waits
        c0 = time.thread_time()
        q = step(frame)
        cpu.append(time.thread_time() - c0)
        return q

    loop.controller.step = timed_step

    def on_tick(lp, t):
        if not started:
            started.append(t)
            lp.controller.set_inputs(ControllerInputs(walk=WalkCommand(target_pose=(1.0, 0.0, 0.0))))

    rec = loop.run(args.seconds, on_tick)
    ticks = np.array(rec.tick_wall_s)
    out = {
        "control_dt_s": args.control_dt,
        "ticks": int(ticks.size),
        "tick_median_ms": float(np.median(ticks) * 1e3),
        "tick_p99_ms": float(np.percentile(ticks, 99) * 1e3),
        "tick_max_ms": float(ticks.max() * 1e3),
        "median_over_period": float(np.median(ticks) / args.control_dt),
        "p99_over_period": float(np.percentile(ticks, 99) / args.control_dt),
        "tick_cpu_median_ms": float(np.median(cpu) * 1e3),
        "tick_cpu_p99_ms": float(np.percentile(cpu, 99) * 1e3),
        "loop_rtf": float(rec.sim_time_s / rec.wall_time_s),
        "fell": bool(rec.fell),
    }
    if args.json:
        print(json.dumps(out))
    else:
        for k, v in out.items():
            print(f"{k:>20}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
