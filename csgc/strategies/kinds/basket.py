"""Behaviour of the ``basket``: stance, grasp geometry and where it goes when placed
(see :mod:`csgc.strategies.kinds.base`).

The basket is held by its two side bars, the robot facing the basket's +x axis, so the
mid-feet point stands ``reach_m`` behind the bars' midpoint along the basket's heading.
A ``place_on`` objective puts the basket's frame (origin at the bottom centre) on the
supporting object's top: a cart's deck (``deck_height_m``) or, for any other kind, the
top of its bounding box (``size_m[2]``). Frames: the controller's world, z up, metres.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from csgc.strategies.geometry import make_T, rotation_from_axes, support_top_height
from csgc.strategies.kinds.base import ObjectBehaviour, ObjectBelief




class BasketBehaviour(ObjectBehaviour):
    kind = "basket"
    reach_m = 0.24
    # With the trunk upright and a fixed COM height, the hrp2box arms reach bars 0.45 m
    # apart at handle heights of about 0.85-1.05 m only from close (whole-body IK hand
    # errors <= 6 mm at 0.28 m, 10 mm at 0.33 m); the pre-grasp poses 0.08 m out on both
    # sides (0.61 m apart) are out of reach (2-4 cm hand errors).

    def T_object_grasp(self, model: Mapping[str, Any], handle: str,
                       hinge_rad: float = 0.0) -> np.ndarray:
        """The grip on the side bar at +y (``left``) or -y (``right``), approaching
        inwards, the bar along the basket's x."""
        side = {"left": 1.0, "right": -1.0}[handle]
        p = [0.0, side * model["handles"]["spacing_m"] / 2.0, model["handles"]["height_m"]]
        return make_T(rotation_from_axes([0, -side, 0], [side, 0, 0]), p)

    def heading(self, model: Mapping[str, Any], belief: ObjectBelief,
                grasps: Mapping[str, np.ndarray]) -> float:
        """The handles face each other; the robot faces the basket's +x axis."""
        return belief.yaw

    # Along the bars the grasp is placed only by the robot's odometry (the jaws centre
    # the bar across it, not along it): before closing, the open hands slide along the
    # basket's +x until a finger touches the end of the wall's notch under the bar
    # (csgc.strategies.grasp). Notch 0.14 m wide centred on the bar (the kind's
    # convention, docs/sim-model.md); the lower jaw's two fingers span +/-0.031 m along
    # the bar (hrp2box: at +/-0.022 m, radius 0.009 m): a finger meets the notch's end
    # with the hand 0.039 m past a centred grasp.
    bar_search_m = 0.08
    bar_search_dir = (1.0, 0.0, 0.0)
    bar_search_speed_mps = 0.02
    NOTCH_HALF_WIDTH_M = 0.07
    FINGER_HALF_SPAN_M = 0.031
    bar_touch_m = NOTCH_HALF_WIDTH_M - FINGER_HALF_SPAN_M

    # Across the bars (along each hand's approach, the basket's -y for the left hand and
    # +y for the right) the grasp is also placed only by odometry, and the jaws do not
    # centre the bar there: after the walk from the cart in the paper experiment the
    # odometry was 2.3 cm off across the bars, the left bar sat 2.1 cm out of its jaws'
    # centre (fingers stopped at 0.34 rad: fail2) and the right one 2.4 cm in (0.71 rad).
    # So the open hands go on along their approach until the bar meets the palm
    # (csgc.strategies.grasp; where, from the robot's hand geometry: grasp.depth_touch_m).
    depth_search_m = 0.07
    depth_search_speed_mps = 0.02

    body_clearance_m = 0.09
    """Room kept between the mid-feet point and the basket's near wall (m): the trunk's
    front face is about 0.08 m ahead of the mid-feet point."""

    def reach_for(self, model: Mapping[str, Any]) -> float:
        """Mid-feet to bars distance (m): ``reach_m``, or more for a deep basket."""
        return max(self.reach_m, float(model["size_m"][0]) / 2.0 + self.body_clearance_m)

    def stance(self, model, belief, hands):
        grasps = self.grasp_frames(model, belief, hands)
        yaw = self.heading(model, belief, grasps)
        mid = np.mean([T[:3, 3] for T in grasps.values()], axis=0)
        reach = self.reach_for(model)
        return (float(mid[0] - reach * math.cos(yaw)), float(mid[1] - reach * math.sin(yaw)), yaw)

    def place_pose(self, support: Mapping[str, Any], support_belief: ObjectBelief,
                   offset_xyz=(0.0, 0.0, 0.0), yaw_deg: float = 0.0) -> ObjectBelief:
        """The basket pose (world) of a ``place_on`` objective.

        ``offset_xyz`` (m) moves the basket frame from the top centre of the support, in
        the support's frame; ``yaw_deg`` is the basket's yaw relative to the support.
        """
        T_ws = support_belief.T_world_object()
        top = np.array([offset_xyz[0], offset_xyz[1], support_top_height(support) + offset_xyz[2], 1.0])
        p = T_ws @ top
        return ObjectBelief(float(p[0]), float(p[1]),
                            support_belief.yaw + math.radians(float(yaw_deg)), float(p[2]))

    def handle_height(self, model: Mapping[str, Any]) -> float:
        """Height of the bars' axis above the basket's bottom (m)."""
        return float(model["handles"]["height_m"])
