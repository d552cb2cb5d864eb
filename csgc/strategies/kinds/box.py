"""Behaviour of the ``box``: where the hands hold its bar, and the tumble's geometry.

The box (frame of :class:`csgc.spec.models.Box`: footprint centre, +x away from the bar)
is tumbled about its +x bottom edge: the robot stands at -x, the hands on the bar across
the -x face. What a tumble needs from the model, all from the robot-visible model and
the belief of the box's pose:

* :meth:`BoxBehaviour.pivot_edge` (the edge the box turns about, object frame);
* :meth:`BoxBehaviour.tumbled` (the box's frame after it turned ``angle_rad`` about that
  edge, world), whose grasp frames are where the held bar goes.

Lengths in m, angles in rad, frames: the controller's world (odometry) frame, z up.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from csgc.strategies.geometry import make_T, rotate_about, rotation_from_axes
from csgc.strategies.kinds.base import ObjectBehaviour

BOX_BAR_STANDOFF_M = 0.05
"""The bar's axis lies this far in front of the -x face (m; the simulator's box too)."""
BOX_GRIP_Y_M = 0.15
"""Each hand holds the bar this far off the centre line (m)."""


class BoxBehaviour(ObjectBehaviour):
    kind = "box"

    def T_object_grasp(self, model: Mapping[str, Any], handle: str,
                       hinge_rad: float = 0.0) -> np.ndarray:
        """The grip on the bar, left or right of the centre line (object frame): x the
        approach (the box's +x), y along the bar, z up."""
        y = {"left": BOX_GRIP_Y_M, "right": -BOX_GRIP_Y_M}[handle]
        x_bar = -model["size_m"][0] / 2 - BOX_BAR_STANDOFF_M
        return make_T(rotation_from_axes([1, 0, 0], [0, 1, 0]), [x_bar, y, model["bar_height_m"]])

    def pivot_edge(self, model: Mapping[str, Any]) -> tuple[np.ndarray, np.ndarray]:
        """A point of the +x bottom edge (its midpoint) and its direction, object frame:
        tipped away from the robot, the box turns about this edge, top toward +x, by a
        positive angle about the returned axis (+y)."""
        return (np.array([model["size_m"][0] / 2, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))

    def tumbled(self, T_world_object: np.ndarray, model: Mapping[str, Any],
                angle_rad: float) -> np.ndarray:
        """The object frame after turning ``angle_rad`` about the pivot edge (4x4, world),
        from its frame ``T_world_object`` standing."""
        p, u = self.pivot_edge(model)
        point = (T_world_object @ np.append(p, 1.0))[:3]
        return rotate_about(T_world_object, point, T_world_object[:3, :3] @ u, angle_rad)
