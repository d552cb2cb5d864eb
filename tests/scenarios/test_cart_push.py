"""The cart scenario: dual-arm push-pull of the cart (issue 4, push part).

Fast checks of the push planning (:mod:`csgc.strategies.push_path`), then short seeded
physics runs of the whole task (reach, grasp, push with the identification wiggle,
release, retreat) on a small task file: success, the resistance force and moment
against the simulator's truth, and the estimates following a changed truth (the
strategies never read it).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from csgc.control.footsteps import LEFT, RIGHT, Footstep, StepLimits, mid_feet_pose
from csgc.control.walking_schedule import GaitTiming
from csgc.strategies.push_path import (
    ObjectPath,
    T_planar,
    footsteps_following,
    planar_of,
    travel_duration,
)


def _speeds(path: ObjectPath) -> tuple[np.ndarray, np.ndarray]:
    t, P = np.asarray(path.t), np.asarray(path.poses)
    v = np.diff(P, axis=0) / np.diff(t)[:, None]
    return np.linalg.norm(v[:, :2], axis=1), np.abs(v[:, 2])


def test_travel_reaches_the_goal_within_the_speed():
    path = ObjectPath(2.0, (1.0, 0.0, 0.0)).hold(0.3).travel((2.5, 0.4, 0.2), 20.0, 1.0)
    assert np.allclose(path.end, (2.5, 0.4, 0.2))
    assert np.allclose(path.pose_at(100.0), (2.5, 0.4, 0.2))
    speed, _ = _speeds(path)
    cruise = math.hypot(1.5, 0.4) / 19.0  # the two 1 s ramps count half
    assert speed.max() == pytest.approx(cruise, rel=0.01)
    assert speed[0] < 1e-3 and speed[-1] < 1e-3  # starts and ends at rest
    assert path.speed_scale_at(12.0) == pytest.approx(1.0)
    assert path.segment_at(2.1) == "hold" and path.segment_at(12.0) == "travel"


def test_wiggle_turns_about_the_origin_and_back():
    A = math.radians(5.0)
    path = ObjectPath(0.0, (1.0, 0.5, 0.3)).wiggle(A, 4.0)
    P = np.asarray(path.poses)
    assert np.allclose(P[:, :2], (1.0, 0.5))  # the turning axis does not move
    assert P[:, 2].max() == pytest.approx(0.3 + A) and P[:, 2].min() == pytest.approx(0.3 - A)
    assert P[-1, 2] == pytest.approx(0.3)
    _, rate = _speeds(path)
    assert rate.max() == pytest.approx(1.875 * A / 1.0, rel=0.02)  # min-jerk peak, 1 s piece


def test_drive_in_the_object_frame_follows_an_arc():
    wz = math.radians(10.0)
    path = ObjectPath(0.0, (0.0, 0.0, 0.0)).drive((0.1, 0.0), wz, "object", 10.0, ramp_s=1e-3)
    x, y, yaw = path.end
    assert yaw == pytest.approx(wz * 10.0, rel=3e-3)  # first and last samples ramp
    R = 0.1 / wz  # circle of radius v / w, centred on (0, R)
    assert math.hypot(x, y - R) == pytest.approx(R, rel=3e-3)
    assert path.length_m() == pytest.approx(1.0, rel=3e-3)


def test_travel_duration_respects_speed_turn_rate_and_steps():
    lim, period = StepLimits(), 0.8
    assert travel_duration((0, 0, 0), (1.5, 0, 0), 0.1, 0.2, lim, period, 1.0) == pytest.approx(16.0)
    # sideways: the robot's lateral steps (0.8 x 0.06 m per 0.8 s) are the limit
    T = travel_duration((0, 0, 0), (0, 0.6, 0), 0.1, 0.2, lim, period, 1.0)
    assert T == pytest.approx(0.6 / (0.8 * lim.lateral_m) * period + 1.0)


def test_footsteps_follow_the_path_within_the_step_limits():
    lim, timing = StepLimits(), GaitTiming()
    feet = {LEFT: Footstep(LEFT, 0.0, 0.095, 0.0), RIGHT: Footstep(RIGHT, 0.0, -0.095, 0.0)}
    T_object_mid = np.linalg.inv(T_planar((1.0, 0.0, 0.0)))  # the robot 1 m behind the cart
    path = ObjectPath(0.0, (1.0, 0.0, 0.0)).hold(1.65).travel((2.5, 0.0, 0.1), 16.0, 1.0)
    steps = footsteps_following(path, T_object_mid, feet, 0.0, timing, lim.foot_spacing_m, 0.4)
    assert len(steps) >= 16
    sides = [s.side for s in steps]
    assert all(a != b for a, b in itertools.pairwise(sides))  # alternate
    prev = dict(feet)
    for s in steps:  # each step moves its foot at most two mid-feet increments
        d = np.hypot(s.x - prev[s.side].x, s.y - prev[s.side].y)
        assert d <= 2 * lim.forward_m + 1e-9
        prev[s.side] = s
    final = mid_feet_pose(prev[LEFT], prev[RIGHT])
    stance = planar_of(T_planar((2.5, 0.0, 0.1)) @ T_object_mid)  # 1 m behind, turned
    assert np.allclose(final, stance, atol=1e-6)


# ---------------------------------------------------------------------- physics
TASK = """\
csgc: 1
robot: hrp2box
objects:
  cart:
    kind: cart
    pose: {{xyz: [0.85, 0.0, 0.0], yaw_deg: 0}}
    size_m: [0.8, 0.5, 0.75]
    handle_height_m: 0.9
    sim: {{mass_kg: 12.0, resistance_force_n: {force}, resistance_moment_nm: {moment}}}
