"""The basket scenario: dual-arm lift-up, carry, put it on the cart.

Fast tests of the lift-up geometry (place pose on a support, the tilt about the line
through the hands, the grasp-slip check), and physics runs of the whole CSG on the
humanoid: the basket stands on a first cart (a stand: the hrp2box arms reach the bars
with the trunk upright only at handle heights of about 0.85-1.05 m, see
``BasketBehaviour``), is lifted (rising detected from the OE reaction force), its mass
and COM are estimated from the wrist wrenches, and it is carried to a second cart and
put down there. A second run with another true mass (``--set``) checks that the
estimate follows the simulator's truth, which the strategies never read.
"""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from csgc.strategies.kinds import ObjectBelief
from csgc.strategies.kinds.basket import BasketBehaviour, support_top_height
from csgc.strategies.lift import grip_lost, rotate_about_line

CART = {"kind": "cart", "size_m": [0.8, 0.5, 0.8], "deck_height_m": 0.8}


def test_place_pose_on_a_turned_cart():
    kind = BasketBehaviour()
    cart = ObjectBelief(1.0, -1.3, math.radians(90.0))
    goal = kind.place_pose(CART, cart, offset_xyz=(0.0, 0.2, 0.0), yaw_deg=-90.0)
    # cart y axis = world -x; the basket stands on the deck, facing world +x
    assert (goal.x, goal.y, goal.z) == pytest.approx((0.8, -1.3, 0.8))
    assert goal.yaw == pytest.approx(0.0, abs=1e-12)
    assert support_top_height({"size_m": [1.0, 1.0, 0.7]}) == 0.7


def test_basket_stance_faces_the_basket_from_its_minus_x_side():
    model = {"kind": "basket", "size_m": [0.3, 0.3, 0.25], "handles": {"spacing_m": 0.35, "height_m": 0.25}}
    kind = BasketBehaviour()
    x, y, yaw = kind.stance(model, ObjectBelief(0.8, -1.3, math.radians(30.0), 0.8), ("left_hand", "right_hand"))
    assert math.hypot(x - 0.8, y + 1.3) == pytest.approx(kind.reach_m)
    assert math.atan2(-1.3 - y, 0.8 - x) == pytest.approx(math.radians(30.0))
    assert yaw == pytest.approx(math.radians(30.0))
    deep = dict(model, size_m=[0.5, 0.3, 0.25])  # the trunk keeps clear of a deep basket
    x, y, _ = kind.stance(deep, ObjectBelief(0.8, 0.0, 0.0, 0.8), ("left_hand", "right_hand"))
    assert 0.8 - 0.25 - x == pytest.approx(kind.body_clearance_m)


def test_tilt_about_the_hands_line_keeps_the_hands_in_place():
    T = np.eye(4)
    T[:3, 3] = [0.3, 0.2, 1.0]
    pa, pb = np.array([0.3, -0.2, 1.0]), np.array([0.3, 0.2, 1.0])
    R = rotate_about_line(T, pa, pb, math.radians(10.0))
    assert np.allclose(R[:3, 3], T[:3, 3])
    # the approach axis (x) pitches down by 10 deg about +y
    assert R[:3, 0] == pytest.approx([math.cos(math.radians(10)), 0.0, -math.sin(math.radians(10))])
    off = np.eye(4)
    off[:3, 3] = [0.5, 0.0, 1.0]
    moved = rotate_about_line(off, pa, pb, math.radians(10.0))[:3, 3]
    assert np.linalg.norm(moved - [0.3, 0.0, 1.0]) == pytest.approx(0.2)  # distance to the line kept


def test_carry_stance_puts_the_held_basket_on_its_place():
    from csgc.strategies.lift import held_stance

    here = (0.56, 0.0, math.radians(10.0))
    # held 0.20 m ahead of the mid-feet (not the stance rule's 0.24 m), turned 5 deg more
    c, s = math.cos(here[2]), math.sin(here[2])
    held = ObjectBelief(0.56 + 0.2 * c, 0.2 * s, here[2] + math.radians(5.0), 0.9)
    goal = ObjectBelief(0.85, -1.3, 0.0, 0.8)
    x, y, yaw = held_stance(held, here, goal)
    assert yaw == pytest.approx(math.radians(-5.0))
    # from that stance the basket, carried rigidly, is on the goal
    assert (x + 0.2 * math.cos(yaw), y + 0.2 * math.sin(yaw)) == pytest.approx((0.85, -1.3))


