"""Object-kind knowledge the Motion Generators use: where to stand, where the hands go.

One :class:`ObjectBehaviour` per object kind (``cart``, ``basket``, ``shelf``, ``door``),
named by the kind's bundle in :mod:`csgc.object_kinds` and found with
:func:`behaviour_for`. Every hook a strategy reads is declared on the base class below,
with its default, so a new kind overrides what differs and nothing is probed. Hooks only
some kinds can serve (a hinge, pivoting, a place to put the object) are the capability
protocols of :mod:`csgc.strategies.kinds.capabilities`. Everything is computed from the
robot-visible object model (the task file without ``sim``) and the robot's *belief* of
the object's pose (:class:`ObjectBelief`, initialised from the task file and updated
from the hands while they hold the object, i.e. dead reckoning through the robot's own
kinematics; the simulator's state is never read).

Frames: the controller's world (odometry) frame, z up, metres and radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar, Mapping

import numpy as np

from csgc import object_kinds
from csgc.strategies.geometry import T_world_object

DEFAULT_TUMBLING_THRESHOLD_DEG = 5.0
"""The push-pull's tumbling detector fires beyond this inclination (deg) by default."""
DEFAULT_RETREAT_M = 0.10
"""How far the opened hands draw back along their approach by default (m)."""


@dataclass
class ObjectBelief:
    """The robot's estimate of an object's planar pose (world) and joint state.

    Attributes:
        x, y: object frame origin (m, world). yaw: heading (rad). hinge_rad: door angle.
        z: height of the object frame origin (m); 0 on the floor.
        heading_drift_rad: the robot's heading drift (IMU minus odometry) already
            corrected in this belief (see ``motion.relocalise_by_heading``).
    """

    x: float
    y: float
    yaw: float
    z: float = 0.0
    hinge_rad: float = 0.0
    heading_drift_rad: float = 0.0

    @classmethod
    def from_model(cls, model: Mapping[str, Any]) -> "ObjectBelief":
        xyz = model["pose"]["xyz"]
        return cls(float(xyz[0]), float(xyz[1]), math.radians(model["pose"]["yaw_deg"]),
                   float(xyz[2]))

    def T_world_object(self) -> np.ndarray:
        T = T_world_object(self.x, self.y, self.yaw)
        T[2, 3] = self.z
        return T

    def set_from_T(self, T: np.ndarray) -> None:
        self.x, self.y, self.z = float(T[0, 3]), float(T[1, 3]), float(T[2, 3])
        self.yaw = math.atan2(T[1, 0], T[0, 0])

    def as_list(self) -> list[float]:
        return [self.x, self.y, self.yaw]


