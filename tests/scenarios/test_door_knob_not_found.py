"""A door whose knob the hand cannot get to: the task ends with "object not found where
believed" and the evidence, not with an exhausted retry budget (issue 16, part 5).

One seeded physics run of the bundled door task with its knob at 1.65 m, above what the
hand reaches, and without the early-grasp fault. ``csgc validate`` refuses such a knob
(robot.yaml's envelope, tests/spec/test_spec_envelope.py); the compile context here has
no envelope, to see what the runtime itself says. A retry budget of 1, so two grasps close on air before the task ends.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.physics
def test_a_knob_out_of_reach_ends_with_object_not_found_and_its_evidence(tmp_path):
    from csgc.compiler import CompileContext, compile_loaded, load_checked
    from csgc.runtime.executor import ExecutorLimits
    from csgc.runtime.runner import Runner, RunOptions

    ctx = CompileContext.default()
    ctx._envelopes["hrp2box"] = None  # no envelope check: the runtime's own explanation
    loaded = load_checked(ROOT / "tasks" / "door-open.yaml",
                          ["objects.door.knob_height_m=1.65", "faults=[]"], ctx)
    plan = compile_loaded(loaded, ctx)
    opts = RunOptions(out_dir=tmp_path / "run", seed=0, replay_hz=0.0,
                      limits=ExecutorLimits(retry_budget=1))
    summary = Runner(plan, loaded.model, opts).run()
    task = summary["tasks"][0]
    assert not task["success"] and not summary["fell"]
    reason = task["reason"]
    # the belief is where the head camera last saw the door (a centimetre or two off the file)
    assert reason.startswith("object not found where believed: 'door' believed at x=1.")
    assert "2 grasps closed on air" in reason
    assert "grasp 1 at t=" in reason and "grasp 2 at t=" in reason
    assert "the approach search" in reason  # what the guarded approach found, each time
    assert re.search(r"grasp point \([-\d.]+, [-\d.]+, 1\.6\d\) m", reason)  # the knob's height
    assert "retry budget of 1 exhausted" in reason  # why it stopped trying, after the why
    events = [json.loads(line) for line in (tmp_path / "run" / "events.jsonl").open()]
    labels = [e["hands"]["right_hand"]["label"] for e in events
              if e["type"] == "grasp_classified"]
    assert labels == ["fail1", "fail1"]
    assert any(e["type"] == "wrist_zeroed" and e["task"] == "open-door" for e in events)
