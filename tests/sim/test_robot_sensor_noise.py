"""The seeded sensor noise model: statistics, determinism, dropout holding the last value."""

from __future__ import annotations

import numpy as np
import pytest

from csgc.sim.noise import CHANNELS, NoiseConfig, SensorNoise
from csgc.sim.sensors import SensorFrame


def _frame(t: float, value: float = 0.0) -> SensorFrame:
    return SensorFrame(
        t=t,
        q=np.full(28, value),
        dq=np.zeros(28),
        hand_q={"left_hand": np.full(2, value), "right_hand": np.zeros(2)},
        wrench={
            k: np.full(6, value) for k in ("left_hand", "right_hand", "left_foot", "right_foot")
        },
        imu_quat_wxyz=np.array([1.0, 0.0, 0.0, 0.0]),
        imu_gyro=np.zeros(3),
        imu_acc=np.array([0.0, 0.0, 9.81]),
    )


def test_gaussian_statistics_per_channel():
    noise = SensorNoise(
        NoiseConfig(q_std=0.01, force_std=2.0, torque_std=0.1, acc_std=0.05, attitude_std=0.01),
        seed=3,
    )
    frames = [noise.apply(_frame(i * 0.002)) for i in range(2000)]
    q = np.array([f.q for f in frames])
    force = np.array([f.wrench["left_foot"][:3] for f in frames])
    torque = np.array([f.wrench["left_foot"][3:] for f in frames])
    assert q.std() == pytest.approx(0.01, rel=0.05) and abs(q.mean()) < 1e-3
    assert force.std() == pytest.approx(2.0, rel=0.05)
    assert torque.std() == pytest.approx(0.1, rel=0.05)
    assert np.array([f.dq for f in frames]).std() == 0.0  # a zero std leaves the channel exact
    quats = np.array([f.imu_quat_wxyz for f in frames])
    assert np.allclose(np.linalg.norm(quats, axis=1), 1.0)
    tilt = 2 * np.arccos(np.clip(quats[:, 0], -1, 1))
    assert np.sqrt(np.mean(tilt**2)) == pytest.approx(0.01 * np.sqrt(3), rel=0.1)


def test_same_seed_same_stream_other_seed_differs():
    cfg = NoiseConfig(q_std=0.01, force_std=1.0, dropout_prob=0.2)
    a = [SensorNoise(cfg, seed=7).apply(_frame(0.0)).q for _ in range(2)]
    b = SensorNoise(cfg, seed=8).apply(_frame(0.0)).q
    assert np.array_equal(a[0], a[1])
    assert not np.array_equal(a[0], b)


def test_random_dropout_repeats_last_value():
    noise = SensorNoise(NoiseConfig(dropout_prob=0.3), seed=1)
    held = 0
    previous = None
    for i in range(1000):
        out = noise.apply(_frame(i * 0.002, value=float(i)))
        if out.q[0] != i:
            held += 1
            assert out.q[0] == previous  # a stale copy of the last delivered value
        previous = out.q[0]
    assert held / 1000 == pytest.approx(0.3, abs=0.05)


def test_forced_dropout_window_holds_one_channel_only():
    noise = SensorNoise(NoiseConfig(), seed=0)
    noise.drop("wrench:left_hand", 0.1, 0.2)
    outs = [noise.apply(_frame(t, value=t)) for t in (0.05, 0.1, 0.15, 0.2)]
    assert [o.wrench["left_hand"][0] for o in outs] == [0.05, 0.05, 0.05, 0.2]
    assert [o.wrench["right_hand"][0] for o in outs] == [0.05, 0.1, 0.15, 0.2]
    assert [o.q[0] for o in outs] == [0.05, 0.1, 0.15, 0.2]
    with pytest.raises(ValueError, match="unknown sensor channel"):
        noise.drop("wrench:nose", 0, 1)
    assert "imu" in CHANNELS and "hand_q:left_hand" in CHANNELS


def test_invalid_config_is_rejected():
    with pytest.raises(ValueError):
        NoiseConfig(force_std=-1.0)
    with pytest.raises(ValueError):
        NoiseConfig(dropout_prob=1.5)
