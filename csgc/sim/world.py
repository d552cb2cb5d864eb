"""The simulated world: room, objects, robot (and probe hands), grasping, sensors, truth.

``build_world`` assembles one ``mujoco.MjSpec`` from a task file's ``objects:`` (and
``room:``) and a robot description, compiles it and returns a :class:`World` that the
runtime steps. Units: m, rad (deg where a name says so), N, s; world frame z up.

What the controller side may use: :meth:`World.step` (joint and finger targets in,
physics out) and :meth:`World.sensors` (a :class:`csgc.sim.sensors.SensorFrame`).
:meth:`World.truth` is ground truth for logs and evaluation only (see
:mod:`csgc.sim.truth`).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from csgc.sim.faults import OBSTACLE_PARK_XYZ, SensorFaults, add_obstacle_slots
from csgc.sim.grasp import (
    FingerDescriptor,
    GraspEvent,
    GraspSupervisor,
    HandDescriptor,
    add_grasp_welds,
)
from csgc.sim.objects.base import BuiltObject
from csgc.sim.objects.probe_hand import ProbeHandSpec, add_probe_hand
from csgc.sim.objects.registry import object_kind
from csgc.sim.objects.room import Room, build_room

DEFAULT_PHYSICS_DT_S = 0.002


@dataclass
class World:
    """A compiled world and everything needed to run it.

    ``objects`` maps object names to what was built for them; ``robot`` holds the
    robot's bound :class:`csgc.sim.robot.RobotHandles` (None without a robot);
    ``hands`` the grasp descriptors of every hand (robot hands first, then probe hands);
    ``grasp`` switches firm grasps on contact; ``obstacles`` names the obstacle slots.
    """

    model: mujoco.MjModel
    data: mujoco.MjData
    objects: dict[str, BuiltObject]
    robot: Any
    hands: dict[str, HandDescriptor]
    grasp: GraspSupervisor
    obstacles: list[str]
    seed: int = 0
    noise: Any = None
    sensor_faults: SensorFaults = field(default_factory=lambda: SensorFaults(0))
    room: Room | None = None
    vision: Any = None
    """The head camera's :class:`csgc.sim.vision.VisionSensor` (None without a robot or
    without ``sensors.camera`` in its robot.yaml)."""

    def __post_init__(self) -> None:
        kinds = ((object_kind(b.kind), b) for b in self.objects.values())
        self._before_step = [(k, b) for k, b in kinds if k.needs_before_step]

    @property
    def time(self) -> float:
        """Simulation time (s)."""
        return float(self.data.time)

    @property
    def physics_dt(self) -> float:
        """Physics step (s)."""
        return float(self.model.opt.timestep)

    def step(self, q_target: Sequence[float] | None = None,
             hand_targets: Mapping[str, float | Sequence[float]] | None = None,
             n_substeps: int = 1) -> list[GraspEvent]:
        """Apply targets, then advance ``n_substeps`` physics steps.

        ``q_target``: body joint targets (rad, ``RobotDescription.joint_names`` order),
        held by the servos until the next call; None keeps the previous targets.
        ``hand_targets``: hand name -> closure in [0, 1] (0 open, 1 closed) or one
        target per finger (rad, ``hands[hand].joints`` order). Returns the firm-grasp
        changes that happened during these steps.
        """
        if q_target is not None:
            from csgc.sim.robot import apply_joint_targets

            if self.robot is None:
                raise RuntimeError("this world has no robot; q_target cannot be applied")
            apply_joint_targets(self.data, self.robot, q_target)
        for hand, target in (hand_targets or {}).items():
            if hand not in self.hands:
                raise KeyError(f"unknown hand {hand!r}; known: {', '.join(self.hands)}")
            self.grasp.command(self.data, hand, target)
        events: list[GraspEvent] = []
        for _ in range(int(n_substeps)):
            for kind, built in self._before_step:
                kind.before_step(self.model, self.data, built)
            mujoco.mj_step(self.model, self.data)
            events.extend(self.grasp.update(self.data))
        return events

    @property
    def grasp_events(self) -> list[GraspEvent]:
        """Every firm-grasp change since the world was built (simulator-side, for logs)."""
        return self.grasp.events

    def sensors(self):
        """The robot's sensor readings now (with the configured noise and sensor faults)."""
        from csgc.sim.sensors import read_sensors

        if self.robot is None:
            raise RuntimeError("this world has no robot, hence no robot sensors")
        frame = read_sensors(self.model, self.data, self.robot, self.noise)
        return self.sensor_faults.apply(frame)

    def sightings(self) -> tuple:
        """The objects the head camera recognised in the image taken now, if one is due
        (:mod:`csgc.sim.vision`); () between images or without a camera."""
        if self.vision is None or not self.vision.due(float(self.data.time)):
            return ()
        return self.vision.sight(float(self.data.time))

    def truth(self) -> dict[str, dict]:
        """Ground truth of every object now (for logs and evaluation only)."""
        from csgc.sim.truth import world_truth

        return world_truth(self)

    # --- probe hands (tests, calibration) -------------------------------------------------

    def set_probe_pose(self, hand: str, xyz: Sequence[float],
                       quat: Sequence[float] | None = None) -> None:
        """Move a probe hand's mocap mount to ``xyz`` (m) and ``quat`` (w, x, y, z), world."""
        mocap = self.model.body_mocapid[self.model.body(f"{hand}/mount").id]
        self.data.mocap_pos[mocap] = xyz
        if quat is not None:
            self.data.mocap_quat[mocap] = quat

    def probe_pose(self, hand: str) -> tuple[np.ndarray, np.ndarray]:
        """The probe hand mount's commanded position (m) and quaternion (w, x, y, z)."""
        mocap = self.model.body_mocapid[self.model.body(f"{hand}/mount").id]
        return self.data.mocap_pos[mocap].copy(), self.data.mocap_quat[mocap].copy()

    def probe_wrench(self, hand: str) -> np.ndarray:
        """Wrench the environment applies on a probe hand, in its palm frame (N, N m).

        As the robot's wrist sensors: MuJoCo's force/torque at the palm (mount on hand
        subtree) with the hand's own static weight removed.
        """
        m, d = self.model, self.data
        f = d.sensor(f"{hand}/ft_force").data
        t = d.sensor(f"{hand}/ft_torque").data
        site = m.site(f"{hand}/ft").id
        body = m.body(hand).id
        rot = d.site_xmat[site].reshape(3, 3)
        weight = m.body_subtreemass[body] * m.opt.gravity
        lever = d.subtree_com[body] - d.site_xpos[site]
        return np.concatenate([-f - rot.T @ weight, -t - rot.T @ np.cross(lever, weight)])

    def finger_positions(self, hand: str) -> np.ndarray:
        """Finger joint positions of a hand (rad or m), as its encoders read them."""
        m = self.model
        joints = [m.actuator(f.actuator).trnid[0] for f in self.hands[hand].fingers]
        return np.array([self.data.qpos[m.jnt_qposadr[j]] for j in joints])


