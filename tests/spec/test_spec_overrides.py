"""``--set`` overrides: applied before validation, typed as YAML, errors located."""

from __future__ import annotations

from pathlib import Path

import pytest

from csgc.spec import SpecError, format_text, load_task_file
from csgc.spec.overrides import parse_override

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "tasks" / "paper-experiment.yaml"
BASKET = ROOT / "tasks" / "basket-carry.yaml"


def errors_of(path: Path, overrides: list[str]) -> list:
    with pytest.raises(SpecError) as info:
        load_task_file(path, overrides)
    return [d for d in info.value.diagnostics if d.is_error]


def test_nested_value_is_set_and_typed():
    loaded = load_task_file(PAPER, ["objects.basket.sim.mass_kg=5.3"])
    assert loaded.model.objects["basket"].sim.mass_kg == 5.3
    assert load_task_file(PAPER).model.objects["basket"].sim.mass_kg == 7.7


def test_list_index_in_both_spellings():
    a = load_task_file(PAPER, ["tasks.3.objective.hinge_deg=60"]).model
    b = load_task_file(PAPER, ["tasks[3].objective.hinge_deg=60"]).model
    assert a.tasks[3].objective.hinge_deg == b.tasks[3].objective.hinge_deg == 60


def test_yaml_typed_values():
    loaded = load_task_file(PAPER, [
        "objects.basket.sim.com_m=[0.0, 0.0, 0.1]",
        "tasks.3.primitives.0.hand=left",
        "tasks.0.objective={move_by: {xyz: [2.0, 0, 0]}, speed_mps: 0.2}",
        "run.seed=42",
    ])
    model = loaded.model
    assert model.objects["basket"].sim.com_m == (0.0, 0.0, 0.1)
    assert model.tasks[3].primitives[0].hand == "left"
    assert model.tasks[0].objective.move_by.xyz == (2.0, 0.0, 0.0)
    assert model.tasks[0].objective.speed_mps == 0.2
    assert model.tasks[0].objective.time_limit_s is None  # the whole mapping was replaced
    assert model.run.seed == 42


def test_missing_optional_blocks_are_created():
    # shelf-move.yaml has no run: block and basket-carry.yaml's cart has no handle key.
    loaded = load_task_file(ROOT / "tasks" / "shelf-move.yaml",
                            ["run.seed=7", "objects.shelf.sim.friction=0.3"])
    assert loaded.model.run.seed == 7
    assert loaded.model.objects["shelf"].sim.friction == 0.3
    loaded = load_task_file(BASKET, ["objects.cart.handle_height_m=1.0"])
    assert loaded.model.objects["cart"].handle_height_m == 1.0


def test_overrides_apply_in_order():
    loaded = load_task_file(PAPER, ["run.seed=1", "run.seed=2"])
    assert loaded.model.run.seed == 2
    assert loaded.overrides == ("run.seed=1", "run.seed=2")


def test_overridden_value_is_located_in_the_override():
    expr = "objects.basket.sim.mass_kg=5.3"
    loaded = load_task_file(PAPER, [expr])
    loc = loaded.location(("objects", "basket", "sim", "mass_kg"))
    assert (loc.file, loc.line, loc.col) == (f"<--set {expr}>", 1, expr.index("=") + 2)
    # Untouched nodes still point into the file.
    assert loaded.location(("objects", "cart")).file == str(PAPER)


def test_bad_value_is_reported_like_a_file_error():
    expr = "objects.basket.sim.mass_kg=heavy"
    (d,) = errors_of(PAPER, [expr])
    assert d.file == f"<--set {expr}>" and d.line == 1 and d.col == expr.index("=") + 2
    assert d.yaml_path == "objects.basket.sim.mass_kg"
    assert "valid number" in d.message and "'heavy'" in d.message


def test_bad_value_inside_a_list_points_at_the_item():
    expr = "objects.basket.sim.com_m=[0.0, x, 0.1]"
    (d,) = errors_of(PAPER, [expr])
    assert d.col == expr.index("x") + 1 and d.yaml_path == "objects.basket.sim.com_m[1]"


def test_overrides_are_validated_by_the_semantic_checks_too():
    errors = errors_of(PAPER, ["tasks.0.primitives.0.arms=single"])
    assert [d.message for d in errors] == ["a single-arm primitive needs a hand"]
    errors = errors_of(PAPER, ["tasks.3.objective.hinge_deg=170"])
    assert "beyond the door's max_open_deg" in errors[0].message


def test_unknown_key_lists_valid_keys():
    (d,) = errors_of(PAPER, ["objects.basket.sim.mas_kg=5.3"])
    assert d.message == "unknown key 'mas_kg' in objects.basket.sim"
    assert d.hint == "did you mean 'mass_kg'? known: com_m, mass_kg"
    assert d.col == len("objects.basket.sim.") + 1


def test_unknown_key_at_top_level_and_kind_dependent_keys():
    (d,) = errors_of(PAPER, ["robto=x"])
    assert "did you mean 'robot'" in d.hint
    (d,) = errors_of(PAPER, ["objects.door.sim.friction=1"])  # a shelf key, not a door key
    assert "hinge_friction_nm" in d.hint


def test_index_out_of_range_and_not_an_index():
    (d,) = errors_of(PAPER, ["tasks.9.objective.hinge_deg=60"])
    assert d.message == "index 9 is out of range for 'tasks' (5 item(s))"
    assert d.hint == "valid indices: 0..4"
    (d,) = errors_of(PAPER, ["tasks.first.name=x"])
    assert "expected an index" in d.message


def test_cannot_descend_into_a_scalar():
    (d,) = errors_of(PAPER, ["robot.name=x"])
    assert "holds a single value" in d.message


@pytest.mark.parametrize("expr", ["noequals", "=1", "a..b=1", "tasks.=1", ".a=1"])
def test_malformed_expressions(expr: str):
    errors = errors_of(PAPER, [expr])
    assert len(errors) == 1 and errors[0].file == f"<--set {expr}>"
    assert format_text(errors[0]).startswith(f"<--set {expr}>:1:")


def test_invalid_yaml_value_is_located_in_the_override():
    expr = "run.seed=[1, 2"
    (d,) = errors_of(PAPER, [expr])
    assert d.file == f"<--set {expr}>" and "YAML syntax error" in d.message
    assert d.col > expr.index("=")


def test_all_override_and_file_errors_come_together():
    errors = errors_of(PAPER, ["robto=x", "objects.basket.sim.mass_kg=-1",
                               "tasks.2.primitives.1.priority=1"])
    messages = " | ".join(d.message for d in errors)
    assert "unknown key 'robto'" in messages
    assert "greater than 0" in messages
    assert "priority 1 collides" in messages


def test_parse_override_segments_and_value_column():
    o = parse_override("tasks[2].primitives.0.type=pivot")
    assert o.path == ("tasks", 2, "primitives", 0, "type")
    assert o.value_text == "pivot" and o.value_col == len("tasks[2].primitives.0.type=") + 1
    o = parse_override("a.b=x=y")  # only the first '=' separates
    assert o.path == ("a", "b") and o.value_text == "x=y"
