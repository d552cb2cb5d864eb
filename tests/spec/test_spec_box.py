"""The box kind in the task file: no primitive is accepted on it yet (refused with
file:line:col, exit 2), its model's ranges are checked like every kind's, and its bar's
height against the robot's hand-height ranges (for a box a task may manipulate: the
fixture lets it take any primitive)."""

import re
from dataclasses import replace
from pathlib import Path

import pytest
from typer.testing import CliRunner

from csgc import object_kinds
from csgc.cli import app
from csgc.compiler import CompileContext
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


def _box_with_bar(tmp_path: Path, bar: float, arms: str = "dual") -> tuple[Path, int]:
    text = (BAD.read_text().replace("size_m: [0.4, 0.4, 0.6]", "size_m: [0.4, 0.4, 2.0]")
            .replace("bar_height_m: 0.55", f"bar_height_m: {bar}")
            .replace("arms: dual", "arms: single, hand: right" if arms == "single"
                     else "arms: dual"))
    path = tmp_path / "box.yaml"
    path.write_text(text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "bar_height_m:" in s)
    return path, line


@pytest.mark.parametrize("arms, key", [("dual", "two_hand_height_m"),
                                       ("single", "one_hand_height_m")])
def test_the_bar_height_is_checked_against_the_robots_hand_height_range(
        tmp_path, box_takes_any_primitive, arms, key):
    ctx = CompileContext.default()
    r = ctx.robot_envelope("hrp2box").ranges[key]
    (s0, s1), (l0, l1) = r.supported, r.limit

    def bar_findings(bar):
        path, line = _box_with_bar(tmp_path, round(bar, 3), arms)
        loaded = load_task_file(path)
        found = check_envelope(loaded.model, loaded.source_map, ctx.robot_envelope("hrp2box"))
        return [d for d in found if d.yaml_path == "objects.box.bar_height_m"], line

    assert bar_findings((s0 + s1) / 2)[0] == []
    (w,), line = bar_findings(s0 - (s0 - l0) / 2)
    assert (w.level, w.line) == ("warning", line)
    assert w.message.startswith("'box': the bar's height is") and "may still manage" in w.message
    assert key in w.hint
    (e,), _ = bar_findings(l1 + 0.05)
    assert e.level == "error" and "beyond what the robot can do" in e.message


def test_a_bar_below_the_robots_reach_is_refused_by_validate_with_exit_2(
        tmp_path, box_takes_any_primitive):
    # the bundled bar (0.55 m) is below the lowest two-hand grip hrp2box holds
    path, line = _box_with_bar(tmp_path, 0.55)
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    assert re.search(rf"box.yaml:{line}:\d+: error: 'box': the bar's height is 0.55 m, "
                     r"beyond what the robot can do", result.output)