def build_world(
    objects: Mapping[str, Any] | Any,
    robot_desc: Any = None,
    *,
    base_xyz: Sequence[float] | None = None,
    base_yaw: float = 0.0,
    room: Room | Any | None = None,
    physics_dt: float = DEFAULT_PHYSICS_DT_S,
    seed: int = 0,
    noise: Any = None,
    probe_hands: Sequence[ProbeHandSpec] = (),
    obstacle_slots: int = 2,
) -> World:
    """Build and compile the world.

    ``objects``: the task file's objects by name (``csgc.spec.models`` objects), or a
    whole ``TaskFile`` or ``LoadedTaskFile`` (its ``objects`` and ``room`` are used). ``robot_desc``: a
    ``csgc.robots.RobotDescription``, a robot name, or None (objects only).
    ``base_xyz``/``base_yaw`` (m, rad): the robot's initial trunk position and heading
    (default: standing height at the origin); the robot is then stood on the floor in
    its standing posture. ``room``: a :class:`Room`, a ``csgc.spec.models.Room`` or None
    (open floor, no walls). ``noise``: a ``csgc.sim.noise.NoiseConfig`` (seeded with
    ``seed``) or a ready ``SensorNoise``, applied to every sensor read; None: exact. ``probe_hands``: mocap test hands to add. ``obstacle_slots``:
    hidden boxes the ``obstacle`` fault can move in.
    """
    if hasattr(objects, "model") and hasattr(objects.model, "tasks"):  # a LoadedTaskFile
        objects = objects.model
    if hasattr(objects, "objects") and hasattr(objects, "tasks"):  # a whole TaskFile
        if room is None:
            room = objects.room
        objects = objects.objects
    if room is not None and not isinstance(room, Room):
        room = Room.from_spec(room)
    if noise is not None and not hasattr(noise, "apply"):  # a NoiseConfig: seed it here
        from csgc.sim.noise import SensorNoise

        noise = SensorNoise(noise, seed)

    spec = mujoco.MjSpec()
    spec.modelname = "csgc_world"
    from csgc.sim.robot import set_physics_options

    set_physics_options(spec, physics_dt)  # (add_robot sets the same again)
    spec.compiler.fusestatic = False
    spec.compiler.degree = False  # every angle given to this spec is in radians

    built: dict[str, BuiltObject] = {}
    for name, obj in objects.items():
        kind = object_kind(obj.kind)
        built[name] = kind.build(spec, name, kind.params_from_spec(name, obj))
    openings = [op for b in built.values() for op in b.openings]
    build_room(spec, room, openings)
    obstacles = add_obstacle_slots(spec, obstacle_slots)

    handles, hands = None, {}
    if robot_desc is not None:
        from csgc.robots import load_robot
        from csgc.sim.robot import add_robot

        if isinstance(robot_desc, str):
            robot_desc = load_robot(robot_desc)
        handles = add_robot(spec, robot_desc, None if base_xyz is None else tuple(base_xyz),
                            base_yaw, timestep=physics_dt)
        hands.update(_robot_hands(spec, handles))
    for probe in probe_hands:
        hands[probe.name] = add_probe_hand(spec, probe)
    add_grasp_welds(spec, list(hands.values()), built)

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Attaching a spec with an empty prefix")
        model = spec.compile()
    data = mujoco.MjData(model)
    if handles is not None:
        from csgc.sim.robot import set_initial_posture

        handles.bind(model)
        set_initial_posture(model, data, handles)
    for name, b in built.items():
        object_kind(b.kind).settle(model, data, b)
    grasp = GraspSupervisor(model, list(hands.values()), built)
    for hand in hands:
        grasp.command(data, hand, 0.0)
    mujoco.mj_forward(model, data)
    vision = None
    if handles is not None and handles.desc.sensors.camera is not None:
        from csgc.sim.vision import VisionSensor

        vision = VisionSensor(model, data, handles.desc.sensors.camera, built, seed)
    return World(model=model, data=data, objects=built, robot=handles, hands=hands,
                 grasp=grasp, obstacles=obstacles, seed=seed, noise=noise,
                 sensor_faults=SensorFaults(seed), room=room, vision=vision)


