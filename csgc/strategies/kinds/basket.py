"""Behaviour of the ``basket``: stance and grasp geometry (see :mod:`csgc.strategies.kinds.base`)."""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

from csgc.strategies.kinds.base import ObjectBehaviour, ObjectBelief, register_behaviour


@register_behaviour
class BasketBehaviour(ObjectBehaviour):
    kind = "basket"
    reach_m = 0.33

    def heading(self, model: Mapping[str, Any], belief: ObjectBelief,
                grasps: Mapping[str, np.ndarray]) -> float:
        """The handles face each other; the robot faces the basket's +x axis."""
        return belief.yaw

    def stance(self, model, belief, hands):
        grasps = self.grasp_frames(model, belief, hands)
        yaw = self.heading(model, belief, grasps)
        mid = np.mean([T[:3, 3] for T in grasps.values()], axis=0)
        return (float(mid[0] - self.reach_m * math.cos(yaw)),
                float(mid[1] - self.reach_m * math.sin(yaw)), yaw)
