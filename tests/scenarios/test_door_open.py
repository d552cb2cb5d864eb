"""The door scenario: single-arm push-pull of a door with a failed-grasp recovery
(issue 4, door part; paper Sec. VI task 4, Fig. 8 (9)-(12), Fig. 9 gamma/delta).

Fast checks of the door geometry the strategies use (:mod:`csgc.strategies.kinds.door`),
then two short seeded physics runs of the whole task on a small task file (door opened
to 30 deg instead of 70):

* with the ``early-grasp`` fault: the first grasp is classified ``fail1``, the hand is
  released, the robot reaches and grasps again, and opens the door;
* with another truth (3x the hinge friction and damping) and no fault.

Both must succeed with the hinge angle estimated from the hand (never read from the
simulator) within a few degrees of the truth, and the pushing force must follow the
door's resistance.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from csgc.runtime.timeseries import read_timeseries
from csgc.strategies.kinds import ObjectBelief, behaviour_for

DOOR = {
    "kind": "door", "pose": {"xyz": [1.5, 0.0, 0.0], "yaw_deg": 0.0}, "width_m": 0.9,
    "height_m": 2.0, "thickness_m": 0.04, "hinge_side": "left", "opens": "push",
    "knob_height_m": 0.9, "knob_offset_m": 0.07, "max_open_deg": 100.0,
}


def test_hinge_angle_from_the_hand_inverts_the_knob_frame():
    kind, belief = behaviour_for("door"), ObjectBelief.from_model(DOOR)
    for deg in (0.0, 12.0, 45.0, 70.0):
        T = kind.knob_frame(DOOR, belief, math.radians(deg))
        assert math.degrees(kind.hinge_angle_from_hand(DOOR, belief, T)) == pytest.approx(deg, abs=1e-9)
        # the same frame as the generic grasp frames of the door kind
        assert np.allclose(T, belief.T_world_object() @ kind.T_object_grasp(DOOR, "front", math.radians(deg)))


def test_knob_tangent_is_the_knob_velocity_direction():
    kind, belief = behaviour_for("door"), ObjectBelief.from_model(DOOR)
    th, h = math.radians(30.0), 1e-6
    p0 = kind.knob_frame(DOOR, belief, th)[:3, 3]
    p1 = kind.knob_frame(DOOR, belief, th + h)[:3, 3]
    assert np.allclose(kind.knob_tangent(DOOR, belief, th), (p1 - p0) / np.linalg.norm(p1 - p0), atol=1e-6)


def test_stance_keeps_the_knob_ahead_and_beside_the_holding_hand():
    kind, belief = behaviour_for("door"), ObjectBelief.from_model(DOOR)
    for deg in (0.0, 30.0, 70.0):
        th = math.radians(deg)
        x, y, yaw = kind.stance_at(DOOR, belief, ("right_hand",), th)
        knob = kind.knob_frame(DOOR, belief, th)[:3, 3]
        c, s = math.cos(yaw), math.sin(yaw)
        ahead = c * (knob[0] - x) + s * (knob[1] - y)
        beside = -s * (knob[0] - x) + c * (knob[1] - y)
        assert ahead == pytest.approx(kind.reach_m)
        assert beside == pytest.approx(-kind.lateral_m)  # the right hand: knob to the right
        assert math.degrees(yaw) == pytest.approx(math.degrees(kind.heading_turn(th)))
    assert kind.heading_turn(math.radians(10.0)) == 0.0  # straight through the doorway first


# ---------------------------------------------------------------------- physics
TASK = """\
csgc: 1
robot: hrp2box
room: {{min_xy_m: [-1.0, -2.0], max_xy_m: [1.5, 2.0], wall_height_m: 2.5}}
objects:
  door:
    kind: door
    pose: {{xyz: [1.5, 0.0, 0.0], yaw_deg: 0}}
    width_m: 0.9
    height_m: 2.0
    hinge_side: left
    opens: push
    knob_height_m: 0.9
    knob_offset_m: 0.07
    sim: {{mass_kg: 10.0, hinge_damping: {damping}, hinge_friction_nm: {friction}}}
