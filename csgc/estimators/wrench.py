"""From raw wrist F/T readings to the estimators' "hand wrench on object" convention.

A wrist F/T sensor reports a force and a moment in its own frame (the sensor site),
the moment about the sensor origin. Physical sensors (and simulated ones) carry an
offset: the reading when nothing touches the hand (sensor bias plus the weight of the
hand beyond the sensor in that posture). :class:`SensorTare` averages readings taken
before contact; :func:`hand_wrench_on_object_world` subtracts them and expresses the
wrench that the hand applies *to the object* in the world frame.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from .base import EstimatorInputError, as_hand_array

SensorSign = Literal["force_on_hand", "force_on_object"]


class SensorTare:
    """Running mean of F/T readings (sensor frames) taken before contact: the offsets.

    ``add(f_sensor, n_sensor)`` with arrays (k, 3); ``offsets()`` returns the means
    (k, 3), (k, 3) in N and N m, sensor frames. With no sample, offsets are zero.
    """

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self._sum_f: np.ndarray | None = None
        self._sum_n: np.ndarray | None = None
        self.count = 0

    def add(self, f_sensor, n_sensor=None) -> None:
        f = as_hand_array(f_sensor, (3,), "f_sensor")
        n = np.zeros_like(f) if n_sensor is None else as_hand_array(n_sensor, (3,), "n_sensor")
        if n.shape != f.shape:
            raise EstimatorInputError("f_sensor and n_sensor must have the same shape")
        if self._sum_f is None:
            self._sum_f, self._sum_n = np.zeros_like(f), np.zeros_like(n)
        elif self._sum_f.shape != f.shape:
            raise EstimatorInputError("number of hands changed between tare samples")
        self._sum_f += f
        self._sum_n += n
        self.count += 1

    def offsets(self, n_hands: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        if self.count == 0:
            k = 1 if n_hands is None else n_hands
            return np.zeros((k, 3)), np.zeros((k, 3))
        return self._sum_f / self.count, self._sum_n / self.count


def hand_wrench_on_object_world(
    f_sensor,
    n_sensor,
    R_world_sensor,
    tare: SensorTare | None = None,
    sensor_reports: SensorSign = "force_on_hand",
) -> tuple[np.ndarray, np.ndarray]:
    """Convert F/T readings to the wrench the hands apply to the object, world frame.

    Args:
        f_sensor: (k, 3) force readings, N, sensor frames.
        n_sensor: (k, 3) moment readings about the sensor origins, N m, sensor frames
            (None: zeros).
        R_world_sensor: (k, 3, 3) sensor orientations (columns: sensor axes in world),
            from the controller's kinematics.
        tare: offsets to subtract first (in sensor frames), or None.
        sensor_reports: ``"force_on_hand"`` if the sensor reports the force the object
            exerts on the hand (the usual reaction reading; it is negated here), or
            ``"force_on_object"`` if it already reports the hand's action on the object.

    Returns:
        (f_world_on_object (k, 3) N, n_world_on_object (k, 3) N m about the sensor
        points). Pair them with the sensor positions ``p_world_hands``.
    """
    f = as_hand_array(f_sensor, (3,), "f_sensor")
    n = np.zeros_like(f) if n_sensor is None else as_hand_array(n_sensor, (3,), "n_sensor")
    R = as_hand_array(R_world_sensor, (3, 3), "R_world_sensor")
    if not (f.shape[0] == n.shape[0] == R.shape[0]):
        raise EstimatorInputError("f_sensor, n_sensor and R_world_sensor disagree on hand count")
    if tare is not None:
        f0, n0 = tare.offsets(f.shape[0])
        f, n = f - f0, n - n0
    if sensor_reports == "force_on_hand":
        sign = -1.0
    elif sensor_reports == "force_on_object":
        sign = 1.0
    else:
        raise EstimatorInputError(
            f"sensor_reports must be 'force_on_hand' or 'force_on_object', got {sensor_reports!r}"
        )
    f_world = sign * np.einsum("kij,kj->ki", R, f)
    n_world = sign * np.einsum("kij,kj->ki", R, n)
    return f_world, n_world
