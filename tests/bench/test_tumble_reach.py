"""bench/tumble_reach.py: the bar's poses and the box's near extent along a tumble, and a
short run of its IK search (two angles, three stances)."""

import importlib.util
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "bench" / "tumble_reach.py"
SIZE = (0.4, 0.4, 0.6)


def _module():
    spec = importlib.util.spec_from_file_location("tumble_reach", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_bar_turns_about_the_far_edge_with_the_box():
    mod = _module()
    model = {"size_m": list(SIZE), "bar_height_m": 0.55}
    up = mod.grips(model, 0.0, 0.0)["left_hand"]
    assert up[:3, 3] == pytest.approx([-0.25, 0.15, 0.55])
    lying = mod.grips(model, math.pi / 2, 0.0)["left_hand"]
    # the bar 0.45 m behind the edge and 0.55 m up: 0.55 m beyond it, 0.45 m up
    assert lying[:3, 3] == pytest.approx([0.2 + 0.55, 0.15, 0.45])
    assert lying[:3, 0] == pytest.approx([0.0, 0.0, -1.0])  # the approach points down
    pitched = mod.grips(model, 0.0, math.radians(30))["left_hand"]
    assert pitched[:3, 3] == pytest.approx(up[:3, 3])  # a pitch turns about the bar
    assert pitched[2, 0] == pytest.approx(-0.5)


def test_the_near_extent_is_the_face_below_the_legs_height_and_the_old_bottom_lying():
    mod = _module()
    assert mod.near_extent(SIZE, 0.55, 0.0) == pytest.approx(-0.2)  # the bar is above 0.5 m
    assert mod.near_extent(SIZE, 0.35, 0.0) == pytest.approx(-0.25)  # a low bar counts
    # lying on its +x face, the old bottom stands at the edge's x, 0.4 m high
    assert mod.near_extent(SIZE, 0.55, math.pi / 2) == pytest.approx(0.2, abs=1e-9)


@pytest.mark.physics
def test_a_short_search_prints_its_rows_as_json():
    out = subprocess.run(
        [sys.executable, str(SCRIPT), "--angles", "20,90", "--pitches", "60",
         "--stances=-0.5,-0.3,0.1", "--json"],
        capture_output=True, text=True, check=True, cwd=ROOT, timeout=300)
    rows = json.loads(out.stdout.strip().splitlines()[-1])["rows"]
    assert [r["angle_deg"] for r in rows] == [20.0, 90.0]
    assert rows[0]["clear_stances_x_m"]  # 20 deg: held from behind the box
    assert rows[1]["ik_stances_x_m"] == []  # lying: the bar is out of reach
    assert np.isclose(rows[1]["bar_z_m"], 0.45)
