"""The bundled task files (tasks/*.yaml) load, round-trip, and say what the paper does."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
import yaml

from csgc.spec import TaskFile, check_references, load_task_file, task_file_json_schema
from csgc.spec.schema import task_file_json_schema_text

ROOT = Path(__file__).resolve().parents[2]
TASK_FILES = sorted((ROOT / "tasks").glob("*.yaml"))
SCHEMA_FILE = ROOT / "schema" / "csgc-task.schema.json"
STAND_IN_PRIMITIVES = {"push-pull": {"single", "dual"}, "lift-up": {"single", "dual"},
                       "tumble": {"single", "dual"}, "pivot": {"single", "dual"}}


def test_the_expected_files_are_bundled():
    names = {p.name for p in TASK_FILES}
    assert {"paper-experiment.yaml", "cart-push.yaml", "basket-carry.yaml",
            "shelf-move.yaml", "door-open.yaml"} <= names


SCENERY = {"objects.stand"}


@pytest.mark.parametrize("path", TASK_FILES, ids=lambda p: p.name)
def test_bundled_file_loads_cleanly(path: Path):
    loaded = load_task_file(path)
    # the only warning allowed: scenery objects no task moves (the basket's stand)
    unexpected = [w for w in loaded.warnings
                  if not (w.yaml_path in SCENERY and "not used by any task" in w.message)]
    assert unexpected == []
    assert loaded.model.robot == "hrp2box"
    assert check_references(loaded, STAND_IN_PRIMITIVES, ["hrp2box"]) == []
    first_line = path.read_text(encoding="utf-8").splitlines()[0]
    assert first_line == "# yaml-language-server: $schema=../schema/csgc-task.schema.json"


@pytest.mark.parametrize("path", TASK_FILES, ids=lambda p: p.name)
def test_model_round_trips_through_json(path: Path):
    model = load_task_file(path).model
    dumped = model.model_dump(mode="json")
    again = TaskFile.model_validate(json.loads(json.dumps(dumped)))
    assert again == model
    # Every field survives, defaults included: dumping again gives the same document.
    assert again.model_dump(mode="json") == dumped


@pytest.mark.parametrize("path", TASK_FILES, ids=lambda p: p.name)
def test_bundled_file_validates_against_json_schema(path: Path):
    schema = json.loads(SCHEMA_FILE.read_text(encoding="utf-8"))
    validator = jsonschema.Draft202012Validator(schema)
    errors = [e.message for e in validator.iter_errors(yaml.safe_load(path.read_text()))]
    assert errors == []


def test_known_model_never_contains_ground_truth():
    model = load_task_file(ROOT / "tasks" / "paper-experiment.yaml").model
    for name, known in model.known_objects().items():
        assert "sim" not in known
        assert known["kind"] == model.objects[name].kind
        assert "mass_kg" not in json.dumps(known)


def test_paper_experiment_is_sec_vi():
    loaded = load_task_file(ROOT / "tasks" / "paper-experiment.yaml")
    model = loaded.model
    assert sorted(model.objects) == ["basket", "cart", "door", "shelf", "stand"]
    summary = [(t.name, t.object, [(p.type, p.arms, p.hand) for p in t.ordered_primitives()],
                t.objective.kind) for t in model.tasks]
    assert summary == [
        ("push-empty-cart", "cart", [("push-pull", "dual", None)], "move_by"),
        ("carry-basket-onto-cart", "basket", [("lift-up", "dual", None)], "place_on"),
        ("move-shelf", "shelf", [("push-pull", "dual", None), ("pivot", "dual", None)], "pose"),
        ("open-door", "door", [("push-pull", "single", "right")], "hinge_deg"),
        ("push-cart-out", "cart", [("push-pull", "dual", None)], "velocity"),
    ]
    assert model.tasks[0].objective.move_by.xyz == (1.5, 0.0, 0.0)
    assert model.tasks[1].objective.place_on.object == "cart"
    assert model.tasks[3].objective.hinge_deg == 70
    velocity = model.tasks[4].objective.velocity
    assert velocity.distance_m is not None and velocity.after_s is None
    cart, basket, shelf = model.objects["cart"], model.objects["basket"], model.objects["shelf"]
    assert (cart.sim.resistance_force_n, cart.sim.resistance_moment_nm) == (7.5, 0.8)
    assert basket.sim.mass_kg == 7.7 and basket.sim.com_m != (0.0, 0.0, 0.0)
    assert 14.0 <= shelf.sim.mass_kg <= 16.0
    (fault,) = model.faults
    assert (fault.task, fault.phase, fault.kind) == ("open-door", "sep1->dbl-f", "early-grasp")
    assert model.run.control_hz == 500 and model.run.physics_dt_s == 0.002
    # Every object starts inside the 8 m x 6 m room; the robot starts at the origin.
    room = model.room
    assert (room.max_xy_m[0] - room.min_xy_m[0], room.max_xy_m[1] - room.min_xy_m[1]) == (8, 6)
    for obj in model.objects.values():
        x, y, _ = obj.pose.xyz
        assert room.min_xy_m[0] <= x <= room.max_xy_m[0]
        assert room.min_xy_m[1] <= y <= room.max_xy_m[1]


def test_locate_points_at_the_node():
    path = ROOT / "tasks" / "paper-experiment.yaml"
    loaded = load_task_file(path)
    lines = path.read_text(encoding="utf-8").splitlines()
    line, col = loaded.locate(("tasks", 3, "objective", "hinge_deg"))
    assert lines[line - 1][col - 1:].startswith("70")
    line, col = loaded.locate(("faults", 0, "phase"))
    assert lines[line - 1][col - 1:].startswith('"sep1->dbl-f"')
    # A path that does not exist falls back to its nearest existing ancestor.
    assert loaded.locate(("tasks", 3, "objective", "no_such_key")) == \
        loaded.locate(("tasks", 3, "objective"))


def test_committed_schema_is_the_generated_one():
    assert SCHEMA_FILE.read_text(encoding="utf-8") == task_file_json_schema_text(), \
        "run: python schema/regen.py"


def test_schema_is_a_valid_2020_12_schema_with_descriptions():
    schema = task_file_json_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert schema["title"] and schema["description"]
    assert schema["properties"]["csgc"]["const"] == 1 or schema["properties"]["csgc"].get(
        "enum") == [1]
    assert "csgc" in schema["required"]
    assert schema["additionalProperties"] is False
    cart = schema["$defs"]["Cart"]["properties"]
    assert "description" in cart["handle_height_m"]


def test_schema_rejects_what_the_models_reject():
    validator = jsonschema.Draft202012Validator(task_file_json_schema())
    document = yaml.safe_load((ROOT / "tasks" / "cart-push.yaml").read_text())
    document["tasks"][0]["primitives"][0]["arms"] = "triple"
    document["objects"]["cart"]["colour"] = "red"
    messages = [e.message for e in validator.iter_errors(document)]
    assert any("triple" in m for m in messages)
    assert any("colour" in m for m in messages)
