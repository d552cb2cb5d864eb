"""Switching primitives on joint overload (issue 12 (c), paper Sec. V-C (c)).

A cart whose resistance one arm cannot hold: the single-arm push-pull (priority 1)
overloads the right shoulder (its measured torque above ``joint_overload.fraction`` of
its effort limit for ``hold_s``, robot.yaml), the robot releases, retreats and switches
to the dual-arm push-pull (priority 2) through the generated arc (Fig. 3 (3)), which
completes the push to the same goal, checked in the simulator's truth. A light cart is
pushed with one arm to the end: no switch. The resistances are drawn from ranges with
fixed seeds (hidden values: the strategies never read them).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from csgc.robots import load_robot

pytestmark = pytest.mark.physics

TASK = """\
csgc: 1
robot: hrp2box
objects:
  cart:
    kind: cart
    pose: {{xyz: [0.85, 0.0, 0.0], yaw_deg: 0}}
    size_m: [0.8, 0.5, 0.75]
    handle_height_m: 0.9
    sim: {{mass_kg: 30.0, resistance_force_n: {force}, resistance_moment_nm: {moment}}}
tasks:
  - name: push-cart
    object: cart
    primitives:
      - {{type: push-pull, arms: single, hand: right, priority: 1}}
      - {{type: push-pull, arms: dual, priority: 2}}
    objective:
      move_by: {{xyz: [0.5, 0.0, 0.0]}}
      speed_mps: 0.1
      tolerance_m: 0.05
      time_limit_s: 120
"""

HEAVY_N = (58.0, 70.0)
"""Resistance (N) one arm cannot hold (the shoulder above 0.45 of 80 N m) but two can."""
LIGHT_N = (5.0, 15.0)


def run_push(tmp_path, force: float, moment: float) -> tuple[dict, list[dict]]:
    from csgc.compiler import CompileContext, compile_loaded, load_checked
    from csgc.runtime.runner import Runner, RunOptions

    f = tmp_path / "cart-overload-short.yaml"
    f.write_text(TASK.format(force=force, moment=moment))
    ctx = CompileContext.default()
    loaded = load_checked(str(f), (), ctx)
    plan = compile_loaded(loaded, ctx)
    summary = Runner(plan, loaded.model, RunOptions(out_dir=tmp_path / "run", seed=0)).run()
    events = [json.loads(line)
              for line in (tmp_path / "run" / "events.jsonl").read_text().splitlines()]
    return summary, events


def test_a_cart_one_arm_cannot_hold_switches_to_two_arms(tmp_path):
    rng = np.random.default_rng(12)
    force, moment = rng.uniform(*HEAVY_N), rng.uniform(1.0, 2.5)
    summary, events = run_push(tmp_path, round(force, 2), round(moment, 2))
    task = summary["tasks"][0]
    assert not summary["fell"] and not summary["controller_failed"]
    assert task["success"], task["reason"]
    outcomes = [(p["phase"], p["outcome"]) for p in task["phases"]]
    single, dual = "single-push-pull/", "dual-push-pull/"
    assert outcomes == [
        (single + "sep1-manip", "done"), (single + "sep1->dbl-f", "contact"),
        (single + "dbl-f-manip", "joint-overload"), (single + "dbl-f->sep2", "released"),
        (single + "sep2-manip", "switch"), (dual + "sep1-manip", "done"),
        (dual + "sep1->dbl-f", "contact"), (dual + "dbl-f-manip", "done"),
        (dual + "dbl-f->sep2", "released"), (dual + "sep2-manip", "done")], (force, outcomes)
    fraction = load_robot("hrp2box").joint_overload.fraction
    (overload,) = [e for e in events if e["type"] == "joint_overload"]  # once, one arm
    assert overload["switch"] and overload["joint"].startswith("right_")
    assert overload["joint"].split("_", 1)[1] in (
        "shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow")
    est = task["estimates"]
    assert est["peak_torque_ratio_single_arm"] > fraction
    assert est["peak_torque_ratio_dual_arm"] < est["peak_torque_ratio_single_arm"]
    assert task["objective_truth"]["met"], (force, task["objective_truth"])


def test_a_light_cart_is_pushed_with_one_arm_to_the_end(tmp_path):
    rng = np.random.default_rng(5)
    force = rng.uniform(*LIGHT_N)
    summary, events = run_push(tmp_path, round(force, 2), 0.8)
    task = summary["tasks"][0]
    assert task["success"], task["reason"]
    assert [(p["phase"], p["outcome"]) for p in task["phases"]] == [
        (f"single-push-pull/{phase}", outcome) for phase, outcome in (
            ("sep1-manip", "done"), ("sep1->dbl-f", "contact"), ("dbl-f-manip", "done"),
            ("dbl-f->sep2", "released"), ("sep2-manip", "done"))]
    assert not [e for e in events if e["type"] == "joint_overload"]
    fraction = load_robot("hrp2box").joint_overload.fraction
    assert task["estimates"]["peak_torque_ratio_single_arm"] < fraction
    assert "peak_torque_ratio_dual_arm" not in task["estimates"]
    assert task["objective_truth"]["met"], task["objective_truth"]