def test_grip_is_lost_when_the_fingers_close_on_air_or_open():
    robot = SimpleNamespace(hands={"left_hand": SimpleNamespace(closed=[1.2, 1.2], open=[-0.2, -0.2])})
    grasp = {"left_hand": np.array([0.46, 0.46])}
    ctx = SimpleNamespace(robot=robot, frame=SimpleNamespace(hand_q={"left_hand": [0.50, 0.44]}))
    assert not grip_lost(ctx, ("left_hand",), grasp)
    ctx.frame.hand_q["left_hand"] = [1.0, 0.46]  # closed on air: the handle left
    assert grip_lost(ctx, ("left_hand",), grasp)
    ctx.frame.hand_q["left_hand"] = [0.46, 0.10]  # one jaw opened half way back: let go
    assert grip_lost(ctx, ("left_hand",), grasp)
    ctx.frame.hand_q["left_hand"] = [0.46, 0.20]  # a little looser: still held
    assert not grip_lost(ctx, ("left_hand",), grasp)


# ------------------------------------------------------------------------- physics
TASK = """\
csgc: 1
robot: hrp2box
objects:
  basket:
    kind: basket
    pose: {{xyz: [0.8, 0.0, 0.8], yaw_deg: 0}}
    size_m: [0.3, 0.3, 0.25]
    handles: {{spacing_m: 0.35, height_m: 0.25}}
    sim: {{mass_kg: 7.7, com_m: [0.03, 0.01, 0.10]}}
  stand:
    kind: cart
    pose: {{xyz: [1.03, 0.0, 0.0], yaw_deg: -90}}
    size_m: [0.8, 0.5, 0.8]
    deck_height_m: 0.8
    sim: {{mass_kg: 30.0, resistance_force_n: 30, resistance_moment_nm: 10}}
  cart:
    kind: cart
    pose: {{xyz: [1.05, {cart_y}, 0.0], yaw_deg: 90}}
    size_m: [0.8, 0.5, 0.8]
    deck_height_m: 0.8
    sim: {{mass_kg: 12.0, resistance_force_n: 7.5, resistance_moment_nm: 0.8}}
tasks:
  - name: carry-basket
    object: basket
    primitives:
      - {{type: lift-up, arms: dual}}
    objective:
      place_on: {{object: {support}, offset_xyz: {offset}, yaw_deg: {yaw}}}
      time_limit_s: 120
"""


PLACES = {  # support -> (offset in the support's frame, yaw): the basket at x ~ 0.8, facing +x
    "cart": ("[0.0, 0.2, 0.0]", -90),   # cart yaw 90: its y axis is world -x
    "stand": ("[0.0, -0.23, 0.0]", 90),  # stand yaw -90: its y axis is world +x
}


def _run(tmp_path: Path, support: str, cart_y: float, overrides=(), faults: str = "") -> tuple[dict, dict]:
    from csgc.compiler import CompileContext, compile_loaded, load_checked
    from csgc.runtime.executor import ExecutorLimits
    from csgc.runtime.runner import Runner, RunOptions

    path = tmp_path / f"basket-{support}.yaml"
    offset, yaw = PLACES[support]
    path.write_text(TASK.format(support=support, cart_y=cart_y, offset=offset, yaw=yaw) + faults)
    ctx = CompileContext.default()
    loaded = load_checked(path, tuple(overrides), ctx)
    plan = compile_loaded(loaded, ctx)
    runner = Runner(plan, loaded.model, RunOptions(out_dir=tmp_path / f"run-{support}",
                                                   limits=ExecutorLimits(retry_budget=0)))
    summary = runner.run()
    return summary, summary["tasks"][0], runner


