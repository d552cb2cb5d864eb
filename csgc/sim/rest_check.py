"""Are the objects at rest? The check ``csgc run`` makes before the first task (truth side).

The world is built with every object where the task file puts it. Before the robot
moves, the runtime lets the world settle (0.5 s, the robot standing) and compares each
object's moving body (the door's leaf, the whole cart, basket or shelf) with where it
was: an object whose centre of mass moved more than :data:`MAX_MOVE_M` or whose z axis
tilted more than :data:`MAX_TILT_DEG` was not resting stably (placed in mid-air, its
centre of mass outside its support, pushed by something it overlaps), and the robot's
belief of it (the task file's pose) is already wrong.

Ground truth is read here, for this check only; nothing of it reaches the controller.
Units: m, deg; world frame, z up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from csgc.sim.world import World

SETTLE_S = 0.5
"""How long the world settles before the check (s of sim time)."""
MAX_MOVE_M = 0.01
"""Largest displacement of an object's centre of mass while settling that is at rest (m)."""
MAX_TILT_DEG = 2.0
"""Largest change of an object's tilt (its z axis from where it pointed) that is at rest (deg)."""


@dataclass(frozen=True)
class RestPose:
    """An object's moving body: centre of mass (3,) (m) and orientation (3, 3), world."""

    com_m: np.ndarray
    R: np.ndarray


@dataclass(frozen=True)
class ObjectMotion:
    """How an object moved while the world settled.

    Attributes:
        name: the object's name in the task file.
        kind: its kind (``basket``, ``door``...).
        moved_m: displacement of its centre of mass (m).
        drop_m: how far its centre of mass went down (m; < 0: it rose).
        tilt_deg: angle between its z axis before and after (deg).
        turn_deg: its whole rotation angle (deg; a door leaf swinging turns, not tilts).
    """

    name: str
    kind: str
    moved_m: float
    drop_m: float
    tilt_deg: float
    turn_deg: float

    @property
    def at_rest(self) -> bool:
        return self.moved_m <= MAX_MOVE_M and self.tilt_deg <= MAX_TILT_DEG

    def describe(self) -> str:
        """What happened, one clause: ``moved 23.1 cm (fell 23.0 cm) and tilted 0.4 deg``."""
        parts = [f"moved {100 * self.moved_m:.1f} cm"]
        if abs(self.drop_m) >= 0.5 * MAX_MOVE_M:
            parts[0] += (f" (fell {100 * self.drop_m:.1f} cm)" if self.drop_m > 0
                         else f" (rose {-100 * self.drop_m:.1f} cm)")
        parts.append(f"tilted {self.tilt_deg:.1f} deg")
        if self.turn_deg - self.tilt_deg > MAX_TILT_DEG:
            parts.append(f"turned {self.turn_deg:.1f} deg")
        return " and ".join([", ".join(parts[:-1]), parts[-1]]) if len(parts) > 1 else parts[0]

    def hint(self) -> str:
        """The likely cause, from how it moved."""
        from csgc.sim.objects.registry import object_kind

        own = object_kind(self.kind).unrest_hint
        if own:
            return own
        if self.tilt_deg > MAX_TILT_DEG:
            return ("it tipped over: its centre of mass is outside its support (check "
                    "sim.com_m against its footprint), or it stands on an edge of what is "
                    "under it")
        if self.drop_m > 0.5 * self.moved_m:
            return ("it rests on nothing: its pose puts it above the floor or the object "
                    "under it (pose.xyz's z is where its bottom is); place it on a support")
        return ("it was pushed or slid: it may overlap another object, a wall or the robot, "
                "or stand on a slope of what is under it")


def rest_poses(world: World) -> dict[str, RestPose]:
    """Every object's moving body now (centre of mass and orientation, world)."""
    m, d = world.model, world.data
    out = {}
    for name, built in world.objects.items():
        bid = m.body(built.grasp_body).id
        out[name] = RestPose(d.xipos[bid].copy(), d.xmat[bid].reshape(3, 3).copy())
    return out


def motions_since(world: World, before: dict[str, RestPose]) -> list[ObjectMotion]:
    """How each object moved from ``before`` (:func:`rest_poses`) to now, file order."""
    now = rest_poses(world)
    out = []
    for name, a in before.items():
        b = now[name]
        delta = b.com_m - a.com_m
        cos_tilt = float(np.clip(a.R[:, 2] @ b.R[:, 2], -1.0, 1.0))
        cos_turn = float(np.clip((np.trace(a.R.T @ b.R) - 1.0) / 2.0, -1.0, 1.0))
        out.append(ObjectMotion(name=name, kind=world.objects[name].kind,
                                moved_m=float(np.linalg.norm(delta)), drop_m=float(-delta[2]),
                                tilt_deg=math.degrees(math.acos(cos_tilt)),
                                turn_deg=math.degrees(math.acos(cos_turn))))
    return out


class WorldNotAtRest(Exception):
    """Objects moved on their own while the world settled before the first task.

    Attributes:
        motions: the objects that were not at rest (:class:`ObjectMotion`).
        settle_s: how long the world settled (s).
    """

    def __init__(self, motions: list[ObjectMotion], settle_s: float) -> None:
        self.motions = motions
        self.settle_s = settle_s
        super().__init__("; ".join(message(mo, settle_s) for mo in motions))


def message(motion: ObjectMotion, settle_s: float = SETTLE_S) -> str:
    """The error message for one object not at rest (without the hint)."""
    return (f"object '{motion.name}' was not at rest before the first task: it "
            f"{motion.describe()} while the world settled for {settle_s:g} s with the robot "
            f"standing (at rest: at most {100 * MAX_MOVE_M:g} cm and {MAX_TILT_DEG:g} deg)")
