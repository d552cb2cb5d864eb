"""Strategies from an installed package's entry points (group ``csgc.strategies``)."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

PLUGIN = '''
from csgc.strategies import ManipulationStrategy, PhasePattern


class TumbleRoll(ManipulationStrategy):
    name = "tumble-roll"
    family = "pivot"
    serves = (PhasePattern("dbl-l-manip", primitive="tumble"),)
    outcomes = frozenset({"done", "contact-lost"})
'''


def _install_fake_distribution(site: Path) -> None:
    (site / "csgc_tumble_plugin.py").write_text(PLUGIN)
    info = site / "csgc_tumble_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: csgc-tumble-plugin\n"
                                   "Version: 0.1\n")
    (info / "entry_points.txt").write_text(
        "[csgc.strategies]\ntumble-roll = csgc_tumble_plugin:TumbleRoll\n")


def _python(site: Path, code: str) -> subprocess.CompletedProcess:
    env_code = f"import sys; sys.path.insert(0, {str(site)!r})\n" + textwrap.dedent(code)
    return subprocess.run([sys.executable, "-c", env_code], capture_output=True, text=True,
                          cwd=ROOT, timeout=120)


def test_entry_point_strategy_is_loaded_only_when_asked(tmp_path):
    _install_fake_distribution(tmp_path)
    proc = _python(tmp_path, """
        from csgc.strategies import REGISTRY, load_entry_point_strategies
        phase = {"name": "dbl-l-manip", "key": "dbl-l-manip", "primitive": "tumble"}
        before = REGISTRY.resolve(phase).name
        loaded = load_entry_point_strategies()
        print(before, loaded, REGISTRY.resolve(phase).name)
    """)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["pivot", "['tumble-roll']", "tumble-roll"]


def test_cli_binds_the_plugin_with_plugins_flag(tmp_path):
    _install_fake_distribution(tmp_path)
    task = tmp_path / "tumble.yaml"
    task.write_text((ROOT / "tasks" / "shelf-move.yaml").read_text().replace(
        "type: pivot", "type: tumble"))
    code = f"""
        import json
        from typer.testing import CliRunner
        from csgc.cli import app
        for flags in ([], ["--plugins"]):
            r = CliRunner().invoke(app, ["compile", {str(task)!r}, "--json", *flags])
            plan = json.loads(r.stdout[r.stdout.index("{{"):])
            shelf = plan["tasks"][0]
            print([p["strategy"] for p in shelf["phases"] if p["key"] == "dbl-l-manip"][0])
    """
    proc = _python(tmp_path, code)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["pivot", "tumble-roll"]