class ObjectBehaviour:
    """Default behaviour of an object kind; subclasses override what differs.

    Every attribute and method here is a hook some strategy reads; the defaults are those
    of a rigid object grasped on its handles with nothing to search for. Lengths in m,
    angles in the unit their name says, frames: the controller's world (odometry) frame.
    """

    kind: ClassVar[str] = ""
    """The object kind served (the bundle's name)."""

    # ---------------------------------------------------------------- reach (reach.py)
    reach_m: ClassVar[float] = 0.40
    """Horizontal distance from the mid-feet point to the grasp points' midpoint along the
    approach direction when reaching (m)."""
    pre_grasp_m: ClassVar[float] = 0.08
    """How far the hands wait behind the grasp frames along the approach (m)."""
    relocalise_heading: ClassVar[bool] = False
    """The reach (and the release, while the hands still hold) re-expresses the belief for
    the IMU-measured heading drift (``motion.relocalise_by_heading``)."""

    # ---------------------------------------------------------------- grasp (grasp.py)
    approach_search_m: ClassVar[float] = 0.0
    """The approach goes on past the believed grasp by up to this until a hand touches
    (m); 0: no search."""
    touch_backoff_m: ClassVar[float] = 0.0
    """Hand travel back after that touch (m)."""
    grasp_servo_s: ClassVar[float] = 0.0
    """Before closing, the command is corrected by the measured hands' error for up to
    this long (s); 0: no correction."""
    bar_search_m: ClassVar[float] = 0.0
    """Before closing, the open hands slide along the bars by up to this until a finger
    touches (m); 0: no search."""
    bar_search_dir: ClassVar[tuple[float, float, float]] = (1.0, 0.0, 0.0)
    """Direction of that slide in the object frame (unit vector)."""
    bar_search_speed_mps: ClassVar[float] = 0.02
    """Speed of that slide (m/s)."""
    bar_touch_m: ClassVar[float] = 0.0
    """Where the touch of that slide is expected, past a centred grasp (m)."""
    depth_search_m: ClassVar[float] = 0.0
    """Before closing, the open hands go on along their approach by up to this until the
    bar meets the palm (m); 0: no search."""
    depth_search_speed_mps: ClassVar[float] = 0.02
    """Speed of that search (m/s)."""
    relocalise_on_failed_grasp: ClassVar[bool] = False
    """A failed grasp re-locates the object from the hands that did close
    (``grasp.relocalise_from_closed_hands``)."""

    # ---------------------------------------------------------------- push-pull (push.py)
    relocalise_on_grasp: ClassVar[bool] = False
    """The push re-locates the object from the closed hands' bars first
    (``pivot.relocalise_from_bars``; the behaviour must be :class:`BarLocated`)."""
    identification_yaw_deg: ClassVar[float] = 0.0
    """Amplitude of the push's identification wiggle about the turning axis (deg); 0: none."""
    identification_s: ClassVar[float] = 4.0
    """Duration of that wiggle (s)."""
    moment_model: ClassVar[str] = "auto"
    """Moment model of the turning-resistance estimator (``csgc.estimators.resistance``)."""
    tumbling_threshold_deg: ClassVar[float] = DEFAULT_TUMBLING_THRESHOLD_DEG
    """Inclination beyond which the push reports ``tumbling`` (deg)."""
    tumbling_release_deg: ClassVar[float] = 3.0
    """Inclination below which the tumbling detector re-arms (deg)."""
    tracks_objective_heading: ClassVar[bool] = False
    """The push follows the IMU's heading drift of the objective pose
    (``pivot.track_objective``), for a later primitive going on to the same pose."""
    rolls_along_x: ClassVar[bool] = False
    """Wheels: the rolling resistance acts along the object's +x only, and the force
    estimator weighs the hands' force along that axis."""

    # ---------------------------------------------------------------- release (release.py)
    release_eases_to_measured: ClassVar[bool] = False
    """Before opening, the hands' references come back to the measured hands."""
    retreat_withdraws_raised_hands: ClassVar[bool] = True
    """After the release, raised hands draw back at their height first (False: straight
    to the standing pose)."""
    release_back_off_m: ClassVar[float] = DEFAULT_RETREAT_M
    """How far the opened hands draw back (m), see :meth:`release_back_off`."""

    # ---------------------------------------------------------------- walking (walk_path.py)
    cuts_doorway: ClassVar[bool] = False
    """The object stands in a room wall (a door): the reach's walk gets a doorway through
    that wall and avoids the object by :meth:`walk_obstacles`."""

    # ---------------------------------------------------------------- grasp geometry
    def handle_of(self, model: Mapping[str, Any], hand: str) -> str:
        """The handle ``hand`` grasps: ``left_hand`` -> ``left``, ``right_hand`` -> ``right``."""
        return hand.split("_")[0]

    def T_object_grasp(self, model: Mapping[str, Any], handle: str,
                       hinge_rad: float = 0.0) -> np.ndarray:
        """Pose (4x4, object frame) of the hand frame of a good grasp on ``handle``
        (robot.yaml's hand convention: x approach, y along the bar, z = x cross y);
        ``hinge_rad``: the object's joint angle, for handles that ride on a moving part.
        Every kind whose :meth:`grasp_frames` is not its own defines it."""
        raise NotImplementedError(f"object kind '{self.kind}' defines no grasp frames")

    def grasp_frames(self, model: Mapping[str, Any], belief: ObjectBelief,
                     hands: tuple[str, ...]) -> dict[str, np.ndarray]:
        """World pose (4x4) of each hand's good grasp."""
        T_wo = belief.T_world_object()
        return {h: T_wo @ self.T_object_grasp(model, self.handle_of(model, h), belief.hinge_rad)
                for h in hands}

    def pre_grasp_frames(self, model: Mapping[str, Any], belief: ObjectBelief,
                         hands: tuple[str, ...]) -> dict[str, np.ndarray]:
        """The grasp frames moved back along their approach axis by ``pre_grasp_m``."""
        out = {}
        for h, T in self.grasp_frames(model, belief, hands).items():
            P = T.copy()
            P[:3, 3] -= self.pre_grasp_m * T[:3, 0]
            out[h] = P
        return out

    def heading(self, model: Mapping[str, Any], belief: ObjectBelief,
                grasps: Mapping[str, np.ndarray]) -> float:
        """Heading (rad) the robot faces while manipulating: the mean approach direction."""
        a = sum(T[:3, 0] for T in grasps.values())
        return math.atan2(a[1], a[0])

    def stance(self, model: Mapping[str, Any], belief: ObjectBelief,
               hands: tuple[str, ...]) -> tuple[float, float, float]:
        """Mid-feet pose (x, y, yaw) to reach the object from."""
        grasps = self.grasp_frames(model, belief, hands)
        yaw = self.heading(model, belief, grasps)
        mid = np.mean([T[:3, 3] for T in grasps.values()], axis=0)
        return (float(mid[0] - self.reach_m * math.cos(yaw)),
                float(mid[1] - self.reach_m * math.sin(yaw)), yaw)

    def belief_from_hands(self, model: Mapping[str, Any], belief: ObjectBelief,
                          T_world_hands: Mapping[str, np.ndarray],
                          T_object_hands: Mapping[str, np.ndarray]) -> None:
        """Update ``belief`` from the measured hands while they hold the object rigidly.

        ``T_object_hands``: each hand's pose in the object frame when the grasp closed.
        The object pose is the average of what each hand implies (planar part).
        """
        xs, ys, cs, ss, zs = [], [], [], [], []
        for h, T_wh in T_world_hands.items():
            T_wo = T_wh @ np.linalg.inv(T_object_hands[h])
            xs.append(T_wo[0, 3])
            ys.append(T_wo[1, 3])
            zs.append(T_wo[2, 3])
            cs.append(T_wo[0, 0])
            ss.append(T_wo[1, 0])
        belief.x, belief.y, belief.z = float(np.mean(xs)), float(np.mean(ys)), float(np.mean(zs))
        belief.yaw = math.atan2(float(np.mean(ss)), float(np.mean(cs)))


    # ---------------------------------------------------------------- push-pull hooks
    def turning_axis_world(self, model: Mapping[str, Any], belief: ObjectBelief) -> np.ndarray:
        """A point (3,) of the vertical axis the object turns about when pushed (world):
        by default its frame origin, on the floor."""
        return np.array([belief.x, belief.y, 0.0])

    # ---------------------------------------------------------------- release hooks
    def release_back_off(self, model: Mapping[str, Any], belief: ObjectBelief,
                         T_hand: np.ndarray) -> tuple[np.ndarray, float]:
        """(unit direction (3,), distance (m)) an opened hand at ``T_hand`` (4x4, world)
        draws back along: its approach axis, by ``release_back_off_m``."""
        return T_hand[:3, 0], self.release_back_off_m

    # ---------------------------------------------------------------- lift hooks
    def reach_for(self, model: Mapping[str, Any]) -> float | None:
        """Mid-feet to grasp-points distance (m) a lifted object is held at while carried;
        None: the carry keeps the reach the grasp found."""
        return None

    def place_pose(self, support: Mapping[str, Any], support_belief: ObjectBelief,
                   offset_xyz=(0.0, 0.0, 0.0), yaw_deg: float = 0.0) -> ObjectBelief | None:
        """The object's pose (world) when a ``place_on`` objective puts it on ``support``
        (its robot-visible model and belief; ``offset_xyz`` (m) in the support's frame,
        ``yaw_deg`` relative to it); None: the kind is put back where it was lifted from."""
        return None

    # ---------------------------------------------------------------- walking hooks
    def walk_obstacles(self, name: str, model: Mapping[str, Any], belief: ObjectBelief) -> list:
        """What the reach's walk avoids of this object
        (:class:`csgc.strategies.walk_obstacles.Obstacle` list, world): its ``size_m``
        footprint, or nothing without one."""
        from csgc.strategies.walk_obstacles import footprint_obstacle

        if model.get("size_m") is None:
            return []
        return [footprint_obstacle(name, model, belief)]


def behaviour_for(kind: str) -> ObjectBehaviour:
    """The behaviour of ``kind`` (one shared instance); :class:`KeyError` lists the known
    kinds."""
    try:
        return object_kinds.get(kind).behaviour_instance()
    except (object_kinds.UnknownObjectKind, LookupError):
        raise KeyError(f"no behaviour for object kind '{kind}'; known: "
                       f"{', '.join(b.name for b in object_kinds.bundles() if b.behaviour)}"
                       ) from None
