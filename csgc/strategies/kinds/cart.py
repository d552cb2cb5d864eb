"""Behaviour of the ``cart``: stance and grasp geometry (see :mod:`csgc.strategies.kinds.base`)
and what push-pull needs to identify its resistance.

The cart rolls: translating it needs the resistance force, turning it the resistance
moment about the vertical axis through its deck centre (the object frame's origin). A
turning resistance of Coulomb type shows only while the cart turns, so the push-pull
motion generator starts with a small identification wiggle about that axis (the robot
standing, the cart turned to +A, to -A and back, see
:meth:`csgc.strategies.push_path.ObjectPath.wiggle`); turning about the deck centre
moves the centre nowhere, so the sideways rolling resistance is never met and the
moment the hands apply about the centre is the turning resistance alone (plus inertia,
fitted jointly by the estimator).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from csgc.strategies.geometry import make_T, rotation_from_axes
from csgc.strategies.kinds.base import ObjectBehaviour

BAR_STANDOFF_CART_M = 0.05
"""The cart's push bar axis lies this far behind the deck's -x end (m)."""
GRIP_INSET_M = 0.2
"""Cart grips sit (handle_width - inset)/2 off the centre line (m): the hands keep clear
of the posts at the bar's ends."""


class CartBehaviour(ObjectBehaviour):
    kind = "cart"
    identification_yaw_deg = 5.0
    """Amplitude of the identification wiggle (deg); 0 disables it."""
    identification_s = 4.0
    """Duration of the wiggle (s): peak turn rate about 1.9 * 2 A / (duration / 2)."""
    rolls_along_x = True
    """Wheels: the rolling resistance acts along the cart's forward axis (push-pull
    estimates the resistance force from the hands' force along that axis)."""
    moment_model = "coulomb"
    """Moment model of the resistance estimator (see :mod:`csgc.estimators.resistance`)."""

    # Along the hands' approach (the cart's +x) the push bar is placed only by odometry
    # and the task file's pose: in the paper experiment the odometry was 2.0 cm off in x
    # at the first grasp, the bar sat 2.1 cm deep in the jaws (fingers 0.68 rad, success
    # 0.46) and the cart's belief stayed 2 cm off the robot's frame, so the basket was
    # later put 2 cm off on its deck. So the open hands go on along the approach until
    # the bar meets the palm, and the belief is corrected (csgc.strategies.grasp); the
    # 1 N touch is far below the cart's rolling resistance. At 0.04 m/s (the basket's
    # 0.02 m/s made each grasp 4.5 s longer, and the re-grasp after a slipped hand ran
    # the 60 s push of tests/scenarios/test_cart_push.py out of time).
    depth_search_m = 0.07
    depth_search_speed_mps = 0.04

    def T_object_grasp(self, model: Mapping[str, Any], handle: str,
                       hinge_rad: float = 0.0) -> np.ndarray:
        """The grip on the push bar behind the deck, left or right of the centre line."""
        side = {"left": 1.0, "right": -1.0}[handle]
        L = model["size_m"][0]
        y = side * (model["handle_width_m"] - GRIP_INSET_M) / 2.0
        p = [-L / 2.0 - BAR_STANDOFF_CART_M, y, model["handle_height_m"]]
        return make_T(rotation_from_axes([1, 0, 0], [0, 1, 0]), p)