tasks:
  - name: open-door
    object: door
    primitives:
      - {{type: push-pull, arms: single, hand: right}}
    objective: {{hinge_deg: 30, tolerance_deg: 5, time_limit_s: 80}}
{faults}"""
FAULT = "faults:\n  - {task: open-door, phase: \"sep1->dbl-f\", kind: early-grasp}\n"
RUNS = {"fault": {"friction": 1.0, "damping": 2.0, "faults": FAULT},
        "stiff": {"friction": 3.0, "damping": 6.0, "faults": ""}}


def run_door(tmp_path, friction: float, damping: float, faults: str) -> tuple[dict, list, Path]:
    import json

    from csgc.compiler import CompileContext, compile_loaded, load_checked
    from csgc.runtime.executor import ExecutorLimits
    from csgc.runtime.runner import Runner, RunOptions

    f = tmp_path / "door-short.yaml"
    f.write_text(TASK.format(friction=friction, damping=damping, faults=faults))
    ctx = CompileContext.default()
    loaded = load_checked(str(f), (), ctx)
    plan = compile_loaded(loaded, ctx)
    opts = RunOptions(out_dir=tmp_path / "run", seed=0, limits=ExecutorLimits(retry_budget=1))
    summary = Runner(plan, loaded.model, opts).run()
    events = [json.loads(line) for line in (tmp_path / "run" / "events.jsonl").read_text().splitlines()]
    return summary, events, tmp_path / "run"


@pytest.fixture(scope="module")
def door_runs(tmp_path_factory):
    return {name: run_door(tmp_path_factory.mktemp(name), **kw) for name, kw in RUNS.items()}


def _check_opened(summary: dict, events: list, run_dir: Path) -> dict:
    task = summary["tasks"][0]
    assert not summary["fell"]
    assert task["success"], task["reason"]
    est, truth = task["estimates"], task["truth"]
    assert abs(truth["hinge_deg"] - 30.0) <= 5.0  # the objective, in the simulator, at the end
    # The estimate against the truth at the instant it was made (``door_opened``): after
    # it the hand opens and backs off and the leaf moves on by up to ~3 deg, which only
    # the objective check above can judge.
    t_est = next(e["t"] for e in reversed(events) if e["type"] == "door_opened")
    series = read_timeseries(run_dir)["truth/door/hinge_deg"]
    truth_then = float(np.interp(t_est, series[:, 0], series[:, 1]))
    assert est["hinge_deg"] == pytest.approx(truth_then, abs=2.0)
    # the door's resistance while it turned, from the wrist wrench about the believed
    # hinge (force and moment) with the leaf's inertia fitted out, against the
    # simulator's friction + damping x rate over the steps the leaf turned
    assert est["hinge_resistance_nm"] == pytest.approx(truth["hinge_resistance_nm"], rel=0.1)
    assert est["leaf_inertia_kgm2"] == pytest.approx(truth["leaf_inertia_kgm2"], rel=0.3)
    return task


@pytest.mark.physics
def test_failed_grasp_is_released_regrasped_and_the_door_opened(door_runs):
    summary, events, run_dir = door_runs["fault"]
    task = _check_opened(summary, events, run_dir)
    outcomes = [(p["phase"], p["outcome"]) for p in task["phases"]]
    assert outcomes[:4] == [("sep1-manip", "done"), ("sep1->dbl-f", "grasp-failed"),
                            ("dbl-f->sep2", "released"), ("sep2-manip", "retry")]
    assert outcomes[4:] == [("sep1-manip", "done"), ("sep1->dbl-f", "contact"),
                            ("dbl-f-manip", "done"), ("dbl-f->sep2", "released"),
                            ("sep2-manip", "done")]
    labels = [e["grasp_state"]["right_hand"] for e in events
              if e["type"] == "estimate" and "grasp_state" in e]
    assert labels == ["fail1", "success"]  # Fig. 9: closed on air, then a real grasp
    assert any(e["type"] == "fault_injected" and e["kind"] == "early-grasp" for e in events)


@pytest.mark.physics
def test_a_stiffer_door_is_opened_with_more_force(door_runs):
    stiff = _check_opened(*door_runs["stiff"])
    light = door_runs["fault"][0]["tasks"][0]
    assert stiff["truth"]["hinge_friction_nm"] == pytest.approx(3.0)  # the truth is the file's
    # The hinge friction alone needs f / r = 1.2 N (light) and 3.6 N (stiff) at the knob;
    # the measured hinge torque over the knob radius, and the reference following it,
    # grow with it.
    for key in ("pushing_force_measured_n", "operational_force_n", "hinge_resistance_nm"):
        f_light, f_stiff = light["estimates"][key], stiff["estimates"][key]
        assert f_stiff > f_light + 0.3, (key, f_light, f_stiff)
