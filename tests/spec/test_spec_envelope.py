"""The envelope check: values outside what the robot (robot.yaml ``envelope``) and the
object kinds (their models' ``envelope``) were shown to manage are warned about, and
values beyond what the robot can do are refused, located at the value, before the robot
moves."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from csgc.cli import app
from csgc.compiler import CompileContext, compile_file_warned
from csgc.robots import EnvelopeRange, load_robot
from csgc.spec import SpecError
from csgc.spec.envelope import Range, RobotEnvelope, check_envelope
from csgc.spec.loader import load_task_file

ROOT = Path(__file__).resolve().parents[2]
TASKS = sorted((ROOT / "tasks").glob("*.yaml"))
DOOR = ROOT / "tasks" / "door-open.yaml"
BASKET = ROOT / "tasks" / "basket-carry.yaml"
runner = CliRunner()
ENV = load_robot("hrp2box").envelope


def _line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


def _door_with_knob(tmp_path: Path, height: float) -> tuple[Path, int]:
    text = DOOR.read_text().replace("knob_height_m: 0.9", f"knob_height_m: {height}")
    path = tmp_path / "door.yaml"
    path.write_text(text)
    return path, _line_of(text, "knob_height_m:")


@pytest.mark.parametrize("path", TASKS, ids=lambda p: p.name)
def test_bundled_files_are_inside_the_envelope(path):
    _, warned = compile_file_warned(path)
    assert warned == []


def test_a_knob_a_few_cm_too_high_is_warned_at_its_line(tmp_path):
    high = ENV.one_hand_height_m.supported[1] + 0.03
    assert high <= ENV.one_hand_height_m.limit[1]  # still reachable: a warning
    path, line = _door_with_knob(tmp_path, round(high, 3))
    _, warned = compile_file_warned(path)
    assert len(warned) == 1
    w = warned[0]
    assert (w.level, w.line, w.yaml_path) == ("warning", line, "objects.door.knob_height_m")
    lo, hi = ENV.one_hand_height_m.supported
    span = f"{lo:.4g}" if lo == hi else f"{lo:.4g}-{hi:.4g}"
    assert f"the supported {span} m" in w.message and "may still manage" in w.message
    assert "one_hand_height_m" in w.hint and "robot.yaml" in w.hint


def test_a_knob_beyond_the_limit_is_an_error_and_run_refuses_it_before_moving(tmp_path):
    path, line = _door_with_knob(tmp_path, round(ENV.one_hand_height_m.limit[1] + 0.05, 3))
    with pytest.raises(SpecError) as info:
        compile_file_warned(path)
    (err,) = [d for d in info.value.diagnostics if d.is_error]
    assert err.line == line and "beyond what the robot can do" in err.message
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert re.search(rf"door.yaml:{line}:\d+: error: 'door': the knob's height", result.output)
    # run: refused at load, exit 2, no run directory written (the world is never built)
    out = tmp_path / "run"
    result = runner.invoke(app, ["run", str(path), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert not (out / "summary.json").exists()


def test_validate_prints_a_warning_and_exits_0(tmp_path):
    high = round(ENV.one_hand_height_m.supported[1] + 0.03, 3)
    path, line = _door_with_knob(tmp_path, high)
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.output
    assert f"door.yaml:{line}:" in result.output and "warning:" in result.output
    assert "1 warning" in result.output
    result = runner.invoke(app, ["validate", "--format", "json", str(path)])
    assert result.exit_code == 0
    assert '"level": "warning"' in result.output


def test_a_low_knob_below_the_limit_is_an_error(tmp_path):
    path, _ = _door_with_knob(tmp_path, round(ENV.one_hand_height_m.limit[0] - 0.05, 3))
    with pytest.raises(SpecError):
        compile_file_warned(path)


def test_a_basket_heavier_than_the_payload_limit_is_refused(tmp_path):
    text = BASKET.read_text().replace("mass_kg: 7.7", f"mass_kg: {ENV.payload_kg.limit[1] + 5}")
    assert text != BASKET.read_text()
    path = tmp_path / "basket.yaml"
    path.write_text(text)
    with pytest.raises(SpecError) as info:
        compile_file_warned(path)
    assert any("its mass" in d.message and d.is_error for d in info.value.diagnostics)


def test_kind_ranges_warn_and_scenery_is_not_checked(tmp_path):
    # the pushed cart's resistance above the sweep's range: the kind's warning; the
    # stand (scenery, 30 N) is not checked
    text = (ROOT / "tasks" / "cart-push.yaml").read_text()
    assert "resistance_force_n: 7.5" in text
    path = tmp_path / "cart.yaml"
    path.write_text(text.replace("resistance_force_n: 7.5", "resistance_force_n: 75.0"))
    _, warned = compile_file_warned(path)
    assert [w.yaml_path for w in warned] == ["objects.cart.sim.resistance_force_n"]
    assert "the +-40 % sweep" in warned[0].hint


def test_check_envelope_levels_with_a_synthetic_robot():
    loaded = load_task_file(DOOR)
    robot = RobotEnvelope({"one_hand_height_m": Range((0.85, 0.95), (0.8, 1.0))}, "test")
    assert check_envelope(loaded.model, loaded.source_map, robot) == []
    robot = RobotEnvelope({"one_hand_height_m": Range((0.95, 1.0), (0.85, 1.1))}, "test")
    (w,) = check_envelope(loaded.model, loaded.source_map, robot)
    assert w.level == "warning"
    robot = RobotEnvelope({"one_hand_height_m": Range((1.0, 1.1), (0.95, 1.2))}, "test")
    (e,) = check_envelope(loaded.model, loaded.source_map, robot)
    assert e.level == "error"
    # the door's knob force: 1 N m friction over a 0.83 m lever = 1.2 N
    robot = RobotEnvelope({"push_force_per_hand_n": Range((0.0, 1.0), (0.0, 1.1))}, "test")
    (e,) = check_envelope(loaded.model, loaded.source_map, robot)
    assert e.level == "error" and "is 1.205 N" in e.message


def test_envelope_ranges_must_nest():
    with pytest.raises(ValueError):
        EnvelopeRange(supported=(0.5, 1.2), limit=(0.6, 1.3))


def test_docs_list_the_robot_yaml_numbers():
    doc = (ROOT / "docs" / "envelope.md").read_text()
    raw = yaml.safe_load((ROOT / "robots" / "hrp2box" / "robot.yaml").read_text())["envelope"]
    for name, r in raw.items():
        (s0, s1), (l0, l1) = r["supported"], r["limit"]
        row = f"| `{name}` | {s0:g}-{s1:g} | {l0:g}-{l1:g} |"
        assert row in doc, row


def test_the_compile_context_reads_the_robot_envelope():
    env = CompileContext.default().robot_envelope("hrp2box")
    assert env is not None and "one_hand_height_m" in env.ranges
    assert CompileContext.default().robot_envelope("no-such-robot") is None


def test_an_obstacle_bigger_than_the_detour_plans_for_is_warned_at_its_size(tmp_path):
    from csgc.spec.envelope import OBSTACLE_SIZE_M
    from csgc.strategies.detour import ASSUMED_OBSTACLE_SIZE_M

    assert OBSTACLE_SIZE_M == ASSUMED_OBSTACLE_SIZE_M  # the spec layer's copy
    src = (ROOT / "tasks" / "cart-obstacle.yaml").read_text()
    assert "size_m: [0.3, 0.3, 0.5]" in src
    text = src.replace("size_m: [0.3, 0.3, 0.5]", "size_m: [0.3, 0.5, 0.5]")
    path = tmp_path / "big-obstacle.yaml"
    path.write_text(text)
    _, diags = compile_file_warned(path)
    found = [d for d in diags if "obstacle" in d.message]
    assert len(found) == 1 and found[0].level == "warning"
    assert found[0].line == _line_of(text, "size_m: [0.3, 0.5, 0.5]")
    assert "0.5 m across" in found[0].message
