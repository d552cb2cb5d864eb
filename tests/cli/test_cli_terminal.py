"""Terminal output fixes of issue 15 (part 4): rich markup in `csgc strategies`, a missing
Graphviz as exit 2 with a hint, PlaCo's head-frames warning filtered at the source."""

from __future__ import annotations

import os
from pathlib import Path

from typer.testing import CliRunner

from csgc.cli import app

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def test_strategies_table_shows_bracketed_phase_keys():
    result = runner.invoke(app, ["strategies"], catch_exceptions=False,
                           env={"COLUMNS": "250"})
    assert result.exit_code == 0, result.output
    assert "[co-manip]" in result.output  # rich took it for markup and printed nothing


def test_graph_export_svg_without_graphviz_is_exit_2_with_a_hint(monkeypatch, tmp_path):
    import csgc.graph.export as export

    monkeypatch.setattr(export.shutil, "which", lambda name: None)
    result = runner.invoke(app, ["graph", "export", str(ROOT / "tasks" / "cart-push.yaml"),
                                 "--format", "svg", "-o", str(tmp_path / "g.svg")],
                           catch_exceptions=False)
    assert result.exit_code == 2, result.output
    assert "install Graphviz" in result.output and "--format dot" in result.output
    assert "internal error" not in result.output
    assert not (tmp_path / "g.svg").exists()


def test_placo_head_frames_warning_is_filtered_and_other_output_kept(capfd):
    import placo

    from csgc.control.placo_robot import HEAD_FRAMES_WARNING, humanoid_robot
    from csgc.robots import load_robot

    urdf = str(load_robot("hrp2box").urdf_path)
    placo.HumanoidRobot(urdf)  # the control: PlaCo itself prints the warning
    assert HEAD_FRAMES_WARNING.decode() in capfd.readouterr().err
    robot = humanoid_robot(urdf)
    assert robot.get_joint_offset(robot.joint_names()[0]) >= 0
    os.write(2, b"after\n")
    err = capfd.readouterr().err
    assert HEAD_FRAMES_WARNING.decode() not in err and "after" in err
