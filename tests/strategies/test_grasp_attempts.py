"""Grasps that close on air again and again explain the task's failure with their evidence."""

from __future__ import annotations

from csgc.strategies.context import TaskMemory
from csgc.strategies.grasp_attempts import GraspAttempt, Search, attempts, not_found_explanation


def _attempt(t: float, label: str, touched: dict[str, float] | None = None,
             error_m: float = 0.01) -> GraspAttempt:
    a = GraspAttempt(t=t, believed=[1.5, 0.0, 0.0],
                     handles_m={"right_hand": [1.43, -0.39, 0.9]})
    a.searches.append(Search("approach", 0.15, dict(touched or {})))
    a.hand_error_m, a.labels = {"right_hand": error_m}, {"right_hand": label}
    return a


def test_grasps_closing_on_air_with_nothing_touched_mean_the_object_is_not_there():
    memory = TaskMemory()
    attempts(memory).extend([_attempt(10.0, "fail1"), _attempt(20.0, "fail1")])
    why = not_found_explanation(memory, "door")
    assert why.startswith("object not found where believed: 'door' believed at x=1.50 m")
    assert "(1.43, -0.39, 0.90) m" in why  # the believed grasp point
    assert "2 grasps closed on air and no touch search found it" in why
    assert why.count("the approach search touched nothing over 15 cm") == 2
    assert "grasp 1 at t=10.0 s" in why and "grasp 2 at t=20.0 s" in why
    assert "stopped short" not in why  # the hands were at their grasp frames


def test_a_touch_short_of_the_grasp_point_and_far_hands_are_in_the_evidence():
    memory = TaskMemory()
    attempts(memory).extend([_attempt(t, "fail1", {"right_hand": -0.088}, error_m=0.088)
                             for t in (10.0, 20.0, 30.0)])
    why = not_found_explanation(memory, "door")
    assert "the touch searches did not find the handle" in why
    assert "8.8 cm before its grasp point" in why
    assert "stopped short of the believed grasp points every time" in why


def test_no_explanation_for_one_early_close_or_after_a_grasp_that_held():
    memory = TaskMemory()
    assert not_found_explanation(memory, "door") is None
    attempts(memory).append(_attempt(10.0, "fail1"))
    assert not_found_explanation(memory, "door") is None  # once is an early close
    attempts(memory).extend([_attempt(20.0, "success"), _attempt(30.0, "fail1")])
    assert not_found_explanation(memory, "door") is None  # one since the last success
    attempts(memory).append(_attempt(40.0, "fail2"))  # fingers on the handle's edge
    assert not_found_explanation(memory, "door") is None
