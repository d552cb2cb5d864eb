"""bench/run_speed.py: which files it runs, its flags, and one short instrumented run."""

import importlib.util
import json
import os
import subprocess
import sys
from argparse import Namespace
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "bench" / "run_speed.py"


def _module():
    spec = importlib.util.spec_from_file_location("run_speed", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)  # defines functions only; nothing is instrumented
    return mod


def test_default_files_are_the_bundled_ones_and_the_paper_only_when_asked():
    mod = _module()
    bundled = sorted(p.name for p in (ROOT / "tasks").glob("*.yaml"))
    default = [p.name for p in mod._files(Namespace(files=[], include_paper=False))]
    assert default == [n for n in bundled if n != "paper-experiment.yaml"]
    with_paper = [p.name for p in mod._files(Namespace(files=[], include_paper=True))]
    assert with_paper == bundled
    given = mod._files(Namespace(files=["tasks/door-open.yaml"], include_paper=True))
    assert [p.name for p in given] == ["door-open.yaml"]


@pytest.mark.physics
def test_one_short_run_gives_rtf_and_shares_with_the_set_applied(tmp_path):
    """2 s of a 250 Hz cart push (``--set``): the row's figures are consistent."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "TMPDIR": str(tmp_path)}  # its run dir
    proc = subprocess.run(
        [sys.executable, str(SCRIPT), str(ROOT / "tasks" / "cart-push.yaml"), "--json",
         "--set", "tasks.0.objective.time_limit_s=2", "--set", "run.control_hz=250"],
        capture_output=True, text=True, env=env, cwd=tmp_path, timeout=300)
    assert proc.returncode == 0, proc.stderr
    (row,) = json.loads(proc.stdout)
    assert row["file"] == "cart-push.yaml" and row["control_hz"] == 250
    assert row["sim_s"] > 2.0 and row["wall_s"] > 0 and row["cpu_s"] > 0
    assert row["rtf_wall"] == pytest.approx(row["sim_s"] / row["wall_s"])
    for shares in (row["wall_share"], row["cpu_share"]):
        assert set(shares) == set(_module().PARTS)
        assert sum(shares.values()) == pytest.approx(1.0)
        assert shares["controller"] > 0.05 and shares["physics"] > 0.02
        assert all(v > -0.01 for v in shares.values())
    assert row["tasks"] == 1 and row["quality"][0]["task"] == "push-cart"
    table = _module()._table([row])
    assert "| cart-push.yaml | 250 |" in table
