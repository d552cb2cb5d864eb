"""Controller tick cost at 500 Hz and the whole closed loop's real-time factor.

    python bench/controller_tick.py [--seconds 8] [--control-dt 0.002] [--json]

Runs the closed loop (robot alone, walking 1 m) and reports the wall time of one
``ContactForceController.step`` (sensor frame in, joint targets out; the physics step and
sensor reading are not included): median, p99, their ratio to the control period, and the
real-time factor of the whole loop (physics + sensors + controller + recording). The
tick's and the loop's CPU time (thread time) are printed too: on a shared machine the
wall time includes waiting for a core.

The recorded sensor frames are then replayed through a fresh controller (same reset, same
walk command) without the physics in between (``replay_*``: CPU time per tick, best of
``--replays``): the controller's cost alone, less noisy, and without the cache misses the
physics step and the rest of the loop cause between ticks; the replayed commands are
checked equal to the loop's.

A second run of the same walk times the parts of one loop period outside the controller
(median wall and CPU time, and mean CPU time, per period): the physics substeps
(``mj_step``), the sensor reading (``read_sensors``) and the truth-based evaluation's
per-tick capture (``ClosedLoop._evaluate_zmp``: it keeps the raw reads; the ZMP and margin
are computed once at the end of the run, vectorised, and that share lands in ``rest``);
with the tick's mean CPU time they explain the loop's CPU
time per period (``rest_cpu_mean_ms``: the remainder: servo targets, recording...). That run is instrumented
(two clock reads per part), so its loop real-time factor is not reported.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np


def _timed(fn, wall: list, cpu: list):
    """``fn`` wrapped to append its wall and CPU (thread) time per call (s)."""

    def call(*args, **kwargs):
        w0, c0 = time.perf_counter(), time.thread_time()
        out = fn(*args, **kwargs)
        cpu.append(time.thread_time() - c0)
        wall.append(time.perf_counter() - w0)
        return out

    return call


def _walk(loop, seconds: float):
    from csgc.control.inputs import ControllerInputs, WalkCommand

    started = []

    def on_tick(lp, t):
        if not started:
            started.append(t)
            lp.controller.set_inputs(ControllerInputs(walk=WalkCommand(target_pose=(1.0, 0.0, 0.0))))

    return loop.run(seconds, on_tick)


def _ms(x) -> float:
    return float(x * 1e3)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=8.0, help="sim time (s)")
    ap.add_argument("--control-dt", type=float, default=0.002, help="s")
    ap.add_argument("--robot", default="hrp2box")
    ap.add_argument("--replays", type=int, default=3, help="replays of the recorded frames")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    import mujoco

    import csgc.runtime.closed_loop as closed_loop
    from csgc.robots import load_robot
    from csgc.runtime.closed_loop import ClosedLoop

    desc = load_robot(args.robot)

    # ---- run 1: the controller tick (wall from the loop's record, CPU here) and the RTF
    loop = ClosedLoop(desc, control_dt=args.control_dt)
    cpu: list[float] = []
    step = loop.controller.step
    frames, commands = [], []

    def timed_step(frame):  # CPU time of the tick too: on a shared machine wall time waits
        c0 = time.thread_time()
        q = step(frame)
        cpu.append(time.thread_time() - c0)
        frames.append(frame)
        commands.append(q)
        return q

    loop.controller.step = timed_step
    loop_cpu0 = time.thread_time()
    rec = _walk(loop, args.seconds)
    loop_cpu = time.thread_time() - loop_cpu0
    ticks = np.array(rec.tick_wall_s)
    out = {
        "control_dt_s": args.control_dt,
        "ticks": int(ticks.size),
        "tick_median_ms": _ms(np.median(ticks)),
        "tick_p99_ms": _ms(np.percentile(ticks, 99)),
        "tick_max_ms": _ms(ticks.max()),
        "median_over_period": float(np.median(ticks) / args.control_dt),
        "p99_over_period": float(np.percentile(ticks, 99) / args.control_dt),
        "tick_cpu_median_ms": _ms(np.median(cpu)),
        "tick_cpu_p99_ms": _ms(np.percentile(cpu, 99)),
        "tick_cpu_mean_ms": _ms(np.mean(cpu)),
        "loop_rtf": float(rec.sim_time_s / rec.wall_time_s),
        "loop_period_ms": _ms(rec.wall_time_s / max(len(rec.t), 1)),
        # the same from the loop's CPU time: what the loop would reach on a core of its own
        "loop_cpu_rtf": float(rec.sim_time_s / loop_cpu),
        "loop_period_cpu_ms": _ms(loop_cpu / max(len(rec.t), 1)),
        "fell": bool(rec.fell),
    }

    # ---- replay: the recorded frames through a fresh controller, nothing in between
    from csgc.control.inputs import ControllerInputs, WalkCommand

    replays = []
    for _ in range(max(args.replays, 0)):
        ctl = ClosedLoop(desc, control_dt=args.control_dt).controller  # same settle, same reset
        ctl.set_inputs(ControllerInputs(walk=WalkCommand(target_pose=(1.0, 0.0, 0.0))))
        times, same = [], True
        for frame, q_loop in zip(frames, commands):
            c0 = time.thread_time()
            q = ctl.step(frame)
            times.append(time.thread_time() - c0)
            same = same and np.array_equal(q, q_loop)
        if not same:
            raise RuntimeError("the replayed commands differ from the loop's")
        replays.append(np.array(times))
    if replays:
        best = min(replays, key=np.median)
        out["replay_tick_cpu_median_ms"] = _ms(np.median(best))
        out["replay_tick_cpu_p99_ms"] = _ms(np.percentile(best, 99))
        out["replay_tick_cpu_mean_ms"] = _ms(np.mean(best))

    # ---- run 2: the parts outside the controller, per loop period
    loop = ClosedLoop(desc, control_dt=args.control_dt)
    parts = {name: ([], []) for name in ("physics", "sensors", "evaluation")}
    mj_step, read_sensors = mujoco.mj_step, closed_loop.read_sensors
    physics_wall, physics_cpu = [], []
    mujoco.mj_step = _timed(mj_step, physics_wall, physics_cpu)
    closed_loop.read_sensors = _timed(read_sensors, *parts["sensors"])
    loop._evaluate_zmp = _timed(loop._evaluate_zmp, *parts["evaluation"])
    try:
        rec2 = _walk(loop, args.seconds)
    finally:
        mujoco.mj_step, closed_loop.read_sensors = mj_step, read_sensors
    n = max(len(rec2.t), 1)
    substeps = loop.substeps
    # per period: the substeps of one period summed
    for src, dst in ((physics_wall, parts["physics"][0]), (physics_cpu, parts["physics"][1])):
        a = np.array(src[: (len(src) // substeps) * substeps]).reshape(-1, substeps).sum(axis=1)
        dst.extend(a.tolist())
    for name, (wall, cpu_) in parts.items():
        out[f"{name}_median_ms"] = _ms(np.median(wall)) if wall else float("nan")
        out[f"{name}_cpu_median_ms"] = _ms(np.median(cpu_)) if cpu_ else float("nan")
        out[f"{name}_cpu_mean_ms"] = _ms(np.mean(cpu_)) if cpu_ else float("nan")
    # what the loop's CPU time per period leaves after the controller and the parts
    # (means, so they add up): writing the servo targets, recording, the fall check
    out["rest_cpu_mean_ms"] = out["loop_period_cpu_ms"] - out["tick_cpu_mean_ms"] - sum(
        out[f"{name}_cpu_mean_ms"] for name in parts)
    out["parts_ticks"] = n
    if args.json:
        print(json.dumps(out))
    else:
        for k, v in out.items():
            print(f"{k:>24}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
