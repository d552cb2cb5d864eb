"""The paper's experiment end to end (Sec. VI, tasks/paper-experiment.yaml): five tasks in
one room, run once (seed 0, ~10 min of simulated time, several minutes of wall time).

Each task must be needed by the next and done in simulator truth, with no fall:
the cart pushed, the basket put on it, the shelf pushed until it tumbles and then
pivoted out of the cart's corridor, the door opened after a failed first grasp, the cart
pushed with the basket through the doorway out of the room. Task 5's resistance is
estimated again, higher than task 1's since the cart carries the basket.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FILE = ROOT / "tasks" / "paper-experiment.yaml"
CORRIDOR_HALF_WIDTH_M = 0.35  # the cart's 0.5 m + 0.2 m, about y = 0 (see the task file)

# one run shared by every test here: they go to one xdist worker (--dist loadgroup)
pytestmark = [pytest.mark.physics, pytest.mark.xdist_group("paper-experiment")]


@pytest.fixture(scope="module")
def experiment(tmp_path_factory):
    from csgc.compiler import CompileContext, compile_loaded, load_checked
    from csgc.runtime.runner import Runner, RunOptions

    out = tmp_path_factory.mktemp("paper") / "run"
    ctx = CompileContext.default()
    loaded = load_checked(str(FILE), (), ctx)
    plan = compile_loaded(loaded, ctx)
    runner = Runner(plan, loaded.model, RunOptions(out_dir=out, seed=0))
    summary = runner.run()
    events = [json.loads(line) for line in (out / "events.jsonl").read_text().splitlines()]
    world_end = runner.world.truth()
    return summary, events, world_end, loaded.model


def _task(summary, name):
    return next(t for t in summary["tasks"] if t["name"] == name)


def test_all_five_tasks_succeed_in_truth_without_a_fall_within_15_minutes(experiment):
    summary, _, _, _ = experiment
    assert not summary["fell"]
    assert [t["name"] for t in summary["tasks"]] == [
        "push-empty-cart", "carry-basket-onto-cart", "move-shelf", "open-door", "push-cart-out"]
    for t in summary["tasks"]:
        assert t["success"], (t["name"], t["reason"])
        assert t["objective_truth"]["met"], (t["name"], t["objective_truth"])
    assert summary["sim_time_s"] <= 900.0


def test_the_shelf_tumbled_was_pivoted_and_left_the_corridor(experiment):
    summary, events, _, model = experiment
    shelf = [e for e in events if e.get("task") == "move-shelf"]
    outcomes = [e.get("outcome") for e in shelf if e["type"] == "phase_left"]
    assert "tumbling" in outcomes  # push-pull first, the detector switched to the pivot
    entered = [e["phase"] for e in shelf if e["type"] == "phase_entered"]
    assert any("dbl-p" in p or "dbl-l" in p for p in entered)  # pivoted on a corner
    x, y, _, yaw = _task(summary, "move-shelf")["truth"]["pose_xyz_yaw"]
    depth, width, _ = model.objects["shelf"].size_m
    # the footprint's extent across the corridor, at its true yaw
    c, s = abs(math.cos(math.radians(yaw))), abs(math.sin(math.radians(yaw)))
    half_y = 0.5 * (depth * s + width * c)
    assert y - half_y > CORRIDOR_HALF_WIDTH_M


def test_the_first_knob_grasp_failed_and_the_second_opened_the_door(experiment):
    _, events, _, _ = experiment
    door = [e for e in events if e.get("task") == "open-door"]
    outcomes = [e.get("outcome") for e in door if e["type"] == "phase_left"]
    assert outcomes.index("grasp-failed") < outcomes.index("contact")
    assert "retry" in outcomes


def test_the_cart_left_the_room_with_the_basket_on_board(experiment):
    summary, _, world_end, model = experiment
    cart = world_end["cart"]["pose_xyz_yaw"]
    basket = world_end["basket"]["pose_xyz_yaw"]
    length = model.objects["cart"].size_m[0]
    wall_outer_face = model.room.max_xy_m[0] + 0.05
    assert cart[0] - length / 2 > wall_outer_face
    assert basket[2] > 0.7  # still on the deck (0.75 m)
    assert math.hypot(basket[0] - cart[0], basket[1] - cart[1]) < 0.2
    check = _task(summary, "push-cart-out")["objective_truth"]
    assert check["outside_room"] and check["loads"] == {"basket": True}


def test_task_5_resistance_is_estimated_again_and_higher_with_the_basket(experiment):
    summary, _, _, _ = experiment
    t1, t5 = _task(summary, "push-empty-cart"), _task(summary, "push-cart-out")
    f1, f5 = t1["estimates"]["resistance_force_n"], t5["estimates"]["resistance_force_n"]
    assert f5 > 1.3 * f1
    for t in (t1, t5):
        assert abs(t["errors"]["resistance_force_n"]["rel"]) < 0.05
        assert abs(t["errors"]["resistance_moment_nm"]["rel"]) < 0.10



def test_the_reach_locates_each_object_by_sight_at_its_stance(experiment):
    _, events, _, _ = experiment
    for task in ("push-empty-cart", "carry-basket-onto-cart", "move-shelf", "open-door",
                 "push-cart-out"):
        seen = [e for e in events if e.get("task") == task and e["type"] == "belief_relocalised"
                and e.get("by") == "vision"]
        assert seen, task
        assert all(e["n"] >= 3 and e["spread_m"] < 0.03 for e in seen)
    # the knob where the camera put it: the hand met it within a centimetre
    (touch,) = [e for e in events if e.get("by") == "knob-touch"]
    assert math.hypot(*touch["shift_m"]) < 0.01


def test_the_cart_touched_the_door_leaf_and_the_push_noticed_it(experiment):
    """Recovery (a): the cart meets the open leaf in the doorway (truth), the push tells
    it from the wrist-force error within 1.5 s and keeps its Objective Motion."""
    summary, events, _, _ = experiment
    t5 = _task(summary, "push-cart-out")
    leaf = [c for c in t5["contacts_truth"] if "door/door" in c["parts"]]
    assert leaf, "the cart never touched the door leaf"
    detected = [e for e in events if e["type"] == "unexpected_contact"]
    assert [e["task"] for e in detected] == ["push-cart-out"]
    assert leaf[0]["t_start_s"] <= detected[0]["t"] <= leaf[0]["t_start_s"] + 1.5
    assert detected[0]["objective_changed"] is False
    # task 1 touched nothing, and nothing was detected there
    assert _task(summary, "push-empty-cart")["contacts_truth"] == []
