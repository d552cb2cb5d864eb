"""Where the world is in the controller's odometry frame, kept up to date from the IMU.

The controller plans and moves in its odometry frame, which is the world frame when it
is reset. The odometry takes its heading from the footstep plan, so feet that twist on
the floor (pushing a heavy shelf, turning with a load) turn the real robot away from it
without the odometry noticing; the IMU measures the real heading
(:func:`csgc.strategies.motion.heading_drift`). Each time the drift changes by ``d``, the
world has turned by ``-d`` in the odometry frame about where the robot stands then.
:class:`OdometryMap` integrates these turns as they happen (about the mid-feet point of
each moment, so a drift acquired at the shelf is applied about the shelf's stance, not
about wherever the robot later stands) into the planar transform ``T_odom_world``, and
turns the beliefs of the objects the robot does not hold with it.

What it cannot see: soles that slip without turning (translation drift). Beliefs of
objects seen again are set from the head camera instead (relative to the robot).

Frames: ``T_odom_world`` maps world (x, y, yaw) to odometry (x, y, yaw); m, rad.
"""

from __future__ import annotations

import math
from typing import Any

MIN_CHANGE_RAD = 1e-6
"""Heading changes below this are left to accumulate (rad)."""


def phase_holds_object(phase_name: str | None) -> bool:
    """True in the phases where the hands are on the task's object: every phase whose
    contact state (the name after the primitive's ``prefix/``, before any ``->``) is not
    a separate one (``sep1``, ``sep2``)."""
    if not phase_name:
        return False
    return not phase_name.rsplit("/", 1)[-1].startswith("sep")


class OdometryMap:
    """``T_odom_world`` as (x, y, yaw): the world origin and x axis in the odometry frame."""

    def __init__(self) -> None:
        self.x = self.y = self.yaw = 0.0
        self.drift_rad = 0.0
        """The IMU heading drift (rad) integrated so far."""

    def to_odometry(self, x: float, y: float, yaw: float) -> tuple[float, float, float]:
        """A world pose (m, m, rad) in the odometry frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (self.x + c * x - s * y, self.y + s * x + c * y,
                math.remainder(yaw + self.yaw, math.tau))

    def to_world(self, x: float, y: float, yaw: float) -> tuple[float, float, float]:
        """An odometry pose (m, m, rad) in the world frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = x - self.x, y - self.y
        return (c * dx + s * dy, -s * dx + c * dy, math.remainder(yaw - self.yaw, math.tau))

    def update(self, ctx: Any, held: str | None = None) -> float:
        """Take in the heading drift measured now (standing; nothing while walking): the
        world, and every belief in ``ctx.beliefs`` but ``held``'s (the object the hands
        hold: its belief follows the measured hands), turn by its change since the last
        update about the mid-feet point. Returns the turn (rad) applied."""
        from csgc.strategies import motion

        if ctx.port.walking:
            # the trunk's heading swings with every step (compliant hips under the
            # swinging leg): integrated about the moving feet those swings add up to a
            # position error (measured: the paper experiment's shelf ended 8-12 cm short
            # of its goal). What a walk really turned is taken in when it has stopped,
            # about where it stopped.
            return 0.0
        drift = motion.heading_drift(ctx)
        change = math.remainder(drift - self.drift_rad, math.tau)
        if abs(change) < MIN_CHANGE_RAD:
            return 0.0
        cx, cy, _ = motion.mid_feet_pose(ctx)
        a = -change
        self.x, self.y = motion.turn_about(self.x, self.y, cx, cy, a)
        self.yaw = math.remainder(self.yaw + a, math.tau)
        for name, belief in (ctx.beliefs or {}).items():
            if name == held:
                continue
            belief.x, belief.y = motion.turn_about(belief.x, belief.y, cx, cy, a)
            belief.yaw = math.remainder(belief.yaw + a, math.tau)
            belief.heading_drift_rad = drift
        self.drift_rad = drift
        return a
