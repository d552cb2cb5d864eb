"""The strategies reach the controller only through its port, and the port's state is typed."""

from __future__ import annotations

import math
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from csgc.control.port import ControllerPort, StateEstimate
from csgc.control.smallmath import rot_z

ROOT = Path(__file__).resolve().parents[2]
STRATEGIES = ROOT / "csgc" / "strategies"


def _sources():
    return {p.relative_to(ROOT): p.read_text() for p in STRATEGIES.rglob("*.py")}


def test_no_strategy_touches_the_controller_outside_the_port():
    for rel, text in _sources().items():
        assert not re.search(r"\bctx\.controller\b|\bctl\.", text), rel
        assert not re.search(r"\b(ctx|port|controller)\.(estimated|wb|est|admittance|"
                             r"wrist_offsets|cfg|frames|sensor_frames|status)\b", text), rel


def test_every_port_member_a_strategy_uses_exists():
    used = set()
    for text in _sources().values():
        used |= set(re.findall(r"\bctx\.port\.(\w+)", text))
        used |= set(re.findall(r"(?<![.\w])port\.(\w+)", text))
    assert {"walking", "inputs", "config", "measured_frame"} <= used  # the scan works
    assert used - set(dir(ControllerPort)) == set()


def _controller(yaw_trunk: float, yaw_offset: float):
    T = np.eye(4)
    T[:3, :3] = rot_z(yaw_trunk)
    est = SimpleNamespace(T_world_trunk=T, com=np.zeros(3), frames={"hand": T})
    feet = {"left": "L", "right": "R"}
    return SimpleNamespace(t=1.5, estimated=est, placed_feet=feet, walking=False,
                           est=SimpleNamespace(R_imu_trunk=np.eye(3), yaw_offset=yaw_offset),
                           wb=SimpleNamespace(T_world=lambda f: np.full((4, 4), 7.0)))


def test_the_state_estimate_and_the_heading_drift():
    ctl = _controller(yaw_trunk=0.30, yaw_offset=0.05)
    port = ControllerPort(ctl)
    state = port.state()
    assert isinstance(state, StateEstimate) and state.t == 1.5 and not state.walking
    assert state.placed_feet == {"left": "L", "right": "R"}
    # the IMU reads a heading of 0.35 rad: with the 0.05 offset 0.40, the odometry 0.30
    q = np.array([math.cos(0.175), 0.0, 0.0, math.sin(0.175)])
    assert state.heading_drift(q) == pytest.approx(0.10, abs=1e-12)
    assert port.heading_drift(q) == state.heading_drift(q)
    assert np.array_equal(port.measured_frame("hand"), state.measured["hand"])
    assert port.measured_frame("elsewhere")[0, 0] == 7.0  # not measured: the reference


def test_before_the_first_tick_there_is_no_estimate():
    ctl = _controller(0.0, 0.0)
    ctl.estimated = None
    port = ControllerPort(ctl)
    assert port.state() is None and port.heading_drift(np.array([1.0, 0, 0, 0])) == 0.0
    assert port.measured_frame("hand")[0, 0] == 7.0
