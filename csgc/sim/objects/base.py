"""The contract every simulated object kind fulfils.

An object kind turns one entry of the task file's ``objects:`` block into MuJoCo bodies,
joints and geoms (through :class:`mujoco.MjSpec`), and afterwards reads its ground truth
back from the *compiled* model and the running data. Reading the truth from the live
model (``body_mass``, ``dof_frictionloss``...) keeps one source of truth: a fault that
changes a mass at run time is reflected by :meth:`ObjectKind.truth` at once.

Frames: every object has an *object frame* whose origin lies on the floor (z = 0 in the
task file) under the object's reference point, x forward, z up, rotated by the task
file's ``yaw_deg`` about world z. Each kind documents its reference point.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass, field
from typing import Any, ClassVar

import mujoco
import numpy as np

# Collision groups: MuJoCo collides two geoms when (contype1 & conaffinity2) or
# (contype2 & conaffinity1) is non-zero. Everything solid uses bit 0 (the MuJoCo default,
# like the robot); purely visual geoms use none.
SOLID = 1
VISUAL_ONLY = 0
#: Geom group (renderer layer) for visual-only decoration.
VISUAL_GROUP = 2


@dataclass(frozen=True)
class WallOpening:
    """A gap an object needs in a room wall (a doorway), in the world frame.

    ``center_xy`` is the middle of the gap on the wall's centre line (m), ``axis_xy`` the
    unit vector along the wall, ``width`` and ``height`` the gap's size (m).
    """

    center_xy: tuple[float, float]
    axis_xy: tuple[float, float]
    width: float
    height: float


@dataclass
class Handle:
    """A graspable part of an object: the geoms the fingers must close around.

    ``diameter_m`` is the diameter of the (cylindrical) bar the hand wraps; ``site`` is
    the name of a site at the grasp point on the bar whose frame is the hand frame of a
    good grasp (see :func:`grasp_frame_quat`: x approach, y along the bar, z closing).
    """

    name: str
    geoms: tuple[str, ...]
    site: str
    diameter_m: float


@dataclass
class BuiltObject:
    """What an object kind put into the spec, by MuJoCo element name.

    ``root_body`` is the body whose pose is the object's pose; ``bodies`` are all bodies
    of the object (used for weld targets and contact classification); ``handles`` maps a
    handle name to its :class:`Handle`; ``joints`` names the object's own joints.
    """

    name: str
    kind: str
    root_body: str
    bodies: tuple[str, ...]
    handles: dict[str, Handle] = field(default_factory=dict)
    joints: tuple[str, ...] = ()
    openings: tuple[WallOpening, ...] = ()
    params: Any = None
    #: The body a firm grasp welds a hand to (the moving part holding the handles);
    #: defaults to ``root_body``.
    grasp_body: str = ""
    #: Running ground-truth statistics a kind keeps while the world steps (e.g. the
    #: door's mean hinge resistance while opening); read by :meth:`ObjectKind.truth`.
    stats: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.grasp_body:
            self.grasp_body = self.root_body


class ObjectKind(abc.ABC):
    """Builds one kind of object and reads its ground truth.

    Subclasses set :attr:`kind`; the kind's bundle in :mod:`csgc.object_kinds` names
    the subclass (``sim_builder``).
    """

    kind: ClassVar[str]

    @abc.abstractmethod
    def params_from_spec(self, name: str, obj: Any) -> Any:
        """Turn a task-file object model (geometry + ``sim:`` truth) into build parameters."""

    @abc.abstractmethod
    def build(self, spec: mujoco.MjSpec, name: str, params: Any) -> BuiltObject:
        """Add the object's bodies, joints and geoms to ``spec``; return what was added."""

    @abc.abstractmethod
    def truth(self, model: mujoco.MjModel, data: mujoco.MjData, built: BuiltObject) -> dict:
        """Ground truth of the object now, with the keys estimates use (see csgc.sim.truth)."""

    def settle(self, model: mujoco.MjModel, data: mujoco.MjData, built: BuiltObject) -> None:
        """Hook run once after compilation (e.g. to set solver parameters). Default: nothing."""

    unrest_hint: ClassVar[str] = ""
    """The likely cause when the object moves before the first task (``csgc.sim.rest_check``);
    empty: told from how it moved."""

    #: Whether :meth:`before_step` must run before every physics step.
    needs_before_step: ClassVar[bool] = False

    def before_step(self, model: mujoco.MjModel, data: mujoco.MjData, built: BuiltObject) -> None:
        """Hook run before every physics step when ``needs_before_step``. Default: nothing."""


