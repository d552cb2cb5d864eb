"""Grasp state as the nearest reference hand posture (Fig. 9 gamma/delta of the paper).

The robot description (``robot.yaml``, ``grasp_references``) gives reference hand joint
angles for a successful grasp and for typical failures (``success``, ``fail1``,
``fail2``). The current hand joint angles (encoders, rad) are classified as the label of
the nearest reference by (optionally weighted) Euclidean joint-angle distance; all the
distances are returned. Optionally, the classification is only declared ``ready`` once
the fingers have stopped moving: over the last ``stable_duration_s`` every joint stayed
within a band of ``stable_tol_rad`` (a travel test, robust to encoder noise, unlike a
finite-difference speed).

References may be given as ``{label: [q1, q2, ...]}`` (ordered like ``joint_names`` or the
inputs) or ``{label: {joint_name: q}}`` (then ``joint_names`` fixes the order; by default
the joints of the first reference). ``robot.yaml`` holds them per hand
(``grasp_references: {right_hand: {success: [...], fail1: [...], fail2: [...]}}``, joint
order ``hands.<hand>.joints``): use :meth:`GraspStateEstimator.for_hand`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .base import Estimator, EstimatorInputError
from .filtering import SlidingWindow
from .registry import register


def _reference_table(
    references: Mapping[str, Any], joint_names: Sequence[str] | None
) -> tuple[list[str], np.ndarray, list[str] | None]:
    if not references:
        raise EstimatorInputError("grasp references are empty")
    labels = list(references)
    first = references[labels[0]]
    if isinstance(first, Mapping):
        names = list(joint_names) if joint_names is not None else list(first)
        rows = []
        for lab in labels:
            ref = references[lab]
            if not isinstance(ref, Mapping):
                raise EstimatorInputError(f"grasp reference {lab!r}: mixing lists and mappings")
            missing = [j for j in names if j not in ref]
            if missing:
                raise EstimatorInputError(f"grasp reference {lab!r} lacks joints {missing}")
            rows.append([float(ref[j]) for j in names])
        return labels, np.array(rows), names
    rows = [np.asarray(references[lab], dtype=float).reshape(-1) for lab in labels]
    if len({r.size for r in rows}) != 1:
        raise EstimatorInputError("grasp references have different numbers of joints")
    names = list(joint_names) if joint_names is not None else None
    if names is not None and len(names) != rows[0].size:
        raise EstimatorInputError("joint_names length differs from the references")
    return labels, np.array(rows), names


@register("grasp_state")
class GraspStateEstimator(Estimator):
    """Nearest-reference grasp classifier.

    Args:
        references: ``{label: angles}`` as described in the module docstring, rad.
        joint_names: joint order (needed when inputs are mappings and references lists).
        weights: per-joint weights of the distance (default 1).
        stable_tol_rad: fingers count as stopped if no joint moved more than this over
            the last ``stable_duration_s``, rad.
        stable_duration_s: required stop time before ``ready``, s (0: ready at once).
        success_label: the label meaning a successful grasp.
    """

    provides = ("grasp_state",)

    def __init__(
        self,
        references: Mapping[str, Any],
        joint_names: Sequence[str] | None = None,
        weights: Sequence[float] | None = None,
        stable_tol_rad: float = 0.02,
        stable_duration_s: float = 0.2,
        success_label: str = "success",
    ) -> None:
        super().__init__()
        self.labels, self.reference_angles, self.joint_names = _reference_table(references, joint_names)
        n = self.reference_angles.shape[1]
        self.weights = np.ones(n) if weights is None else np.asarray(weights, dtype=float).reshape(n)
        if np.any(self.weights < 0):
            raise EstimatorInputError("weights must be >= 0")
        if success_label not in self.labels:
            raise EstimatorInputError(
                f"success label {success_label!r} not among the references {self.labels}"
            )
        self.success_label = success_label
        self.stable_tol_rad = float(stable_tol_rad)
        self.stable_duration_s = float(stable_duration_s)
        self.reset()

    @classmethod
    def for_hand(
        cls,
        grasp_references: Mapping[str, Any],
        hand: str,
        joint_names: Sequence[str] | None = None,
        **kwargs: Any,
    ) -> "GraspStateEstimator":
        """Build from robot.yaml's per-hand ``grasp_references`` for ``hand`` (e.g. ``"right_hand"``).

        ``joint_names``: the hand's joints (robot.yaml ``hands.<hand>.joints``), so joint
        angles can be passed as a {joint: rad} mapping.
        """
        if hand not in grasp_references:
            raise EstimatorInputError(
                f"no grasp references for hand {hand!r}; known: {', '.join(map(str, grasp_references))}"
            )
        return cls(grasp_references[hand], joint_names=joint_names, **kwargs)

    def reset(self) -> None:
        super().reset()
        self._q: np.ndarray | None = None
        self._window = SlidingWindow(self.reference_angles.shape[1])
        self._stable = False
        self.label: str | None = None
        self.distances: dict[str, float] = {}

    def _as_vector(self, joint_angles) -> np.ndarray:
        if isinstance(joint_angles, Mapping):
            if self.joint_names is None:
                raise EstimatorInputError("joint angles given by name but the references have no joint names")
            missing = [j for j in self.joint_names if j not in joint_angles]
            if missing:
                raise EstimatorInputError(f"joint angles lack {missing}")
            q = np.array([float(joint_angles[j]) for j in self.joint_names])
        else:
            q = np.asarray(joint_angles, dtype=float).reshape(-1)
        if q.size != self.reference_angles.shape[1]:
            raise EstimatorInputError(
                f"expected {self.reference_angles.shape[1]} hand joint angles, got {q.size}"
            )
        return q

    def classify(self, joint_angles) -> tuple[str, dict[str, float]]:
        """(nearest label, {label: distance in rad}) for one posture; no state change."""
        q = self._as_vector(joint_angles)
        d = np.sqrt(((self.reference_angles - q) ** 2 * self.weights).sum(axis=1))
        dist = {lab: float(x) for lab, x in zip(self.labels, d)}
        return self.labels[int(np.argmin(d))], dist

    def update(self, t: float, joint_angles) -> None:
        """One tick: ``joint_angles`` (n,) array or {joint: rad} mapping (hand encoders)."""
        self._advance_time(t)
        q = self._as_vector(joint_angles)
        t = float(t)
        self._window.append(t, q)
        ts = self._window.t
        # keep the samples of the last stable_duration_s (and the one just before it)
        n_old = int(np.searchsorted(ts, t - self.stable_duration_s, side="right")) - 1
        if n_old > 0:
            self._window.pop_front(n_old)
            ts = self._window.t
        X = self._window.x
        spans = t - ts[0] >= self.stable_duration_s
        self._stable = bool(spans and np.all(np.ptp(X, axis=0) <= self.stable_tol_rad))
        self._q = q
        self.label, self.distances = self.classify(q)

    @property
    def stable(self) -> bool:
        return self._stable

    @property
    def ready(self) -> bool:
        return self._q is not None and self.stable

    def estimate(self) -> dict[str, Any]:
        """Keys: ``grasp_state`` (label or None before any sample), ``grasp_success``,
        ``grasp_distances`` ({label: rad}), ``grasp_stable``."""
        return {
            "grasp_state": self.label,
            "grasp_success": self.label == self.success_label,
            "grasp_distances": dict(self.distances),
            "grasp_stable": self.stable,
        }