def _robot_hands(spec: mujoco.MjSpec, handles: Any) -> dict[str, HandDescriptor]:
    """Grasp descriptors of the robot's hands; names the robot's finger geoms for contacts.

    The hand body (the one a firm grasp welds) is the body beyond the wrist F/T sensor;
    the grasp frame is robot.yaml's ``frames.<hand>``; a finger's contact geoms are all
    solid geoms of its joint's body and descendants.
    """
    desc = handles.desc
    out = {}
    for hand, hand_desc in desc.hands.items():
        fingers = []
        for k, joint in enumerate(hand_desc.joints):
            body = spec.joint(handles.name(joint)).parent
            geoms = []
            for g_idx, geom in enumerate(_subtree_geoms(body)):
                if geom.contype == 0 and geom.conaffinity == 0:
                    continue
                if not geom.name:
                    geom.name = f"{handles.name(joint)}/contact{g_idx}"
                geoms.append(geom.name)
            fingers.append(FingerDescriptor(
                name=handles.name(joint), geoms=tuple(geoms),
                actuator=handles.hand_actuators[hand][k],
                open_ctrl=float(hand_desc.open[k]), closed_ctrl=float(hand_desc.closed[k]),
            ))
        out[hand] = HandDescriptor(name=hand,
                                   body=handles.name(desc.sensors.wrench[hand].body),
                                   fingers=tuple(fingers),
                                   grasp_frame_body=handles.name(getattr(desc.frames, hand)))
    return out


def _subtree_geoms(body: mujoco.MjsBody) -> list[mujoco.MjsGeom]:
    geoms = list(body.geoms)
    for child in body.bodies:
        geoms.extend(_subtree_geoms(child))
    return geoms


__all__ = ["DEFAULT_PHYSICS_DT_S", "OBSTACLE_PARK_XYZ", "World", "build_world"]
