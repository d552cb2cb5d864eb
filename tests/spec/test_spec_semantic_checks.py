"""Cross-field checks and reference checks, reported together and located."""

from __future__ import annotations

import pytest

from csgc.spec import SpecError, check_references, load_task_text

HEAD = """csgc: 1
robot: hrp2box
objects:
  cart: {kind: cart, pose: {xyz: [1, 0, 0]}}
  basket: {kind: basket, pose: {xyz: [1, 1, 0]}}
  door: {kind: door, pose: {xyz: [3, 0, 0]}}
tasks:
"""
PRIMITIVES = {"push-pull": {"single", "dual"}, "lift-up": {"dual"}, "pivot": {"dual"}}


def task(name="t", obj="cart", prims="[{type: push-pull, arms: dual}]",
         objective="{move_by: {xyz: [1, 0, 0]}}"):
    return f"  - {{name: {name}, object: {obj}, primitives: {prims}, objective: {objective}}}\n"


def messages(text: str) -> list[str]:
    with pytest.raises(SpecError) as info:
        load_task_text(text, "f.yaml")
    return [d.message for d in info.value.diagnostics if d.is_error]


def test_a_valid_file_has_no_findings():
    text = HEAD + task() + task("carry", "basket", "[{type: lift-up, arms: dual}]",
                                "{place_on: {object: cart}}") + \
        task("open", "door", "[{type: push-pull, arms: single, hand: right}]", "{hinge_deg: 60}")
    loaded = load_task_text(text, "f.yaml")
    assert loaded.warnings == ()
    assert check_references(loaded, PRIMITIVES, ["hrp2box"]) == []


def test_semantic_errors_are_reported_even_with_type_errors_elsewhere():
    text = HEAD + task(objective="{move_by: {xyz: [1, 0, zero]}}") + task() + \
        task("u", "crat") + task("door-pose", "door", objective="{pose: {xyz: [1, 1, 0]}}")
    got = messages(text)
    assert "xyz: input should be a valid number, got the string 'zero'" in got
    assert "duplicate task name 't' (also tasks[0])" in got
    assert "unknown object 'crat'" in got
    assert "a door only turns about its hinge; 'pose' does not apply" in got


def test_hand_rules():
    assert messages(HEAD + task(prims="[{type: push-pull, arms: single, hand: null}]")) == [
        "a single-arm primitive needs a hand"]
    assert messages(HEAD + task(prims="[{type: push-pull, arms: dual, hand: right}]")) == [
        "'hand' is only for single-arm primitives (this one is dual-arm)"]
    # Two single-arm push-pulls with different hands are different primitives.
    load_task_text(HEAD + task(prims="[{type: push-pull, arms: single, hand: right}, "
                                     "{type: push-pull, arms: single, hand: left}]"), "f.yaml")


def test_objective_must_fit_the_primitives():
    got = messages(HEAD + task("c", "basket", "[{type: lift-up, arms: dual}]",
                               "{velocity: {vx_mps: 0.1, after_s: 5}}"))
    assert got == ["a velocity objective needs push-pull primitives only; this task also has "
                   "lift-up"]
    got = messages(HEAD + task("c", "basket", objective="{place_on: {object: door}}"))
    assert "place_on needs a lift-up primitive (the object must be carried)" in got
    assert "cannot place an object on the door 'door'" in got


def test_velocity_stop_condition_exactly_one():
    both = "{velocity: {vx_mps: 0.1, after_s: 5, distance_m: 1}}"
    assert messages(HEAD + task(objective=both)) == [
        "a velocity objective needs exactly one stop condition (after_s or distance_m), "
        "got after_s, distance_m"]
    zero = "{velocity: {after_s: 5}}"
    assert messages(HEAD + task(objective=zero)) == [
        "a velocity objective needs a non-zero velocity"]


def test_unused_objects_are_warnings_not_errors():
    loaded = load_task_text(HEAD + task(), "f.yaml")
    assert sorted(w.message for w in loaded.warnings) == [
        "object 'basket' is not used by any task", "object 'door' is not used by any task"]
    assert all(w.level == "warning" for w in loaded.warnings)


def test_fault_references():
    text = HEAD + task() + "faults:\n  - {task: tt, phase: p, kind: early-grasp}\n" \
        "  - {task: t, phase: p, kind: mass-change, object: baskt, delta_kg: 1}\n"
    assert messages(text) == ["fault names unknown task 'tt'", "unknown object 'baskt'"]


def test_reference_checks_locate_each_problem():
    text = HEAD.replace("hrp2box", "hrp3") + task(prims="[{type: pusch-pull, arms: dual}, "
                                                       "{type: pivot, arms: single, hand: left}]")
    loaded = load_task_text(text, "f.yaml")
    found = check_references(loaded, PRIMITIVES, ["hrp2box"])
    assert [(d.yaml_path, d.message) for d in found] == [
        ("robot", "unknown robot 'hrp3'"),
        ("tasks[0].primitives[0].type", "unknown primitive 'pusch-pull'"),
        ("tasks[0].primitives[1].arms", "primitive 'pivot' cannot be done single-arm"),
    ]
    assert found[1].hint.startswith("did you mean 'push-pull'?")
    line = text.splitlines()[found[1].line - 1]
    assert line[found[1].col - 1:].startswith("pusch-pull")
