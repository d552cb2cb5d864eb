"""The video overlay: the run's state at a time from its events, the blending, the panels."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from csgc.video.overlay import EstimateTracks, Overlay, RunTimeline, Sprite

ROOT = Path(__file__).resolve().parents[2]

PLAN = {"tasks": [{
    "name": "open-door", "object": "door",
    "phases": [{"name": "start", "kind": "start"}, {"name": "sep1-manip", "kind": "steady"},
               {"name": "sep1->dbl-f", "kind": "transition"},
               {"name": "final", "kind": "final"}],
    "arcs": [{"source": "start", "target": "sep1-manip", "outcome": "begin"},
             {"source": "sep1-manip", "target": "sep1->dbl-f", "outcome": "done"},
             {"source": "sep1->dbl-f", "target": "sep1-manip", "outcome": "retry"},
             {"source": "sep1->dbl-f", "target": "final", "outcome": "done"}]}]}

EVENTS = [
    {"t": 0.3, "type": "run_started"},
    {"t": 0.3, "type": "task_started", "task": "open-door"},
    {"t": 0.3, "type": "phase_entered", "task": "open-door", "phase": "sep1-manip",
     "strategy": "reach"},
    {"t": 2.0, "type": "phase_left", "task": "open-door", "phase": "sep1-manip",
     "outcome": "done", "next": "sep1->dbl-f"},
    {"t": 2.0, "type": "phase_entered", "task": "open-door", "phase": "sep1->dbl-f",
     "strategy": "grasp"},
    {"t": 2.5, "type": "sim_grasp", "hand": "right_hand", "object": "door", "event": "weld-on"},
    {"t": 3.0, "type": "sim_grasp", "hand": "right_hand", "object": "door",
     "event": "weld-off"},
    {"t": 3.0, "type": "phase_left", "task": "open-door", "phase": "sep1->dbl-f",
     "outcome": "retry", "next": "sep1-manip"},
    {"t": 3.0, "type": "phase_entered", "task": "open-door", "phase": "sep1-manip",
     "strategy": "reach"},
    {"t": 5.0, "type": "task_finished", "task": "open-door", "success": False,
     "reason": "time limit"},
]


def test_the_state_at_a_time_follows_the_events():
    tl = RunTimeline(EVENTS, PLAN)
    assert tl.state_at(0.0).task is None
    s = tl.state_at(1.0)
    assert (s.task, s.task_index, s.n_tasks, s.phase, s.strategy) == \
        ("open-door", 1, 1, "sep1-manip", "reach")
    assert s.taken == {("start", "sep1-manip", "begin"): [1]}
    s = tl.state_at(2.7)
    assert (s.phase, s.strategy, s.visit, s.held) == ("sep1->dbl-f", "grasp", 2, ("door",))
    s = tl.state_at(4.0)
    assert s.held == () and s.visit == 3 and s.phase == "sep1-manip"
    assert s.taken[("sep1->dbl-f", "sep1-manip", "retry")] == [3]
    assert tl.state_at(6.0).finished == (False, "time limit")
    # going back in time starts again from the first event
    assert tl.state_at(1.0).taken == {("start", "sep1-manip", "begin"): [1]}


def test_sprite_blending_is_exact_and_clipped():
    frame = np.full((4, 6, 3), 100, dtype=np.uint8)
    rgba = np.zeros((2, 3, 4), dtype=np.uint8)
    rgba[..., :3], rgba[..., 3] = 200, 255
    rgba[0, 0, 3] = 0
    rgba[1, 1, 3] = 128
    Sprite(rgba).draw(frame, 4, 2)  # one column hangs over the right edge
    assert frame[2, 4].tolist() == [100] * 3  # alpha 0
    assert frame[2, 5].tolist() == [200] * 3  # opaque
    assert frame[3, 5].tolist() == [round((100 * 127 + 200 * 128) / 255)] * 3
    assert frame[:2].max() == 100 and frame[:, :4].max() == 100  # untouched elsewhere
    opaque = np.full((2, 2, 4), 255, dtype=np.uint8)
    assert Sprite(opaque).opaque


def test_estimates_with_a_truth_are_shown_first_and_bookkeeping_left_out():
    series = {
        "estimate/push/resistance_force_n": np.array([[1.0, 6.0], [2.0, 7.0], [3.0, 7.4]]),
        "estimate/push/resistance_force_se_n": np.array([[1.0, 0.3]]),
        "estimate/push/resistance_samples": np.array([[1.0, 50.0]]),
        "estimate/push/other_m": np.array([[1.0, 0.5]]),
    }
    summary = {"tasks": [{"name": "push", "truth": {"resistance_force_n": 7.5},
                          "errors": {"resistance_force_n": 0.1}}]}
    tracks = EstimateTracks(series, summary)
    keys = [k for k, *_ in tracks.at("push", 2.5)]
    assert keys == ["resistance_force_n"]
    key, value, truth, hist, live = tracks.at("push", 2.5)[0]
    assert (value, truth, len(hist), live) == (7.0, 7.5, 2, False)
    assert tracks.at("push", 0.5)[0][1] is None  # nothing estimated yet
    no_truth = EstimateTracks(series, {"tasks": [{"name": "push"}]})
    assert [k for k, *_ in no_truth.at("push", 5.0)] == ["resistance_force_n", "other_m"]


def test_before_an_estimate_is_published_the_estimators_running_output_is_shown():
    series = {
        "estimate/door/hinge_resistance_nm": np.array([[10.0, 1.17]]),  # at the end only
        "estimator/door/hinge_resistance/hinge_resistance_nm":
            np.array([[4.0, 3.0], [6.0, 1.5], [9.0, 1.2], [11.0, 0.1]]),
    }
    tracks = EstimateTracks(series, {"tasks": [{"name": "door",
                                                "truth": {"hinge_resistance_nm": 1.2}}]})
    assert tracks.at("door", 3.0)[0][1] is None
    _, value, truth, hist, live = tracks.at("door", 7.0)[0]
    assert (value, truth, live, len(hist)) == (1.5, 1.2, True, 2)
    _, value, _, hist, live = tracks.at("door", 12.0)[0]
    assert (value, live) == (1.17, False)  # the published value, not the later live one
    assert hist[:, 0].tolist() == [4.0, 6.0, 9.0, 10.0]


def test_the_overlay_draws_its_panels_and_the_graph_inset():
    frame = np.full((360, 640, 3), 128, dtype=np.uint8)
    tracks = EstimateTracks({"estimate/open-door/hinge_resistance_nm":
                             np.array([[1.0, 2.0], [2.0, 2.5]])},
                            {"tasks": [{"name": "open-door",
                                        "truth": {"hinge_resistance_nm": 2.4}}]})
    from csgc.compiler import compile_file

    plan = compile_file(ROOT / "tasks" / "door-open.yaml").to_json_dict()  # same phase names
    overlay = Overlay(640, 360, plan, tracks, caption="tasks/x.yaml")
    tl = RunTimeline(EVENTS, plan)
    overlay.draw(frame, 2.7, tl.state_at(2.7))
    assert frame[12:40, 12:120].mean() < 100  # the dark state panel top-left
    assert frame[330:350, 12:120].mean() < 100  # the estimates bottom-left
    if shutil.which("dot") is None:
        pytest.skip("Graphviz not installed: no graph inset")
    inset = frame[10:60, 560:630]
    assert inset.mean() > 200  # the graph's white background top-right
    assert overlay.graphs.missing is None
    reds = (frame[..., 0] > 200) & (frame[..., 1] < 80) & (frame[..., 2] < 80)
    assert reds[:, 400:].sum() > 20  # the current phase's red outline / taken arcs
