"""Capability protocols: the hooks only some object kinds serve.

:class:`~csgc.strategies.kinds.base.ObjectBehaviour` declares every hook all kinds have,
with a default. A strategy that works only on kinds able to do more (turn about a hinge,
be pivoted on a corner, be re-located from its bars) types its behaviour with one of
these protocols and calls the hooks directly; a kind offers the capability by defining
them (the door is :class:`Hinged`; the shelf :class:`BarLocated` and
:class:`Pivotable`). A task file binds these strategies only to such kinds (the
primitive ``tumble`` to a shelf, a ``hinge_deg`` objective to a door: the spec checks
the objective, ``csgc.object_kinds`` gives each kind its objectives).

Frames: the controller's world (odometry) frame, z up; metres and radians.
"""

from __future__ import annotations

from typing import Any, Mapping, Protocol, Sequence

import numpy as np

from csgc.strategies.kinds.base import ObjectBehaviour, ObjectBelief


class Hinged(Protocol):
    """An object whose handle rides on a leaf turning about a vertical hinge (a door);
    used by ``csgc.strategies.door_motion``. ``hinge_rad`` > 0 opens it."""

    def T_object_leaf(self, model: Mapping[str, Any], hinge_rad: float) -> np.ndarray:
        """The leaf frame in the object frame (4x4) at ``hinge_rad``."""

    def opening_sign(self, model: Mapping[str, Any]) -> float:
        """+1 if opening turns the leaf counter-clockwise seen from above, else -1."""

    def knob_frame(self, model: Mapping[str, Any], belief: ObjectBelief,
                   hinge_rad: float) -> np.ndarray:
        """World pose (4x4) of the handle's grasp frame at ``hinge_rad``."""

    def hinge_point(self, model: Mapping[str, Any], belief: ObjectBelief) -> np.ndarray:
        """A point (3,) of the hinge axis (world)."""

    def knob_tangent(self, model: Mapping[str, Any], belief: ObjectBelief,
                     hinge_rad: float) -> np.ndarray:
        """Unit direction (3,) the handle moves in when the hinge angle grows (world)."""

    def knob_radius(self, model: Mapping[str, Any]) -> float:
        """Horizontal distance from the hinge axis to the handle's grasp point (m)."""

    def hinge_angle_from_hand(self, model: Mapping[str, Any], belief: ObjectBelief,
                              T_world_hand: np.ndarray) -> float:
        """Hinge angle (rad) from the measured pose (world) of the hand on the handle."""

    def stance_at(self, model: Mapping[str, Any], belief: ObjectBelief,
                  hands: tuple[str, ...], hinge_rad: float) -> tuple[float, float, float]:
        """Mid-feet pose (x, y, yaw) to hold the handle from at ``hinge_rad``."""


class BarLocated(Protocol):
    """An object re-located from where the closed hands hold its bars (the shelf); used by
    ``relocalise_on_grasp`` (``csgc.strategies.pivot.relocalise_from_bars``)."""

    def bar_frames(self, model: Mapping[str, Any], belief: ObjectBelief,
                   hands: tuple[str, ...]) -> dict[str, np.ndarray]:
        """World pose (4x4) of each hand's grasp frame with its origin on the bar's axis."""

    def belief_from_bars(self, model: Mapping[str, Any], belief: ObjectBelief,
                         bars_world: Mapping[str, np.ndarray]) -> tuple[float, float]:
        """Set ``belief`` from the measured bar centres (world, by hand); returns
        (position change (m), yaw change (rad))."""


class Pivotable(BarLocated, Protocol):
    """An object walked over the floor by pivoting on its bottom corners (the shelf); used
    by ``csgc.strategies.pivot``."""

    turn_weight_m: float
    """Metres of position error one radian of yaw error is worth when choosing a step."""

    def pivot_path(self, start: Sequence[float], goal: Sequence[float]) -> Any:
        """The planar path (x, y, yaw) the pivot steps follow from ``start`` to ``goal``."""

    def plan_pivot_step(self, model: Mapping[str, Any], pose: Sequence[float], path: Any,
                        last_corner: int | None = None) -> Any:
        """The next pivoting step (corner, turn) from ``pose`` along ``path``."""

    def plan_pivot_steps(self, model: Mapping[str, Any], pose: Sequence[float], path: Any,
                         last_corner: int | None = None) -> list:
        """The planned sequence of the next steps (the first is :meth:`plan_pivot_step`'s)."""

    def best_cost_toward(self, model: Mapping[str, Any], pose: Sequence[float],
                         goal: Sequence[float]) -> float:
        """The smallest cost (m; yaw weighted by ``turn_weight_m``) one step can reach."""


__all__ = ["BarLocated", "Hinged", "ObjectBehaviour", "Pivotable"]
