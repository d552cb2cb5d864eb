"""Fault injection, simulator side: hooks the runtime calls to disturb a run on purpose.

Each hook acts on a :class:`csgc.sim.world.World` now and returns a dict describing what
it did (for ``events.jsonl``):

- :func:`early_grasp` (command level): close a hand's fingers now, before the hand
  reached the handle; the override holds until the controller releases the hand (it
  commands closed, then open), as when a grasp command was sent too early.
- :func:`grasp_slip`: force a holding hand's fingers open now (the firm grasp lets go),
  until the controller commands that hand open as well (a handle slipping out of the hand).
- :func:`add_obstacle` / :func:`remove_obstacle`: move one of the hidden box obstacles
  created at build time (:func:`add_obstacle_slots`) into the scene, resized.
- :func:`change_mass`: change an object's true mass at run time (``body_mass`` and the
  inertia scaled by the same ratio; the COM stays).
- :func:`sensor_noise` / :func:`sensor_dropout`: extra Gaussian noise on one sensor, or
  a sensor that holds its last value, for a time window (:class:`SensorFaults`).
- :func:`apply_fault`: dispatch a task file fault (``csgc.spec.models`` ``Fault``).
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

if TYPE_CHECKING:
    from csgc.sim.world import World

#: Where unused obstacles wait: high above the scene, out of every contact (m, world).
OBSTACLE_PARK_XYZ = (0.0, 0.0, 50.0)
#: Size of an obstacle slot at build time (m, full sizes); resized when enabled.
DEFAULT_OBSTACLE_SIZE_M = (0.3, 0.3, 0.5)

#: Task-file sensor names (robot.yaml names) -> SensorFrame channel.
_FRAME_SENSORS = {"joints": "q", "joint_velocities": "dq", "imu": "imu"}


def add_obstacle_slots(spec: mujoco.MjSpec, count: int) -> list[str]:
    """Create ``count`` hidden box obstacles (mocap bodies, i.e. static but movable)."""
    names = []
    for k in range(count):
        name = f"fault_obstacle_{k}"
        body = spec.worldbody.add_body(name=name, mocap=True,
                                       pos=[OBSTACLE_PARK_XYZ[0] + 2.0 * k,
                                            *OBSTACLE_PARK_XYZ[1:]])
        body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX,
                      size=[s / 2 for s in DEFAULT_OBSTACLE_SIZE_M], rgba=[0.8, 0.2, 0.2, 1.0])
        names.append(name)
    return names


def early_grasp(world: World, hand: str) -> dict:
    """Close ``hand`` now, whatever the controller commands, until it releases the hand."""
    world.grasp.force_closure(world.data, hand, 1.0)
    return {"fault": "early-grasp", "t": world.time, "hand": hand,
            "fingers_q": [float(v) for v in world.finger_positions(hand)]}


def grasp_slip(world: World, hand: str) -> dict:
    """Open ``hand`` now, whatever the controller commands, until it commands the hand open."""
    held = world.grasp.held_object(hand)
    world.grasp.force_closure(world.data, hand, 0.0)
    return {"fault": "grasp-slip", "t": world.time, "hand": hand, "was_holding": held}


def add_obstacle(world: World, xyz, yaw_deg: float = 0.0,
                 size_m=DEFAULT_OBSTACLE_SIZE_M) -> dict:
    """Put a box obstacle of ``size_m`` (full sizes, m) with its bottom centre at ``xyz``."""
    m, d = world.model, world.data
    for name in world.obstacles:
        body = m.body(name)
        mocap = m.body_mocapid[body.id]
        if d.mocap_pos[mocap][2] >= OBSTACLE_PARK_XYZ[2] - 1.0:
            break
    else:
        raise RuntimeError(f"all {len(world.obstacles)} obstacle slots are in use")
    geom = m.geom(name).id
    half = np.asarray(size_m, dtype=float) / 2
    m.geom_size[geom] = half
    m.geom_rbound[geom] = float(np.linalg.norm(half))
    m.geom_aabb[geom] = np.concatenate([np.zeros(3), half])
    yaw = np.radians(yaw_deg)
    d.mocap_pos[mocap] = [xyz[0], xyz[1], xyz[2] + half[2]]
    d.mocap_quat[mocap] = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
    mujoco.mj_forward(m, d)
    return {"fault": "obstacle", "t": world.time, "slot": name,
            "xyz": [float(v) for v in xyz], "yaw_deg": float(yaw_deg),
            "size_m": [float(v) for v in size_m]}


def remove_obstacle(world: World, slot: str) -> dict:
    """Park obstacle ``slot`` out of the scene again."""
    m, d = world.model, world.data
    mocap = m.body_mocapid[m.body(slot).id]
    d.mocap_pos[mocap] = [OBSTACLE_PARK_XYZ[0] + 2.0 * world.obstacles.index(slot),
                          *OBSTACLE_PARK_XYZ[1:]]
    return {"fault": "obstacle-removed", "t": world.time, "slot": slot}


def change_mass(world: World, obj: str, *, delta_kg: float | None = None,
                new_mass_kg: float | None = None) -> dict:
    """Change object ``obj``'s true mass by ``delta_kg`` or to ``new_mass_kg`` (kg).

    The rotational inertia is scaled by the same ratio and the COM kept, as if the
    object's material got denser. Subtree masses are updated.
    """
    if (delta_kg is None) == (new_mass_kg is None):
        raise ValueError("give exactly one of delta_kg and new_mass_kg")
    m = world.model
    body = m.body(world.objects[obj].grasp_body).id
    old = float(m.body_mass[body])
    new = old + delta_kg if delta_kg is not None else float(new_mass_kg)
    if new <= 0:
        raise ValueError(f"mass of {obj!r} would become {new} kg")
    m.body_mass[body] = new
    m.body_inertia[body] *= new / old
    m.body_subtreemass[:] = m.body_mass
    for i in range(m.nbody - 1, 0, -1):
        m.body_subtreemass[m.body_parentid[i]] += m.body_subtreemass[i]
    return {"fault": "mass-change", "t": world.time, "object": obj,
            "mass_before_kg": old, "mass_after_kg": new}


def sensor_noise(world: World, sensor: str, std: float, duration_s: float | None = None) -> dict:
    """Add Gaussian noise of ``std`` (the sensor's units) to ``sensor`` from now on."""
    channel = world.sensor_faults.channel_for(sensor, world)
    t_end = None if duration_s is None else world.time + duration_s
    world.sensor_faults.noise_windows.append((channel, world.time, t_end, float(std)))
    return {"fault": "sensor-noise", "t": world.time, "sensor": sensor, "channel": channel,
            "std": float(std), "until_s": t_end}


def sensor_dropout(world: World, sensor: str, duration_s: float) -> dict:
    """Make ``sensor`` hold its last value for ``duration_s`` (s) from now on."""
    channel = world.sensor_faults.channel_for(sensor, world)
    if world.robot is not None:
        world.sensors()  # the value to hold is the reading at the fault's start
    t_end = world.time + duration_s
    world.sensor_faults.dropout_windows.append((channel, world.time, t_end))
    return {"fault": "sensor-dropout", "t": world.time, "sensor": sensor, "channel": channel,
            "until_s": t_end}


def apply_fault(world: World, fault: Any, *, task_object: str | None = None,
                hand: str | None = None) -> dict:
    """Inject a task file fault (a ``csgc.spec.models`` fault) now.

    ``task_object`` is the object of the fault's task (the default for ``mass-change``);
    ``hand`` the hand an ``early-grasp`` closes or a ``grasp-slip`` opens (the runtime
    knows the task's hands).
    """
    kind = fault.kind
    if kind == "early-grasp":
        if hand is None:
            raise ValueError("early-grasp needs the hand that is reaching")
        return early_grasp(world, hand)
    if kind == "grasp-slip":
        if hand is None:
            raise ValueError("grasp-slip needs the hand that slips")
        return grasp_slip(world, hand)
    if kind == "obstacle":
        return add_obstacle(world, fault.pose.xyz, fault.pose.yaw_deg, fault.size_m)
    if kind == "mass-change":
        obj = fault.object or task_object
        if obj is None:
            raise ValueError("mass-change names no object and no task object was given")
        return change_mass(world, obj, delta_kg=fault.delta_kg)
    if kind == "sensor-noise":
        return sensor_noise(world, fault.sensor, fault.std, fault.duration_s)
    if kind == "sensor-dropout":
        return sensor_dropout(world, fault.sensor, fault.duration_s)
    raise ValueError(f"unknown fault kind {kind!r}")


class SensorFaults:
    """Per-sensor noise and dropout windows applied to every ``SensorFrame`` (seeded).

    Channels are ``SensorFrame`` fields: ``q``, ``dq``, ``imu``, ``wrench:<key>`` and
    ``hand_q:<hand>``. Task files name sensors as robot.yaml does: a wrench sensor key
    (``left_hand``, ``right_foot``...), ``imu``, ``joints``, ``joint_velocities``, or
    ``<hand>_fingers`` for a hand's finger encoders. A noise ``std`` applies to every
    component of the channel (a wrench's forces in N and torques in N m alike; the
    IMU's gyro and accelerometer).
    """

    def __init__(self, seed: int) -> None:
        self._rng = np.random.default_rng(seed + 7919)
        self.noise_windows: list[tuple[str, float, float | None, float]] = []
        self.dropout_windows: list[tuple[str, float, float]] = []
        self._last_frame: Any = None  # the last frame delivered (its channels: _last)

    @staticmethod
    def channel_for(sensor: str, world: World) -> str:
        """The frame channel of a task-file sensor name (ValueError listing known names)."""
        known = dict(_FRAME_SENSORS)
        if world.robot is not None:
            for key in world.robot.wrench_sensors:
                known[key] = f"wrench:{key}"
            for hand in world.robot.hand_joints:
                known[f"{hand}_fingers"] = f"hand_q:{hand}"
        if sensor not in known:
            raise ValueError(f"unknown sensor {sensor!r}; known: {', '.join(sorted(known))}")
        return known[sensor]

    def _get(self, frame, channel: str):
        if channel.startswith("wrench:"):
            return frame.wrench[channel.split(":", 1)[1]]
        if channel.startswith("hand_q:"):
            return frame.hand_q[channel.split(":", 1)[1]]
        if channel == "imu":
            return (frame.imu_gyro, frame.imu_acc)
        return getattr(frame, channel)

    def _set(self, frame, channel: str, value):
        if channel.startswith("wrench:"):
            return replace(frame, wrench={**frame.wrench, channel.split(":", 1)[1]: value})
        if channel.startswith("hand_q:"):
            return replace(frame, hand_q={**frame.hand_q, channel.split(":", 1)[1]: value})
        if channel == "imu":
            return replace(frame, imu_gyro=value[0], imu_acc=value[1])
        return replace(frame, **{channel: value})

    def apply(self, frame):
        """The frame with the active noise and dropout windows applied (a new frame; the
        same one when no window is active).

        Every delivered value is remembered, so a dropout that starts now holds the last
        reading the controller got.
        """
        if not self.noise_windows and not self.dropout_windows:  # nothing to apply
            self._last_frame = frame
            return frame
        t, last = frame.t, self._last()
        active = {c for c, t0, t1, _ in self.noise_windows if t >= t0 and (t1 is None or t < t1)}
        active |= {c for c, t0, t1 in self.dropout_windows if t0 <= t < t1}
        for channel in sorted(active):
            value = self._get(frame, channel)
            std = sum(s for c, t0, t1, s in self.noise_windows
                      if c == channel and t >= t0 and (t1 is None or t < t1))
            if std > 0:
                value = (tuple(v + self._rng.normal(0, std, np.shape(v)) for v in value)
                         if isinstance(value, tuple)
                         else value + self._rng.normal(0, std, np.shape(value)))
            dropped = any(c == channel and t0 <= t < t1 for c, t0, t1 in self.dropout_windows)
            if dropped and channel in last:
                value = last[channel]
            frame = self._set(frame, channel, value)
        self._remember(frame)
        return frame

    def _remember(self, frame) -> None:
        self._last_frame = frame

    def _last(self) -> dict[str, Any]:
        """The last delivered frame's values by channel (empty before the first frame)."""
        frame = self._last_frame
        if frame is None:
            return {}
        return {"q": frame.q, "dq": frame.dq, "imu": (frame.imu_gyro, frame.imu_acc),
                **{f"wrench:{k}": v for k, v in frame.wrench.items()},
                **{f"hand_q:{h}": v for h, v in frame.hand_q.items()}}
