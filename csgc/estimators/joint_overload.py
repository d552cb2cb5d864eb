"""Joint overload from measured joint torques (paper Sec. V-C (c), after its ref. [10]).

A joint is overloaded when the absolute value of its measured torque stays at or above
``fraction`` of its effort limit for ``hold_s`` seconds without a break; the estimator
reports the first joint that is. It also keeps, over its samples since the last
:meth:`~JointOverloadEstimator.reset`, the peak of ``|tau| / effort`` over the watched
joints and the joint it occurred on: how close the arms came to their limits.

Inputs (``update(t, tau)``): the time (s) and the measured torques (N m) of
``joints``, in that order (on the robot, ``SensorFrame.tau`` in
``RobotDescription.torque_joints`` order: estimated from the motor current on HRP-2, the
servo's actuator force in the simulator). Only the joints named in ``watch`` are judged;
the others are ignored. Parameters: ``effort_nm`` (joint -> effort limit, N m, > 0 for
every watched joint), ``fraction`` in (0, 1], ``hold_s`` > 0 (s).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .base import Estimator, EstimatorInputError
from .detection import PersistentThreshold
from .registry import register


@register("joint_overload")
class JointOverloadEstimator(Estimator):
    """Overload of any watched joint, and the peak torque ratio (see module docstring).

    ``estimate()``: ``overloaded`` (bool, latched until reset), ``overload_joint``
    (name or None), ``overload_time_s`` (sim time it fired, s, or None),
    ``overload_onset_s`` (when that joint's torque went above the threshold, s),
    ``peak_torque_ratio`` (max ``|tau| / effort`` so far, or None before a sample) and
    ``peak_torque_joint``, ``torque_ratio`` (the last sample's max ``|tau| / effort``).
    Ready after the first sample.
    """

    provides = ()

    def __init__(self, joints: Sequence[str], effort_nm: Mapping[str, float],
                 fraction: float, hold_s: float, watch: Sequence[str] | None = None) -> None:
        super().__init__()
        self.joints = tuple(joints)
        watch = self.joints if watch is None else tuple(watch)
        unknown = [j for j in watch if j not in self.joints]
        if unknown:
            raise EstimatorInputError(f"watched joints {unknown} are not among the inputs")
        if not watch:
            raise EstimatorInputError("no joint to watch")
        if not 0.0 < float(fraction) <= 1.0:
            raise EstimatorInputError(f"fraction must be in (0, 1], got {fraction}")
        if not float(hold_s) > 0.0:
            raise EstimatorInputError(f"hold_s must be > 0, got {hold_s}")
        efforts = []
        for j in watch:
            e = float(effort_nm.get(j, 0.0))
            if not e > 0.0:
                raise EstimatorInputError(f"joint {j!r} has no positive effort limit")
            efforts.append(e)
        self.watch = watch
        self.fraction = float(fraction)
        self.hold_s = float(hold_s)
        self._index = np.array([self.joints.index(j) for j in watch], dtype=int)
        self._effort = np.array(efforts)
        self.reset()

    def reset(self) -> None:
        super().reset()
        self._detectors = [PersistentThreshold(self.fraction, self.fraction, self.hold_s)
                           for _ in self.watch]
        self._n = 0
        self._peak = None
        self._peak_joint = None
        self._last_max: float | None = None
        self._fired: int | None = None

    def ratios(self, tau) -> np.ndarray:
        """``|tau| / effort`` of the watched joints (``watch`` order) for one reading."""
        tau = np.asarray(tau, dtype=float)
        if tau.shape != (len(self.joints),):
            raise EstimatorInputError(
                f"tau must have shape ({len(self.joints)},), got {tau.shape}")
        if not np.all(np.isfinite(tau)):
            raise EstimatorInputError("tau must be finite")
        return np.abs(tau[self._index]) / self._effort

    def update(self, t: float, tau) -> None:
        self._advance_time(t)
        r = self.ratios(tau)
        self._n += 1
        i = int(np.argmax(r))
        self._last_max = float(r[i])
        if self._peak is None or r[i] > self._peak:
            self._peak, self._peak_joint = float(r[i]), self.watch[i]
        for k, det in enumerate(self._detectors):
            if det.update(t, float(r[k])) and self._fired is None:
                self._fired = k

    @property
    def ready(self) -> bool:
        return self._n > 0

    @property
    def overloaded(self) -> bool:
        return self._fired is not None

    def estimate(self) -> dict[str, Any]:
        det = None if self._fired is None else self._detectors[self._fired]
        return {
            "overloaded": self.overloaded,
            "overload_joint": None if self._fired is None else self.watch[self._fired],
            "overload_time_s": None if det is None else det.fired_t,
            "overload_onset_s": None if det is None else det.onset_t,
            "peak_torque_ratio": self._peak,
            "peak_torque_joint": self._peak_joint,
            "torque_ratio": self._last_max,
        }
