"""The grasp's wrist zeroing: a free hand is zeroed, a hand that touches something is not."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from csgc.control.port import ControllerPort
from csgc.control.wrist_offsets import WristOffsets
from csgc.sim.sensors import SensorFrame
from csgc.strategies.motion import MAX_ZERO_CHANGE_N, zero_wrists

HANDS = ("left_hand", "right_hand")


def _frame(t: float, left: float, right: float) -> SensorFrame:
    wrench = {k: np.zeros(6) for k in ("left_foot", "right_foot")}
    wrench["left_hand"] = np.array([left, 0.0, 0.0, 0.0, 0.0, 0.0])
    wrench["right_hand"] = np.array([0.0, 0.0, right, 0.0, 0.0, 0.0])
    return SensorFrame(t=t, q=np.zeros(3), dq=np.zeros(3), hand_q={}, wrench=wrench,
                       imu_quat_wxyz=np.array([1.0, 0.0, 0.0, 0.0]), imu_gyro=np.zeros(3),
                       imu_acc=np.zeros(3))


def test_free_hands_are_zeroed_and_the_context_reads_the_new_zero():
    offsets, events = WristOffsets(HANDS), []
    # the left wrist reads a 1.5 N offset (free); the right one 12 N: it presses on something
    for i in range(60):
        frame = offsets.correct(_frame(i * 0.002, 1.5, -12.0))
    ctx = SimpleNamespace(port=ControllerPort(SimpleNamespace(wrist_offsets=offsets)), frame=frame,
                          t=0.12, task=SimpleNamespace(name="t"),
                          emit=lambda t, type_, **f: events.append((type_, f)))
    assert 12.0 > MAX_ZERO_CHANGE_N
    zero_wrists(ctx, HANDS)
    assert ctx.frame.wrench["left_hand"][0] == pytest.approx(0.0)
    assert ctx.frame.wrench["right_hand"][2] == pytest.approx(-12.0)  # kept: not a drift
    kind, fields = events[-1]
    assert kind == "wrist_zeroed" and set(fields["offsets"]) == {"left_hand"}
    assert fields["skipped_change_n"] == {"right_hand": 12.0}
