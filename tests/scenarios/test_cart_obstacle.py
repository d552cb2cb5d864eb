"""The cart obstacle scenario (issue 12 (b-1)): a box the task file does not know stands on
the cart's way; the push finds it blocked from the wrist forces, stops without letting go,
estimates where the cart met it, goes around it and on to the goal in the same phase.

One short seeded physics run with the obstacle's position drawn from a range (the
robot's code never sees it: it is a ``faults`` entry, placed by the simulator). The
truth side (the contact times, the obstacle's true box) is read from the run's outputs
only (``contacts_truth`` and ``errors`` in the summary).
"""

from __future__ import annotations

import json
import math

import pytest

from csgc.benchkit.obstacle_draws import draw_obstacle_variant

TASK = """\
csgc: 1
robot: hrp2box
objects:
  cart:
    kind: cart
    pose: {{xyz: [1.0, 0.0, 0.0], yaw_deg: 0}}
    size_m: [0.8, 0.5, 0.75]
    handle_height_m: 0.9
    sim: {{mass_kg: 12.0, resistance_force_n: {force}, resistance_moment_nm: 0.8}}
tasks:
  - name: push-cart
    object: cart
    primitives:
      - {{type: push-pull, arms: dual}}
    objective:
      move_by: {{xyz: [{move}, 0.0, 0.0]}}
      speed_mps: 0.1
      tolerance_m: 0.05
      time_limit_s: 120
faults:
  - {{task: push-cart, phase: dbl-f-manip, at_s: 0.0, kind: obstacle,
     pose: {{xyz: [{ox}, {oy}, 0.0]}}, size_m: [{sx}, {sy}, 0.5]}}
"""


def run(tmp_path, values: dict) -> tuple[dict, list[dict]]:
    from csgc.compiler import CompileContext, compile_loaded, load_checked
    from csgc.runtime.runner import Runner, RunOptions

    f = tmp_path / "cart-obstacle-variant.yaml"
    f.write_text(TASK.format(**values))
    ctx = CompileContext.default()
    loaded = load_checked(str(f), (), ctx)
    plan = compile_loaded(loaded, ctx)
    summary = Runner(plan, loaded.model, RunOptions(out_dir=tmp_path / "run", seed=0)).run()
    events = [json.loads(line) for line in
              (tmp_path / "run" / "events.jsonl").read_text().splitlines()]
    return summary, events


def obstacle_contacts(task: dict) -> list[dict]:
    """The truth's contact intervals of the cart with the fault's obstacle (summary)."""
    return [c for c in task["contacts_truth"]
            if any(p.startswith("world/fault_obstacle") for p in c["parts"])]


@pytest.mark.physics
def test_the_push_goes_around_an_unknown_obstacle_to_its_goal(tmp_path):
    values = draw_obstacle_variant(4)
    summary, events = run(tmp_path, values)
    task = summary["tasks"][0]
    assert not summary["fell"] and not summary["controller_failed"]
    assert task["success"], task["reason"]
    assert task["objective_truth"]["met"], task["objective_truth"]
    # no phase switch: the push phase is visited once and ends done
    outcomes = [(p["phase"], p["outcome"]) for p in task["phases"]]
    assert outcomes == [("sep1-manip", "done"), ("sep1->dbl-f", "contact"),
                        ("dbl-f-manip", "done"), ("dbl-f->sep2", "released"),
                        ("sep2-manip", "done")]
    kinds = [e["type"] for e in events]
    assert kinds.count("push_blocked") == 1 and kinds.count("push_replanned") == 1
    blocked = next(e for e in events if e["type"] == "push_blocked")
    est = next(e for e in events if e["type"] == "obstacle_estimated")
    replan = next(e for e in events if e["type"] == "push_replanned")
    assert blocked["t"] == est["t"] == replan["t"]
    # detected within a second of the true contact, from the wrist forces; the cart
    # touched the obstacle once (the detour kept it clear)
    touches = obstacle_contacts(task)
    assert len(touches) == 1, touches
    assert 0.0 < blocked["t"] - touches[0]["t_start_s"] < 1.0
    assert blocked["push_force_n"] > blocked["expected_n"] + blocked["bound_n"]
    # the estimated contact point lies on the obstacle within its stated bounds (the
    # error is the distance to the true box, summary side)
    err = task["errors"]["obstacle_xy_m"]["abs"]
    assert err <= math.hypot(est["along_bound_m"], est["lateral_bound_m"])
    assert err < 0.05
    assert replan["min_clearance_m"] >= 0.079
    assert task["estimates"]["resistance_force_n"] == pytest.approx(values["force"], rel=0.1)