tasks:
  - name: push-cart
    object: cart
    primitives:
      - {{type: push-pull, arms: dual}}
    objective:
      move_by: {{xyz: [0.5, 0.0, 0.0]}}
      speed_mps: 0.1
      tolerance_m: 0.05
      time_limit_s: 60
"""


SLIP = "faults:\n  - {task: push-cart, phase: dbl-f-manip, at_s: 6.0, kind: grasp-slip, hand: left}\n"


def run_push(tmp_path, force: float, moment: float, faults: str = "", retry_budget: int = 0) -> dict:
    from csgc.compiler import CompileContext, compile_loaded, load_checked
    from csgc.runtime.executor import ExecutorLimits
    from csgc.runtime.runner import Runner, RunOptions

    f = tmp_path / "cart-push-short.yaml"
    f.write_text(TASK.format(force=force, moment=moment) + faults)
    ctx = CompileContext.default()
    loaded = load_checked(str(f), (), ctx)
    plan = compile_loaded(loaded, ctx)
    opts = RunOptions(out_dir=tmp_path / "run", seed=0,
                      limits=ExecutorLimits(retry_budget=retry_budget))
    return Runner(plan, loaded.model, opts).run()


@pytest.mark.physics
@pytest.mark.parametrize("force, moment", [(7.5, 0.8), (12.0, 1.4)])
def test_cart_push_estimates_follow_the_truth(tmp_path, force, moment):
    summary = run_push(tmp_path, force, moment)
    task = summary["tasks"][0]
    assert not summary["fell"]
    assert task["success"], task["reason"]
    est, truth = task["estimates"], task["truth"]
    assert truth["resistance_force_n"] == pytest.approx(force)  # the truth is the file's
    assert est["resistance_force_n"] == pytest.approx(force, rel=0.06)
    assert est["resistance_moment_model"] == "coulomb"
    assert est["resistance_moment_nm"] == pytest.approx(moment, rel=0.08)
    phases = [p["phase"] for p in task["phases"]]
    assert phases == ["sep1-manip", "sep1->dbl-f", "dbl-f-manip", "dbl-f->sep2", "sep2-manip"]


@pytest.mark.physics
def test_a_slipped_hand_is_noticed_and_the_push_resumes_to_the_same_goal(tmp_path):
    """The left hand's grip is pried open 6 s into the push (``grasp-slip``): the fingers
    leave the success posture, ``contact-lost``; the robot stops walking, releases, reaches
    and grasps again (recovery arcs), and the resumed push ends at the objective's goal,
    checked in the simulator (a resumed push must not add a whole ``move_by`` again)."""
    import json

    summary = run_push(tmp_path, 7.5, 0.8, faults=SLIP, retry_budget=1)
    task = summary["tasks"][0]
    assert not summary["fell"] and not summary["controller_failed"]
    assert task["success"], task["reason"]
    outcomes = [(p["phase"], p["outcome"]) for p in task["phases"]]
    assert outcomes == [("sep1-manip", "done"), ("sep1->dbl-f", "contact"),
                        ("dbl-f-manip", "contact-lost"), ("dbl-f->sep2", "released"),
                        ("sep2-manip", "retry"), ("sep1-manip", "done"),
                        ("sep1->dbl-f", "contact"), ("dbl-f-manip", "done"),
                        ("dbl-f->sep2", "released"), ("sep2-manip", "done")]
    events = [json.loads(line) for line in (tmp_path / "run" / "events.jsonl").read_text().splitlines()]
    slip = next(e for e in events if e["type"] == "fault_injected")
    lost = next(e for e in events if e["type"] == "contact_lost")
    assert slip["kind"] == "grasp-slip" and slip["was_holding"] == "cart"
    assert lost["hand"] == "left_hand" and 0.0 < lost["t"] - slip["t"] < 1.0
    assert task["objective_truth"]["met"], task["objective_truth"]
    est = task["estimates"]
    assert est["resistance_force_n"] == pytest.approx(7.5, rel=0.06)
    assert est["resistance_moment_nm"] == pytest.approx(0.8, rel=0.08)
