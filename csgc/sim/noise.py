"""Seeded sensor noise and dropout applied to a ``SensorFrame`` (used by fault injection).

Channels (each noised and dropped independently):
``q``, ``dq``, ``hand_q:<hand>``, ``wrench:<key>`` (``key`` in ``WRENCH_SENSOR_NAMES``) and
``imu``. Gaussian noise has one standard deviation per quantity (``NoiseConfig``). A dropped
channel returns its last delivered value (a stale reading, as when a sensor packet is lost);
a channel drops at random with ``dropout_prob`` per read, or deterministically inside a
window set with ``SensorNoise.drop(channel, t_start, t_end)``.

Deterministic: the same seed and the same sequence of frames give the same outputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from csgc.robots import HAND_NAMES, WRENCH_SENSOR_NAMES
from csgc.sim.sensors import SensorFrame

CHANNELS = (
    "q",
    "dq",
    *(f"hand_q:{h}" for h in HAND_NAMES),
    *(f"wrench:{k}" for k in WRENCH_SENSOR_NAMES),
    "imu",
)


@dataclass(frozen=True)
class NoiseConfig:
    """Standard deviations of additive Gaussian noise, and the random dropout probability."""

    q_std: float = 0.0  # rad
    dq_std: float = 0.0  # rad/s
    hand_q_std: float = 0.0  # rad
    force_std: float = 0.0  # N, per axis
    torque_std: float = 0.0  # N m, per axis
    gyro_std: float = 0.0  # rad/s
    acc_std: float = 0.0  # m/s^2
    attitude_std: float = 0.0  # rad, small random rotation of the IMU quaternion
    dropout_prob: float = 0.0  # per channel and read, in [0, 1]

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if value < 0:
                raise ValueError(f"NoiseConfig.{name} must be >= 0, got {value}")
        if self.dropout_prob > 1:
            raise ValueError("NoiseConfig.dropout_prob must be <= 1")


# The quaternion helpers work on Python floats: they run on every sensor read, and
# numpy's per-call cost dominates on 3- and 4-vectors.


def _rotvec_quat(v) -> tuple[float, float, float, float]:
    x, y, z = np.asarray(v, dtype=float).tolist()
    angle = math.sqrt(x * x + y * y + z * z)
    if angle < 1e-12:
        return (1.0, 0.0, 0.0, 0.0)
    s = math.sin(angle / 2)
    return (math.cos(angle / 2), s * (x / angle), s * (y / angle), s * (z / angle))


def _quat_mul(a, b) -> tuple[float, float, float, float]:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    )


class SensorNoise:
    """Stateful, seeded noise model: ``apply(frame)`` returns a noised copy of the frame."""

    def __init__(self, config: NoiseConfig, seed: int) -> None:
        self.config = config
        self._rng = np.random.default_rng(seed)
        self._last: dict[str, object] = {}
        self._windows: list[tuple[str, float, float]] = []

    def drop(self, channel: str, t_start: float, t_end: float) -> None:
        """Force ``channel`` to return its last value for ``t_start <= t < t_end`` (s)."""
        if channel not in CHANNELS:
            raise ValueError(f"unknown sensor channel {channel!r}; expected one of {CHANNELS}")
        self._windows.append((channel, t_start, t_end))

    def _dropped(self, channel: str, t: float) -> bool:
        if any(c == channel and t0 <= t < t1 for c, t0, t1 in self._windows):
            return True
        return self.config.dropout_prob > 0 and self._rng.random() < self.config.dropout_prob

    def _gauss(self, x: np.ndarray, std: float) -> np.ndarray:
        return x + self._rng.normal(0.0, std, size=x.shape) if std > 0 else x.copy()

    def _channel(self, channel: str, t: float, fresh, *args):
        """``fresh(*args)`` gives the noised value; a dropped channel repeats its last value."""
        value = fresh(*args)  # always drawn, so the random stream does not depend on dropouts
        if channel in self._last and self._dropped(channel, t):
            return self._last[channel]
        self._last[channel] = value
        return value

    def _noisy_wrench(self, w: np.ndarray) -> np.ndarray:
        c = self.config
        return np.concatenate([self._gauss(w[:3], c.force_std), self._gauss(w[3:], c.torque_std)])

    def _noisy_imu(self, quat_wxyz: np.ndarray, gyro: np.ndarray, acc: np.ndarray):
        c = self.config
        tilt = self._rng.normal(0.0, c.attitude_std, 3) if c.attitude_std > 0 else (0.0, 0.0, 0.0)
        w, x, y, z = _quat_mul(np.asarray(quat_wxyz, dtype=float).tolist(), _rotvec_quat(tilt))
        n = math.sqrt(w * w + x * x + y * y + z * z)
        return (
            np.array([w / n, x / n, y / n, z / n]),
            self._gauss(gyro, c.gyro_std),
            self._gauss(acc, c.acc_std),
        )

    def apply(self, frame: SensorFrame) -> SensorFrame:
        # the channels are drawn in a fixed order (q, dq, hands, wrenches, imu): the
        # random stream, hence the noise, is the same for the same seed and frames
        c, t = self.config, frame.t
        q = self._channel("q", t, self._gauss, frame.q, c.q_std)
        dq = self._channel("dq", t, self._gauss, frame.dq, c.dq_std)
        hand_q = {h: self._channel(f"hand_q:{h}", t, self._gauss, frame.hand_q[h], c.hand_q_std)
                  for h in frame.hand_q}
        wrench = {k: self._channel(f"wrench:{k}", t, self._noisy_wrench, frame.wrench[k])
                  for k in frame.wrench}
        quat, gyro, acc = self._channel("imu", t, self._noisy_imu, frame.imu_quat_wxyz,
                                        frame.imu_gyro, frame.imu_acc)
        return SensorFrame(t=frame.t, q=q, dq=dq, hand_q=hand_q, wrench=wrench,
                           imu_quat_wxyz=quat, imu_gyro=gyro, imu_acc=acc)
