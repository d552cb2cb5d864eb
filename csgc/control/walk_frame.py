"""The walking frame and the names of the limbs the controller drives.

The walking frame lies on the ground between the soles, its yaw the soles' mean; the
standing hand poses and the ``"walk"`` hand targets ride on it. 4x4 poses in the
controller's world (odometry) frame, metres, radians.
"""

from __future__ import annotations

import math

import numpy as np

from csgc.control.footsteps import LEFT, RIGHT, Footstep
from csgc.control.smallmath import wrap_angle
from csgc.control.state_estimation import yaw_of

HANDS = ("left_hand", "right_hand")
FEET = {LEFT: "left_foot", RIGHT: "right_foot"}
_EYE4 = np.eye(4)


def _planar(T: np.ndarray, side: str) -> Footstep:
    return Footstep(side, float(T[0, 3]), float(T[1, 3]), yaw_of(T[:3, :3]))


def walk_frame(T_left: np.ndarray, T_right: np.ndarray) -> np.ndarray:
    """Walking frame: on the ground between the soles, yaw the soles' mean (4x4)."""
    yl, yr = yaw_of(T_left), yaw_of(T_right)
    yaw = yl + 0.5 * wrap_angle(yr - yl)
    c, s = math.cos(yaw), math.sin(yaw)
    T = _EYE4.copy()  # element-wise fill: this runs several times per tick
    T[0, 0], T[0, 1], T[0, 3] = c, -s, (T_left[0, 3] + T_right[0, 3]) / 2.0
    T[1, 0], T[1, 1], T[1, 3] = s, c, (T_left[1, 3] + T_right[1, 3]) / 2.0
    return T