def _grasp_offset_in_object(runner, model) -> np.ndarray:
    """Where the hands really closed on the bars minus where the robot believed they did
    (object frame, m, mean of both hands; from the simulator's welds, evaluation only).

    The robot knows the bars' position across the bar (the jaws centre it) but along a
    bar only through its own localisation: its estimate of the object frame, hence of
    the COM, is off by minus this offset.
    """
    import mujoco

    from csgc.sim.grasp import weld_name
    from csgc.strategies.kinds import behaviour_for

    m = runner.world.model
    kind = behaviour_for(model["kind"])
    offsets = []
    for h in ("left_hand", "right_hand"):
        eq = m.equality(weld_name(h, "basket")).id
        p_obj_in_link = m.eq_data[eq, 3:6]
        R_link_obj = np.zeros(9)
        mujoco.mju_quat2Mat(R_link_obj, m.eq_data[eq, 6:10])
        R_link_obj = R_link_obj.reshape(3, 3)
        p_grasp_in_link = np.array([0.0, 0.0, -0.113])  # robot.yaml grasp frame on the hand link
        p_true = R_link_obj.T @ (p_grasp_in_link - p_obj_in_link)
        offsets.append(p_true - kind.T_object_grasp(model, kind.handle_of(model, h))[:3, 3])
    return np.mean(offsets, axis=0)


@pytest.mark.physics
def test_lift_carry_and_put_on_the_cart(tmp_path):
    summary, task, runner = _run(tmp_path, "cart", -1.0)
    est, truth = task["estimates"], task["truth"]
    assert task["success"], task["reason"]
    assert not summary["fell"]
    assert est["rising_time_s"] is not None and est["landing_time_s"] > est["rising_time_s"]
    assert est["carried_m"] >= 0.95
    assert abs(est["mass_kg"] - truth["mass_kg"]) < 0.01 * truth["mass_kg"]
    com_err = np.subtract(est["com_m"], truth["com_m"])
    # across the bars (y) and vertically (tilted hold) the COM is the estimator's alone
    assert np.all(np.abs(com_err[1:]) < 0.005), com_err
    # along the bars the robot found the bars' ends by touch before closing (its odometry
    # had the hands ~4 cm off): the hands closed centred, the object frame is right
    offset = _grasp_offset_in_object(runner, runner.model.objects["basket"].known_model())
    assert abs(offset[0]) < 0.005, offset
    assert abs(com_err[0]) < 0.01, (com_err, offset)
    # the basket rests on the cart's deck (truth, for evaluation only)
    x, y, z, _ = truth["pose_xyz_yaw"]
    assert z == pytest.approx(0.8, abs=0.01)
    assert abs(y - (-1.0)) < 0.35  # within the deck's 0.8 m length along world y
    assert x + truth["com_m"][0] > 0.8 + 0.02  # its COM well inside the deck's near edge
    assert task["objective_truth"]["met"], task["objective_truth"]


@pytest.mark.physics
def test_mass_estimate_follows_the_true_mass(tmp_path):
    """Another true mass, put back on the stand (no walk): the estimate follows it."""
    _, task, _ = _run(tmp_path, "stand", -1.3, ["objects.basket.sim.mass_kg=4.0"])
    assert task["success"], task["reason"]
    assert task["truth"]["mass_kg"] == pytest.approx(4.0)
    assert abs(task["estimates"]["mass_kg"] - 4.0) < 0.04


@pytest.mark.physics
def test_a_hand_pried_open_while_rising_is_noticed_and_released(tmp_path):
    """``grasp-slip`` on the left hand 0.5 s into the rise: the hand encoders show the
    fingers opening back from their grasp angles, ``contact-lost`` from the rising phase
    (a transition between two held states has its recovery arc), release, and the retreat
    asks for a retry (the budget here is 0, so the task ends there, failed). The robot
    never publishes a mass from a one-handed lift (it carried on with 7 % off before)."""
    import json

    fault = ('faults:\n  - {task: carry-basket, phase: "dbl-f1->co", at_s: 0.5, '
             'kind: grasp-slip, hand: left}\n')
    summary, task, _ = _run(tmp_path, "cart", -1.0, faults=fault)
    assert not summary["fell"] and not summary["controller_failed"]
    outcomes = [(p["phase"], p["outcome"]) for p in task["phases"]]
    assert outcomes[3:] == [("dbl-f1->co", "contact-lost"), ("dbl-f2->sep2", "released"),
                            ("sep2-manip", "retry")], outcomes
    assert not task["success"] and "retry budget" in task["reason"]
    events = [json.loads(line) for line in
              (tmp_path / "run-cart" / "events.jsonl").read_text().splitlines()]
    slip = next(e for e in events if e["type"] == "fault_injected")
    lost = next(e for e in events if e["type"] == "contact_lost")
    assert 0.0 < lost["t"] - slip["t"] < 0.5
    assert task["estimates"].get("mass_kg") is None
