"""The blocked-push detector on synthetic pushes: a fixed obstacle (force up, no progress)
is found within a bounded delay; a hard push that still advances, a stall with the
expected force, and the gait's rocking are not."""

import math

import numpy as np
import pytest

from csgc.strategies.obstacle_detection import BlockedPushDetector

DT = 0.002
SPEED = 0.1  # m/s
D = np.array([1.0, 0.0])


def _push(det, seconds, t0=0.0, *, block_at=None, stiffness=400.0, expected=8.0,
          extra_n=0.0, sway=3.0):
    """The plan advances at SPEED; the object follows until ``block_at`` (s), then stops
    while the hands press by ``stiffness`` (N/m) times the lag. Returns the firing time."""
    fired = None
    for k in range(int(round(seconds / DT))):
        t = t0 + (k + 1) * DT
        planned = SPEED * t
        believed = planned - 0.01 if block_at is None or t < block_at else SPEED * block_at - 0.01
        lag = planned - believed
        push = expected + extra_n + stiffness * max(0.0, lag - 0.01) \
            + sway * math.sin(2 * math.pi * 1.25 * t)
        if det.update(t, push, expected, (planned, 0.0), (believed, 0.0), D):
            assert fired is None, "fires once"
            fired = t
    return fired


def test_a_fixed_obstacle_is_found_soon_after_the_contact():
    det = BlockedPushDetector()
    t = _push(det, 10.0, block_at=5.0)
    assert t is not None
    # the stall shows in the 0.6 s window after 0.42 s, then persists 0.2 s
    assert 5.3 < t < 5.9
    assert det.onset_t < t and det.fired


def test_no_detection_while_the_object_keeps_up():
    det = BlockedPushDetector()
    assert _push(det, 20.0, extra_n=25.0) is None  # a much harder push, but it advances
    assert det.max_excess_ratio_moving > 1.0  # (the force alone was above the bound)
    det = BlockedPushDetector()
    assert _push(det, 20.0) is None  # the gait's +-3 N rocking
    assert det.max_excess_ratio_moving < 1.0


def test_no_detection_when_stalled_without_the_force():
    det = BlockedPushDetector()
    # the object stops but the hands do not press (e.g. compliant, yielding): no obstacle
    assert _push(det, 10.0, block_at=5.0, stiffness=0.0) is None


def test_a_plan_that_holds_still_is_no_stall():
    det = BlockedPushDetector()
    for k in range(2000):
        t = k * DT
        assert not det.update(t, 40.0, 8.0, (1.0, 0.0), (1.0, 0.0), D)


def test_reset_forgets_the_window_and_allows_a_new_detection():
    det = BlockedPushDetector()
    t1 = _push(det, 8.0, block_at=5.0)
    assert t1 is not None
    det.reset()
    assert not det.fired and det.advances() is None
    t2 = _push(det, 8.0, t0=20.0, block_at=24.0)
    assert t2 is not None and 24.3 < t2 < 24.9


def test_the_bound_grows_with_the_expected_force():
    det = BlockedPushDetector()
    assert det.bound_n(4.0) == pytest.approx(det.min_excess_n)
    assert det.bound_n(40.0) == pytest.approx(0.5 * 40.0)
