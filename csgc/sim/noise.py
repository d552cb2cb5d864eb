"""Seeded sensor noise: what the robot's real sensors add to a ``SensorFrame``.

:class:`NoiseConfig` holds the figures; ``NoiseConfig()`` is exact (every figure 0) and
:meth:`NoiseConfig.datasheet` gives the defaults of ``csgc run --noise``, taken from
datasheets of sensors of the robot's class (sources and derivations in ``docs/noise.md``).
:class:`SensorNoise` applies a config to each reading, statefully (offsets drift, biases
stay, the attitude error wanders), seeded and deterministic: the same seed and the same
sequence of frames give the same outputs.

The model, per read at sim time ``t`` (``dt``: time since the previous read, s):

- joint and finger encoders (``q``, ``hand_q``): quantised to ``encoder_step_rad``, the
  count of an incremental encoder on the motor side of a harmonic drive seen at the
  joint, plus optional Gaussian ``q_std`` / ``hand_q_std``; joint velocities (``dq``):
  Gaussian ``dq_std`` (counts differentiated over a control period).
- six-axis force/torque sensors (``wrench:<key>``, wrists and ankles, sensor frame):
  ``true + offset(t) + white``. The offset is the sensor's zero error: it starts at
  ``N(0, ft_offset_*_std)`` per axis and random-walks with ``ft_drift_*`` per sqrt(s)
  (a slowly varying bias: strain-gauge zero drift). Nothing here removes it: the
  controller zeroes the wrist sensors itself (:mod:`csgc.control.wrist_offsets`).
  White noise: ``force_std`` (N) and ``torque_std`` (N m) per axis.
- IMU: gyro ``true + bias + white(gyro_std)`` and accelerometer ``true + bias +
  white(acc_std)`` (IMU frame; biases constant per run, ``N(0, *_bias_std)`` per axis);
  attitude (``imu_quat_wxyz``) ``R_err @ R_true`` with a small error rotation about the
  world axes: roll and pitch errors are first-order Gauss-Markov processes (time
  constant ``attitude_tau_s``: an attitude filter that levels on gravity) seen through a
  first-order low-pass of ``attitude_smooth_s`` (the filter's estimate moves no faster
  than its gyro lets it: an unsmoothed Gauss-Markov error has a white rate, 13 times
  the gyro's own noise at 500 Hz, which a double-differentiated hand pose turns into
  large false accelerations); together of stationary std ``attitude_std``. The yaw
  error integrates the gyro's z error (bias and white noise: a filter without
  magnetometer drifts in heading). The trunk IMU is nearly upright, so its z axis
  stands for the world's in that integral.
- joint torques (``tau``, the motor-current estimate): ``true + bias + white``, a
  constant per-joint bias ``N(0, joint_torque_bias_std)`` (the harmonic drive's friction
  the current does not see) and Gaussian ``joint_torque_std`` per read. Drawn from a
  random stream of their own, so adding them leaves every other channel's noise as it
  was for the same seed.
- dropout: a dropped channel returns its last delivered value (a lost packet); at random
  with ``dropout_prob`` per read, or inside windows set with :meth:`SensorNoise.drop`.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from csgc.robots import HAND_NAMES, WRENCH_SENSOR_NAMES
from csgc.sim.sensors import SensorFrame

CHANNELS = (
    "q",
    "dq",
    *(f"hand_q:{h}" for h in HAND_NAMES),
    *(f"wrench:{k}" for k in WRENCH_SENSOR_NAMES),
    "imu",
    "tau",
)

#: Units of every :class:`NoiseConfig` field (for reports and ``--noise``'s printout).
UNITS = {
    "encoder_step_rad": "rad", "q_std": "rad", "dq_std": "rad/s", "hand_q_std": "rad",
    "force_std": "N", "torque_std": "N m",
    "ft_offset_force_std": "N", "ft_offset_torque_std": "N m",
    "ft_drift_force": "N/sqrt(s)", "ft_drift_torque": "N m/sqrt(s)",
    "gyro_std": "rad/s", "gyro_bias_std": "rad/s", "acc_std": "m/s^2",
    "acc_bias_std": "m/s^2", "attitude_std": "rad", "attitude_tau_s": "s",
    "attitude_smooth_s": "s",
    "joint_torque_std": "N m", "joint_torque_bias_std": "N m",
    "dropout_prob": "",
}

# --- the datasheet figures (docs/noise.md gives each source) ------------------------------
_ENCODER_COUNTS_PER_MOTOR_REV = 4000  # 1000-line incremental encoder, x4 quadrature
_HARMONIC_DRIVE_RATIO = 100.0
_CONTROL_PERIOD_S = 0.002  # the rate the IMU and encoder figures are sampled at (500 Hz)
_GYRO_NOISE_DENSITY = math.radians(0.007)  # rad/s/sqrt(Hz)   (Xsens MTi-1 class)
_GYRO_BIAS_INSTABILITY = math.radians(10.0) / 3600.0  # rad/s (10 deg/h)
_ACC_NOISE_DENSITY = 120e-6 * 9.81  # m/s^2/sqrt(Hz)   (120 ug/sqrt(Hz))
_ACC_BIAS_INSTABILITY = 0.03e-3 * 9.81  # m/s^2        (0.03 mg)
_ROLL_PITCH_STATIC = math.radians(0.2)  # rad, 1 sigma   (MTi 10-series, static)
_FT_DRIFT_FORCE = 0.05  # N/sqrt(s): about 0.4 N in a minute, 1.2 N in ten
_FT_SINCE_ZERO_S = 300.0  # the offset at the start: drift since the last zero (5 min)
_JOINT_TORQUE_WHITE_NM = 0.2  # N m per read: current-sensor noise seen at the joint
_JOINT_TORQUE_BIAS_NM = 0.5  # N m: unmodelled harmonic-drive friction, per joint


@dataclass(frozen=True)
class NoiseConfig:
    """Figures of the sensor noise model (module docstring); every default is 0 (exact).

    Frames: F/T figures per axis of the sensor frame; gyro and accelerometer per axis of
    the IMU frame; attitude errors about the world axes.
    """

    encoder_step_rad: float = 0.0  # rad, joint/finger encoder quantum (0: no quantisation)
    q_std: float = 0.0  # rad
    dq_std: float = 0.0  # rad/s
    hand_q_std: float = 0.0  # rad
    force_std: float = 0.0  # N, per axis, white
    torque_std: float = 0.0  # N m, per axis, white
    ft_offset_force_std: float = 0.0  # N, per axis: F/T zero error at the start
    ft_offset_torque_std: float = 0.0  # N m
    ft_drift_force: float = 0.0  # N/sqrt(s): random walk of the F/T force offset
    ft_drift_torque: float = 0.0  # N m/sqrt(s)
    gyro_std: float = 0.0  # rad/s, per read
    gyro_bias_std: float = 0.0  # rad/s, constant per run
    acc_std: float = 0.0  # m/s^2, per read
    acc_bias_std: float = 0.0  # m/s^2, constant per run
    attitude_std: float = 0.0  # rad: roll/pitch error (Gauss-Markov stationary std)
    attitude_tau_s: float = 0.0  # s: its time constant (0: white, drawn per read)
    attitude_smooth_s: float = 0.0  # s: low-pass of the roll/pitch error (0: none)
    joint_torque_std: float = 0.0  # N m, per joint and read, white
    joint_torque_bias_std: float = 0.0  # N m, per joint, constant per run
    dropout_prob: float = 0.0  # per channel and read, in [0, 1]

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if not math.isfinite(value) or value < 0:
                raise ValueError(f"NoiseConfig.{name} must be finite and >= 0, got {value}")
        if self.dropout_prob > 1:
            raise ValueError("NoiseConfig.dropout_prob must be <= 1")

    @classmethod
    def datasheet(cls) -> NoiseConfig:
        """The default model of ``csgc run --noise``: sensors of the robot's class.

        Six-axis F/T (wrists, ankles; ATI Mini45 / Robotiq FT 300 class): 0.1 N and
        0.005 N m white per axis; a zero offset drifting 0.05 N/sqrt(s) (0.0025 N m/sqrt(s)),
        starting at the drift of 5 min since the last zero. Encoders: 1000-line
        incremental (x4) behind 100:1 harmonic drives, 2 pi / 400000 rad per count. IMU
        (Xsens MTi-1 / MTi 10-series class): gyro 0.007 deg/s/sqrt(Hz), bias 10 deg/h;
        accelerometer 120 ug/sqrt(Hz), bias 0.03 mg; roll/pitch 0.2 deg; per-read
        figures at the 500 Hz control rate. Joint torques from motor current: 0.2 N m
        white, 0.5 N m constant bias per joint. Sources: docs/noise.md.
        """
        step = 2.0 * math.pi / (_ENCODER_COUNTS_PER_MOTOR_REV * _HARMONIC_DRIVE_RATIO)
        root_rate = 1.0 / math.sqrt(_CONTROL_PERIOD_S)
        return cls(
            encoder_step_rad=step,
            # velocity from counts differenced over one period: two quantisation errors
            dq_std=step / math.sqrt(6.0) / _CONTROL_PERIOD_S,
            force_std=0.1,
            torque_std=0.005,
            ft_offset_force_std=_FT_DRIFT_FORCE * math.sqrt(_FT_SINCE_ZERO_S),
            ft_offset_torque_std=0.05 * _FT_DRIFT_FORCE * math.sqrt(_FT_SINCE_ZERO_S),
            ft_drift_force=_FT_DRIFT_FORCE,
            ft_drift_torque=0.05 * _FT_DRIFT_FORCE,
            gyro_std=_GYRO_NOISE_DENSITY * root_rate,
            gyro_bias_std=_GYRO_BIAS_INSTABILITY,
            acc_std=_ACC_NOISE_DENSITY * root_rate,
            acc_bias_std=_ACC_BIAS_INSTABILITY,
            attitude_std=_ROLL_PITCH_STATIC,
            attitude_tau_s=10.0,
            attitude_smooth_s=1.0,
            joint_torque_std=_JOINT_TORQUE_WHITE_NM,
            joint_torque_bias_std=_JOINT_TORQUE_BIAS_NM,
        )

    def figures(self) -> dict[str, float]:
        """The non-zero figures by field name (units in :data:`UNITS`)."""
        return {k: v for k, v in asdict(self).items() if v != 0.0}

    def describe(self) -> str:
        """One line listing what the model adds (``csgc run --noise`` prints it)."""
        if not self.figures():
            return "no sensor noise"
        return ", ".join(f"{k} {v:.3g} {UNITS[k]}".rstrip() for k, v in self.figures().items())


# The quaternion helpers work on Python floats: they run on every sensor read, and
# numpy's per-call cost dominates on 3- and 4-vectors.


def _rotvec_quat(x: float, y: float, z: float) -> tuple[float, float, float, float]:
    angle = math.sqrt(x * x + y * y + z * z)
    if angle < 1e-15:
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
    """Stateful, seeded noise model: ``apply(frame)`` returns a noised copy of the frame.

    Attributes (the model's state, for tests and reports; never read by the controller):
        ft_offsets: key -> current F/T offset [fx, fy, fz, tx, ty, tz] (N, N m, sensor frame).
        gyro_bias, acc_bias: IMU biases (rad/s, m/s^2, IMU frame).
        attitude_error: [roll, pitch, yaw] error of the attitude now (rad, world axes).
    """

    def __init__(self, config: NoiseConfig, seed: int) -> None:
        self.config = config
        c = config
        self._rng = np.random.default_rng(seed)
        self._last: dict[str, object] = {}
        self._windows: list[tuple[str, float, float]] = []
        self._t_prev: float | None = None
        # the state is drawn at construction, in a fixed order (deterministic per seed)
        scale = np.array([c.ft_offset_force_std] * 3 + [c.ft_offset_torque_std] * 3)
        self.ft_offsets = {k: self._rng.normal(0.0, 1.0, 6) * scale for k in WRENCH_SENSOR_NAMES}
        self._ft_drift = np.array([c.ft_drift_force] * 3 + [c.ft_drift_torque] * 3)
        self.gyro_bias = self._rng.normal(0.0, 1.0, 3) * c.gyro_bias_std
        self.acc_bias = self._rng.normal(0.0, 1.0, 3) * c.acc_bias_std
        # the Gauss-Markov driver's std, so that its low-passed output has attitude_std
        # (a first-order low-pass of tau_s keeps tau / (tau + tau_s) of the variance)
        tau, smooth = c.attitude_tau_s, c.attitude_smooth_s
        self._gm_std = c.attitude_std * (math.sqrt((tau + smooth) / tau)
                                         if tau > 0 and smooth > 0 else 1.0)
        self._gm = self._rng.normal(0.0, 1.0, 2) * self._gm_std
        start = self._gm * (c.attitude_std / self._gm_std) if self._gm_std > 0 else self._gm
        self.attitude_error = np.array([*start, 0.0])
        # joint torques: a stream of their own (the other channels' draws stay as they were)
        self._tau_rng = np.random.default_rng([seed, 1])
        self._tau_bias: np.ndarray | None = None  # drawn at the first read (its length)

    def _tau_channel(self, t: float, tau: np.ndarray) -> np.ndarray:
        """``_channel`` for the joint torques, its dropout drawn from their own stream."""
        value = self._noisy_tau(tau)
        if "tau" in self._last:
            dropped = any(c == "tau" and t0 <= t < t1 for c, t0, t1 in self._windows) or (
                self.config.dropout_prob > 0
                and self._tau_rng.random() < self.config.dropout_prob)
            if dropped:
                return self._last["tau"]
        self._last["tau"] = value
        return value

    def _noisy_tau(self, tau: np.ndarray) -> np.ndarray:
        c = self.config
        tau = np.asarray(tau, dtype=float)
        if self._tau_bias is None or self._tau_bias.shape != tau.shape:
            self._tau_bias = self._tau_rng.normal(0.0, 1.0, tau.shape) * c.joint_torque_bias_std
        out = tau + self._tau_bias
        if c.joint_torque_std > 0:
            out = out + self._tau_rng.normal(0.0, c.joint_torque_std, tau.shape)
        return out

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

    def _encoder(self, x: np.ndarray, std: float) -> np.ndarray:
        step = self.config.encoder_step_rad
        if step > 0:
            x = np.round(np.asarray(x, dtype=float) / step) * step
        return self._gauss(np.asarray(x, dtype=float), std)

    def _channel(self, channel: str, t: float, fresh, *args):
        """``fresh(*args)`` gives the noised value; a dropped channel repeats its last value."""
        value = fresh(*args)  # always drawn, so the random stream does not depend on dropouts
        if channel in self._last and self._dropped(channel, t):
            return self._last[channel]
        self._last[channel] = value
        return value

    def _noisy_wrench(self, key: str, w: np.ndarray) -> np.ndarray:
        c = self.config
        out = np.asarray(w, dtype=float) + self.ft_offsets[key]
        if c.force_std > 0 or c.torque_std > 0:
            out = out + self._rng.normal(0.0, 1.0, 6) * np.array(
                [c.force_std] * 3 + [c.torque_std] * 3)
        return out

    def _advance(self, dt: float) -> np.ndarray:
        """Advance the drifting state by ``dt`` (s); returns this read's gyro white noise."""
        c = self.config
        if dt > 0 and np.any(self._ft_drift > 0):
            steps = self._rng.normal(0.0, 1.0, (len(WRENCH_SENSOR_NAMES), 6)) * \
                (self._ft_drift * math.sqrt(dt))
            for k, step in zip(WRENCH_SENSOR_NAMES, steps):
                self.ft_offsets[k] = self.ft_offsets[k] + step
        gyro_white = self._rng.normal(0.0, c.gyro_std, 3) if c.gyro_std > 0 else np.zeros(3)
        if c.attitude_std > 0:
            if c.attitude_tau_s > 0:
                if dt > 0:
                    a = math.exp(-dt / c.attitude_tau_s)
                    self._gm = a * self._gm + \
                        self._gm_std * math.sqrt(1.0 - a * a) * self._rng.normal(0.0, 1.0, 2)
                    if c.attitude_smooth_s > 0:
                        b = 1.0 - math.exp(-dt / c.attitude_smooth_s)
                        self.attitude_error[:2] += b * (self._gm - self.attitude_error[:2])
                    else:
                        self.attitude_error[:2] = self._gm
            else:
                self.attitude_error[:2] = self._rng.normal(0.0, c.attitude_std, 2)
        if dt > 0:  # heading: the gyro's z error integrated (no magnetometer)
            self.attitude_error[2] += dt * float(self.gyro_bias[2] + gyro_white[2])
        return gyro_white

    def _noisy_imu(self, quat_wxyz: np.ndarray, gyro: np.ndarray, acc: np.ndarray,
                   gyro_white: np.ndarray):
        c = self.config
        ex, ey, ez = self.attitude_error.tolist()
        w, x, y, z = _quat_mul(_rotvec_quat(ex, ey, ez),
                               np.asarray(quat_wxyz, dtype=float).tolist())
        n = math.sqrt(w * w + x * x + y * y + z * z)
        acc_out = np.asarray(acc, dtype=float) + self.acc_bias
        if c.acc_std > 0:
            acc_out = acc_out + self._rng.normal(0.0, c.acc_std, 3)
        return (np.array([w / n, x / n, y / n, z / n]),
                np.asarray(gyro, dtype=float) + self.gyro_bias + gyro_white, acc_out)

    def apply(self, frame: SensorFrame) -> SensorFrame:
        # the draws come in a fixed order (state, q, dq, hands, wrenches, imu): the
        # random stream, hence the noise, is the same for the same seed and frames
        c, t = self.config, frame.t
        dt = 0.0 if self._t_prev is None else max(t - self._t_prev, 0.0)
        self._t_prev = t
        gyro_white = self._advance(dt)
        q = self._channel("q", t, self._encoder, frame.q, c.q_std)
        dq = self._channel("dq", t, self._gauss, frame.dq, c.dq_std)
        hand_q = {h: self._channel(f"hand_q:{h}", t, self._encoder, frame.hand_q[h], c.hand_q_std)
                  for h in frame.hand_q}
        wrench = {k: self._channel(f"wrench:{k}", t, self._noisy_wrench, k, frame.wrench[k])
                  for k in frame.wrench}
        quat, gyro, acc = self._channel("imu", t, self._noisy_imu, frame.imu_quat_wxyz,
                                        frame.imu_gyro, frame.imu_acc, gyro_white)
        tau = self._tau_channel(t, frame.tau)
        return SensorFrame(t=frame.t, q=q, dq=dq, hand_q=hand_q, wrench=wrench,
                           imu_quat_wxyz=quat, imu_gyro=gyro, imu_acc=acc, tau=tau)
