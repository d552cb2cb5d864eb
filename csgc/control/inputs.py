"""Inputs the Manipulation Strategies switch per phase (paper Fig. 5).

All in the controller's world (odometry) frame unless said otherwise: metres, radians,
newtons. Forces are those the environment applies ON the robot's hands.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from csgc.control.footsteps import Footstep
from csgc.control.hand_impedance import ImpedanceGains
from csgc.control.payload import Payload


@dataclass(frozen=True)
class WalkCommand:
    """Exactly one of: a mid-feet target pose, explicit footsteps, or a velocity.

    Attributes:
        target_pose: (x, y, yaw) of the mid-feet pose to reach (world).
        footsteps: footsteps to make, in order.
        velocity: (vx, vy, wz) in the robot frame (m/s, m/s, rad/s) for ``n_steps`` steps.
    """

    target_pose: tuple[float, float, float] | None = None
    footsteps: tuple[Footstep, ...] | None = None
    velocity: tuple[float, float, float] | None = None
    n_steps: int = 0

    def __post_init__(self) -> None:
        given = sum(x is not None for x in (self.target_pose, self.footsteps, self.velocity))
        if given != 1:
            raise ValueError("WalkCommand needs exactly one of target_pose, footsteps, velocity")


@dataclass(frozen=True)
class HandTarget:
    """Nominal pose of one hand (grasp) frame.

    ``frame="walk"``: ``T`` is relative to the walking frame (origin between the feet on
    the ground, x forward, z up), so the hand follows the walk; ``frame="world"``: ``T``
    is in the world. A hand motion relative to an object is given by the strategy as
    ``T_world_object @ T_object_hand`` in the world frame.
    """

    T: np.ndarray
    frame: Literal["walk", "world"] = "walk"


@dataclass
class ControllerInputs:
    """Everything a phase sets; ``None`` fields keep the controller's default.

    Attributes:
        hand_targets: hand name -> :class:`HandTarget` (None: the standing hand poses).
        hand_forces_ref: hand name -> (3,) reference force on the hand (N, world), beyond
            the payload's weight (the controller adds half the modelled payload weight to
            each hand's reference).
        hand_gains: hand name -> :class:`ImpedanceGains`.
        walk: a new :class:`WalkCommand` (started when the previous walk ends).
        payload: mass properties of the carried object, or None.
        follow_hands: footstep modifier on (footsteps follow the hands' displacement).
        finger_targets: hand name -> finger angles (rad), or None (open).
        hand_force_in_zmp: shift the ZMP reference for the measured hand forces (the
            Harada term, if the configuration enables it). A phase whose hands hold an
            object that the ground holds (a grasped cart, door, resting basket) turns it
            off: the robot's own lean then makes the hand forces, and the term would
            feed back on itself (a growing ~10 Hz oscillation once the grasp is firm).
    """

    hand_targets: dict[str, HandTarget] | None = None
    hand_forces_ref: dict[str, np.ndarray] = field(default_factory=dict)
    hand_gains: dict[str, ImpedanceGains] = field(default_factory=dict)
    walk: WalkCommand | None = None
    payload: Payload | None = None
    follow_hands: bool = False
    finger_targets: dict[str, np.ndarray] | None = None
    hand_force_in_zmp: bool = True
