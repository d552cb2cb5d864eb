"""Whether a hand would meet a known object: its footprint and top from the task file's
model, its pose from the robot's belief (world), never the simulator.

Used by the retreat (do not lower the hands onto the deck a basket was put on) and the
reach (do not raise them through the table a basket waits on).
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

HAND_CLEARANCE_M = 0.08
"""Horizontal clearance (m) a hand keeps from a known object's footprint below the
object's top (fingers and palm around the grasp frame)."""
TOP_CLEARANCE_M = 0.05
"""A hand less than this above an object's top (m) could hit it."""


def object_top(model: Mapping[str, Any], belief: Any) -> float | None:
    """Height (m, world) of the object's top (a deck, or its box), None without a
    footprint (``size_m``) or a belief."""
    if not isinstance(model, Mapping) or model.get("size_m") is None or belief is None:
        return None
    from csgc.strategies.geometry import support_top_height

    return float(belief.z) + support_top_height(model)


def over_object(model: Mapping[str, Any], belief: Any, xy: np.ndarray, z: float) -> bool:
    """Whether a hand at world ``xy`` (m), height ``z`` (m) is over the object's footprint
    (``size_m`` x/y about its frame origin, grown by ``HAND_CLEARANCE_M``) and below its
    top plus ``TOP_CLEARANCE_M``."""
    top = object_top(model, belief)
    if top is None or z > top + TOP_CLEARANCE_M:
        return False
    size = model["size_m"]
    c, s = math.cos(belief.yaw), math.sin(belief.yaw)
    dx, dy = float(xy[0]) - belief.x, float(xy[1]) - belief.y
    u, v = c * dx + s * dy, -s * dx + c * dy  # in the object's frame
    return abs(u) < size[0] / 2 + HAND_CLEARANCE_M and abs(v) < size[1] / 2 + HAND_CLEARANCE_M
