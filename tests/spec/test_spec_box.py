"""The box kind in the task file: no primitive is accepted on it yet (refused with
file:line:col, exit 2), its model's ranges are checked like every kind's."""

from dataclasses import replace
from pathlib import Path

import pytest
from typer.testing import CliRunner

from csgc import object_kinds
from csgc.cli import app
from csgc.spec.envelope import check_envelope
from csgc.spec.loader import load_task_file

ROOT = Path(__file__).resolve().parents[2]
BAD = ROOT / "tests" / "spec" / "bad" / "box-tumble.yaml"


def test_a_tumble_on_a_box_is_refused_at_the_primitive_with_exit_2():
    result = CliRunner().invoke(app, ["validate", str(BAD)])
    assert result.exit_code == 2
    assert "box-tumble.yaml:15:25: error: a box takes no 'tumble' primitive" in result.output
    assert "bench/tumble_reach.py" in result.output


def test_a_box_as_scenery_validates(tmp_path):
    text = (ROOT / "tasks" / "cart-push.yaml").read_text()
    scenery = ("  crate:\n    kind: box\n    pose: {xyz: [0.0, 2.0, 0.0]}\n"
               "    sim: {mass_kg: 20.0}\n")
    path = tmp_path / "with-box.yaml"
    path.write_text(text.replace("objects:\n", "objects:\n" + scenery, 1))
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.output
    assert load_task_file(path).model.objects["crate"].kind == "box"


@pytest.fixture
def box_takes_any_primitive():
    bundle = object_kinds.get("box")
    object_kinds.unregister("box")
    object_kinds.register(replace(bundle, primitives=None))
    yield
    object_kinds.unregister("box")
    object_kinds.register(bundle)


def test_the_box_ranges_warn_at_their_values(tmp_path, box_takes_any_primitive):
    path = tmp_path / "heavy.yaml"
    path.write_text(BAD.read_text().replace("mass_kg: 20.0, com_m: [0.0, 0.0, 0.3]",
                                            "mass_kg: 40.0, com_m: [0.0, 0.0, 0.5]"))
    loaded = load_task_file(path)
    found = {d.yaml_path: d for d in check_envelope(loaded.model, loaded.source_map)}
    assert set(found) == {"objects.box.sim.mass_kg", "objects.box.sim.com_m[2]"}
    assert all(d.level == "warning" for d in found.values())
    assert "15-30" in found["objects.box.sim.mass_kg"].message
    loaded = load_task_file(BAD)  # the bundled values: inside
    assert check_envelope(loaded.model, loaded.source_map) == []


def test_a_bar_above_the_box_is_refused_at_its_line(tmp_path):
    path = tmp_path / "high-bar.yaml"
    path.write_text(BAD.read_text().replace("bar_height_m: 0.55", "bar_height_m: 0.7"))
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert "high-bar.yaml:7:5: error: the bar (0.7 m)" in result.output  # at objects.box
    assert "the bar (0.7 m) must be on the box's face, below its top (0.6 m)" in result.output
