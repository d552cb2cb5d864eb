"""The command line: exit codes, formats, outputs, lazy imports."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from csgc.cli import app

ROOT = Path(__file__).resolve().parents[2]
TASKS = sorted((ROOT / "tasks").glob("*.yaml"))
PAPER = ROOT / "tasks" / "paper-experiment.yaml"
runner = CliRunner()


def _run(*args: str):
    return runner.invoke(app, [str(a) for a in args], catch_exceptions=False)


def test_validate_accepts_every_bundled_file():
    result = _run("validate", *TASKS)
    assert result.exit_code == 0, result.output
    assert result.output.count(": ok (") == len(TASKS)


def _bad_file(tmp_path: Path) -> Path:
    text = PAPER.read_text().replace("type: push-pull", "type: push-pul", 1)
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    return bad


def test_validate_reports_location_and_hint_with_exit_2(tmp_path):
    bad = _bad_file(tmp_path)
    line = next(i for i, l in enumerate(bad.read_text().splitlines(), 1) if "push-pul," in l
                or l.rstrip().endswith("push-pul") or "push-pul}" in l)
    result = _run("validate", bad)
    assert result.exit_code == 2
    assert f"{bad}:{line}:" in result.output
    assert "did you mean 'push-pull'" in result.output
    assert "Traceback" not in result.output


def test_validate_json_and_github_formats(tmp_path):
    bad = _bad_file(tmp_path)
    result = _run("validate", "--format", "json", bad, PAPER)
    assert result.exit_code == 2
    doc = json.loads(result.stdout)
    assert doc["ok"] is False
    assert [f["ok"] for f in doc["files"]] == [False, True]
    diag = doc["files"][0]["diagnostics"][0]
    assert diag["line"] >= 1 and diag["col"] >= 1 and "push-pul" in diag["message"]
    gh = _run("validate", "--format", "github", bad)
    assert gh.exit_code == 2
    assert gh.stdout.startswith("::error file=")


def test_validate_set_override_is_validated(tmp_path):
    ok = _run("validate", PAPER, "--set", "objects.basket.sim.mass_kg=5.3")
    assert ok.exit_code == 0, ok.output
    bad = _run("validate", PAPER, "--set", "objects.basket.sim.mass_kg=heavy")
    assert bad.exit_code == 2
    assert "--set" in bad.output


def test_compile_writes_plan_json(tmp_path):
    out = tmp_path / "plan.json"
    result = _run("compile", PAPER, "-o", out)
    assert result.exit_code == 0, result.output
    plan = json.loads(out.read_text())
    assert [t["name"] for t in plan["tasks"]][0] == "push-empty-cart"
    assert len(plan["tasks"]) == 5
    for task in plan["tasks"]:
        bound = [p for p in task["phases"] if p["kind"] in ("steady", "transition")]
        assert bound and all(p["strategy"] for p in bound)
    # the robot-visible object models carry no ground truth
    assert all("sim" not in obj for obj in plan["objects"].values())
    assert plan["simulation"]["objects_truth"]["basket"]["mass_kg"] == pytest.approx(7.7)


def test_compile_error_writes_nothing(tmp_path):
    out = tmp_path / "plan.json"
    result = _run("compile", _bad_file(tmp_path), "-o", out)
    assert result.exit_code == 2
    assert not out.exists()


def test_fault_on_unknown_phase_is_located(tmp_path):
    text = (ROOT / "tasks" / "door-open.yaml").read_text().replace(
        'phase: "sep1->dbl-f"', 'phase: "sep1->dblf"')
    bad = tmp_path / "door.yaml"
    bad.write_text(text)
    result = _run("validate", bad)
    assert result.exit_code == 2
    line = next(i for i, l in enumerate(text.splitlines(), 1) if "sep1->dblf" in l)
    assert f"{bad}:{line}:" in result.output
    assert "did you mean 'sep1->dbl-f'" in result.output


@pytest.mark.parametrize("fmt", ["dot", "mermaid", "json"])
def test_graph_export_text_formats(tmp_path, fmt):
    out = tmp_path / f"door.{fmt}"
    result = _run("graph", "export", PAPER, "--task", "open-door", "--format", fmt, "-o", out)
    assert result.exit_code == 0, result.output
    text = out.read_text()
    assert "sep1->dbl-f" in text or "sep1-&gt;dbl-f" in text or "sep1-\\u003edbl-f" in text


def test_graph_export_all_tasks_into_a_folder(tmp_path):
    result = _run("graph", "export", PAPER, "--format", "dot", "-o", tmp_path)
    assert result.exit_code == 0, result.output
    assert sorted(p.stem for p in tmp_path.glob("*.dot")) == sorted(
        ["push-empty-cart", "carry-basket-onto-cart", "move-shelf", "open-door", "push-cart-out"])


def test_graph_export_unknown_task_lists_tasks():
    result = _run("graph", "export", PAPER, "--task", "open-dor")
    assert result.exit_code == 2
    assert "did you mean 'open-door'" in result.output


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz not installed")
def test_graph_export_svg_renders_with_graphviz(tmp_path):
    out = tmp_path / "shelf.svg"
    result = _run("graph", "export", PAPER, "--task", "move-shelf", "--format", "svg", "-o", out)
    assert result.exit_code == 0, result.output
    svg = out.read_text()
    assert svg.lstrip().startswith("<?xml")
    assert "<title>dual&#45;pivot/dbl&#45;f1&#45;&gt;dbl&#45;p1</title>" in svg


def test_schema_command_matches_committed_schema():
    result = _run("schema")
    assert result.exit_code == 0
    committed = json.loads((ROOT / "schema" / "csgc-task.schema.json").read_text())
    assert json.loads(result.stdout) == committed


def test_strategies_lists_the_registry():
    result = _run("strategies", "--json")
    rows = json.loads(result.stdout)
    assert {"reach", "grasp", "push-pull", "carry", "pivot", "release"} <= {r["name"] for r in rows}


def _subprocess(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "csgc.cli", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=120)


def test_light_commands_do_not_import_mujoco_or_placo():
    code = ("import sys; from typer.testing import CliRunner; from csgc.cli import app; "
            f"r = CliRunner().invoke(app, ['compile', {str(PAPER)!r}]); "
            "assert r.exit_code == 0, r.output; "
            "heavy = [m for m in ('mujoco', 'placo', 'pinocchio') if m in sys.modules]; "
            "print(heavy)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=ROOT, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"


@pytest.mark.parametrize("payload", [b"", b"\x00\x01\xff\xfe binary", b"csgc: [1\n", b"- a\n- b\n"])
def test_hostile_input_exit_2_without_traceback(tmp_path, payload):
    f = tmp_path / "bad.yaml"
    f.write_bytes(payload)
    proc = _subprocess("validate", str(f))
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr + proc.stdout
    assert f"{f}:" in proc.stderr


def test_directory_and_missing_file_exit_2(tmp_path):
    for target in (tmp_path, tmp_path / "missing.yaml"):
        proc = _subprocess("validate", str(target))
        assert proc.returncode == 2
        assert "Traceback" not in proc.stderr