# --- small helpers shared by the kinds -------------------------------------------------


def yaw_quat(yaw_rad: float) -> list[float]:
    """MuJoCo (w, x, y, z) quaternion of a rotation by ``yaw_rad`` about z."""
    return [float(np.cos(yaw_rad / 2)), 0.0, 0.0, float(np.sin(yaw_rad / 2))]


def axis_quat(axis: str) -> list[float]:
    """Quaternion that turns a geom's local z (a cylinder's axis) onto ``axis`` (x, y or z)."""
    s = float(np.sqrt(0.5))
    return {"x": [s, 0.0, s, 0.0], "y": [s, -s, 0.0, 0.0], "z": [1.0, 0.0, 0.0, 0.0]}[axis]


def box_inertia(mass: float, half_size: tuple[float, float, float]) -> list[float]:
    """Principal inertia (kg m^2) of a uniform solid box of ``half_size`` (m) about its centre."""
    hx, hy, hz = (2 * h for h in half_size)
    return [mass * (hy**2 + hz**2) / 12, mass * (hx**2 + hz**2) / 12, mass * (hx**2 + hy**2) / 12]


def add_box(body: mujoco.MjsBody, name: str, half: tuple[float, float, float], pos, *,
            rgba=(0.6, 0.6, 0.6, 1.0), solid: bool = True, **kw) -> mujoco.MjsGeom:
    """Add a box geom; ``solid=False`` makes it visual only (no contacts, no mass)."""
    g = body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=list(half),
                      pos=list(pos), rgba=list(rgba), **kw)
    _collision(g, solid)
    return g


def add_cylinder(body: mujoco.MjsBody, name: str, radius: float, half_length: float, pos,
                 axis: str, *, rgba=(0.3, 0.3, 0.3, 1.0), solid: bool = True,
                 **kw) -> mujoco.MjsGeom:
    """Add a cylinder geom of ``radius`` and ``half_length`` (m) along local ``axis``."""
    g = body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                      size=[radius, half_length, 0.0], pos=list(pos), quat=axis_quat(axis),
                      rgba=list(rgba), **kw)
    _collision(g, solid)
    return g


def _collision(geom: mujoco.MjsGeom, solid: bool) -> None:
    if solid:
        geom.contype, geom.conaffinity = SOLID, SOLID
    else:
        geom.contype, geom.conaffinity = VISUAL_ONLY, VISUAL_ONLY
        geom.group = VISUAL_GROUP
        geom.mass = 0.0
        geom.density = 0.0


def tight_friction_loss(joint: mujoco.MjsJoint, physics_dt: float) -> None:
    """Make a joint's Coulomb friction (``frictionloss``) nearly rigid.

    MuJoCo's friction-loss constraint is soft by default: under a steady force below the
    threshold the joint creeps (about 0.6 mm/s for 7 N on 12 kg at 2 ms). A high
    impedance and a time constant of two physics steps cut the creep ~50x, so that the
    resistance the simulator applies is the task file's number, exactly.
    """
    joint.solimp_friction = [0.99, 0.999, 0.001, 0.5, 2.0]
    joint.solref_friction = [2.0 * physics_dt, 1.0]


def body_pose_xyz_yaw(data: mujoco.MjData, body_id: int) -> list[float]:
    """World pose of a body as ``[x, y, z, yaw_deg]`` (yaw of its x axis about world z)."""
    x, y, z = (float(v) for v in data.xpos[body_id])
    rot = data.xmat[body_id].reshape(3, 3)
    return [x, y, z, float(np.degrees(np.arctan2(rot[1, 0], rot[0, 0])))]


def body_tilt_deg(data: mujoco.MjData, body_id: int) -> float:
    """Angle (deg) between a body's z axis and world z: 0 upright, 90 lying down."""
    return float(np.degrees(np.arccos(np.clip(data.xmat[body_id].reshape(3, 3)[2, 2], -1, 1))))


def grasp_frame_quat(approach, bar) -> list[float]:
    """Quaternion of a handle's grasp frame (the hand frame of a good grasp).

    The robot's hand convention (robot.yaml ``hand_frame_axes``): x = approach direction
    (palm to fingertips), y = the handle's axis, z = x cross y (the closing direction).
    ``approach`` and ``bar`` are given in the parent body's frame and must be orthogonal.
    """
    x = np.asarray(approach, dtype=float)
    x /= np.linalg.norm(x)
    y = np.asarray(bar, dtype=float)
    y /= np.linalg.norm(y)
    rot = np.column_stack([x, y, np.cross(x, y)])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rot.reshape(-1))
    return [float(v) for v in quat]
