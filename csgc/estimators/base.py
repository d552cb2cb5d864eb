"""Common base of the on-line estimators (Manip. Info of the Manipulation Strategies).

Every estimator follows the same life cycle, driven by the strategy of the current phase:

* ``update(t, ...)`` once per control tick with *sensor-derived* quantities only (hand
  wrenches from the wrist F/T sensors, hand poses from the controller's kinematics, hand
  joint encoders, the time ``t`` in seconds). Never the simulator's ground truth.
* ``estimate() -> dict`` the current estimate. Keys are shared with the simulator truth
  in ``summary.json`` (``mass_kg``, ``com_m``, ``resistance_force_n``,
  ``resistance_moment_nm``, ``oe_reaction_force_n``, ``inclination_deg``,
  ``grasp_state``, ...) plus estimator-specific diagnostics. Values are plain Python
  (floats, lists, bools, str, None) so they serialize to JSON directly.
* ``reset()`` forgets everything (a new phase, a re-grasp).
* ``ready`` tells whether the estimate can be used (enough samples, detector settled);
  ``confidence`` in [0, 1] refines it.

Conventions shared by all estimators (see also :mod:`csgc.estimators.wrench`):

* World frame: z axis up (against gravity), unless an ``up`` vector is given.
* "Hand wrench on object": the force (N) and moment (N m) that a hand applies *to the
  object*, expressed in the world frame, the moment taken about the hand's sensor point
  ``p_world_hands[i]`` (m, world). :func:`csgc.estimators.wrench.hand_wrench_on_object_world`
  converts raw wrist F/T readings to this convention.
* Arrays of several hands have a leading hand axis: ``p_world_hands`` (k, 3),
  ``R_world_hands`` (k, 3, 3), ``f_world_on_object`` (k, 3).
"""

from __future__ import annotations

import abc
import math
from typing import Any, ClassVar

import numpy as np

DEFAULT_GRAVITY_M_S2 = 9.81
"""Gravity magnitude (m/s^2); MuJoCo's default ``opt.gravity`` is (0, 0, -9.81)."""


class EstimatorInputError(ValueError):
    """An estimator received inputs with the wrong shape, or times going backwards."""


class Estimator(abc.ABC):
    """Base class: ``update`` / ``estimate`` / ``reset`` / ``ready``.

    Subclasses are registered by name with :func:`csgc.estimators.registry.register`;
    the registry sets :attr:`name`.
    """

    name: ClassVar[str] = ""
    provides: ClassVar[tuple[str, ...]] = ()
    """The keys of :meth:`estimate` shared with the simulator truth / ``summary.json``."""

    def __init__(self) -> None:
        self._last_t: float | None = None
        self.rate_hz: float | None = None
        """Rate (Hz of ``t``) at which :meth:`update` takes samples, for the estimators
        that accept one (``rate_hz=`` of their constructor); None: every call."""
        self._next_due_t: float | None = None

    # -- life cycle -------------------------------------------------------------------
    @abc.abstractmethod
    def update(self, t: float, *args: Any, **kwargs: Any) -> None:
        """Feed one tick of sensor-derived inputs at time ``t`` (s)."""

    @abc.abstractmethod
    def estimate(self) -> dict[str, Any]:
        """Current estimate as a JSON-ready dict (keys shared with the sim truth)."""

    def reset(self) -> None:
        """Forget all samples; subclasses extend this and call ``super().reset()``."""
        self._last_t = None
        self._next_due_t = None

    @property
    @abc.abstractmethod
    def ready(self) -> bool:
        """True when the estimate is usable by a strategy."""

    @property
    def confidence(self) -> float:
        """Confidence in [0, 1]; by default 1 when ready, else 0."""
        return 1.0 if self.ready else 0.0

    # -- helpers for subclasses -----------------------------------------------------------
    def _set_rate(self, rate_hz: float | None) -> None:
        """Validate and keep ``rate_hz`` (None or > 0, Hz)."""
        if rate_hz is not None and not (math.isfinite(float(rate_hz)) and float(rate_hz) > 0):
            raise ValueError(f"rate_hz must be > 0 or None, got {rate_hz}")
        self.rate_hz = None if rate_hz is None else float(rate_hz)

    def _due(self, t: float) -> bool:
        """Rate limiting of :meth:`update`: True when the call at time ``t`` (s) is to be
        taken, i.e. the first call, then the first call at or after each ``1 / rate_hz``
        since the last taken one (calls at a fixed tick that divides the period are taken
        every ``period / tick`` calls). Always True without ``rate_hz``. A skipped call
        changes nothing; times going backwards are still refused by
        :meth:`_advance_time` on the next taken call."""
        if self.rate_hz is None:
            return True
        t = float(t)
        if self._next_due_t is not None and t < self._next_due_t:
            return False
        # a tolerance of 1e-6 s: a sum of control ticks reaches the period within rounding
        self._next_due_t = t + 1.0 / self.rate_hz - 1e-6
        return True

    def _advance_time(self, t: float) -> float:
        """Check that ``t`` does not go backwards; return dt (s) since the last update (0 first)."""
        t = float(t)
        if not math.isfinite(t):
            raise EstimatorInputError(f"{self.name or type(self).__name__}: time {t} is not finite")
        if self._last_t is not None and t < self._last_t:
            raise EstimatorInputError(
                f"{self.name or type(self).__name__}: time went backwards ({t} < {self._last_t})"
            )
        dt = 0.0 if self._last_t is None else t - self._last_t
        self._last_t = t
        return dt


def as_hand_array(value: Any, last_shape: tuple[int, ...], what: str) -> np.ndarray:
    """Return ``value`` as a float array of shape (k, *last_shape) (one row per hand).

    A single hand given without the leading axis is promoted to k = 1.
    """
    arr = np.asarray(value, dtype=float)
    if arr.shape == last_shape:
        arr = arr[None, ...]
    if arr.ndim != len(last_shape) + 1 or arr.shape[1:] != last_shape:
        raise EstimatorInputError(
            f"{what}: expected shape (k, {', '.join(map(str, last_shape))}), got {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise EstimatorInputError(f"{what}: contains non-finite values")
    return arr


def unit(v: Any, what: str = "vector") -> np.ndarray:
    """Unit vector along ``v``; raises if ``v`` is (near) zero."""
    v = np.asarray(v, dtype=float)
    n = float(np.linalg.norm(v))
    if n < 1e-12:
        raise EstimatorInputError(f"{what} must be non-zero")
    return v / n


def finite_or_none(x: float) -> float | None:
    """JSON-friendly float: None for NaN/inf."""
    x = float(x)
    return x if math.isfinite(x) else None
