"""The strategies' stage helper refuses undeclared stages and keeps the stage's start time."""

import re
from pathlib import Path

import pytest

from csgc.strategies.stages import Stages


def test_stages_switch_time_and_refuse_unknown_names():
    s = Stages(("walk", "settle"))
    assert s.now is None and not s.is_("walk")
    s.go("walk", 1.0)
    assert s.is_("walk") and s.is_("settle", "walk") and s.elapsed(1.5) == 0.5
    s.go("settle")  # no time given: the previous start is kept
    assert s.now == "settle" and s.t0 == 1.0
    s.restart(2.0)
    assert s.elapsed(2.25) == 0.25
    with pytest.raises(ValueError, match="unknown stage 'setle'; declared: settle, walk"):
        s.go("setle", 3.0)
    with pytest.raises(ValueError, match="unknown stage"):
        s.is_("settel")


def test_no_strategy_hand_rolls_a_string_stage_machine():
    root = Path(__file__).resolve().parents[2] / "csgc" / "strategies"
    for path in root.glob("*.py"):
        if path.name == "pivot.py":
            continue  # its stages are still strings (being edited elsewhere; see the issue)
        text = path.read_text()
        assert not re.search(r"self\.stage\s*(==|!=|in\b)|self\.t_stage\b", text), path.name
