"""The robot in MuJoCo, built from the same URDF PlaCo reads.

``add_robot`` loads ``desc.urdf_path`` with ``mujoco.MjSpec.from_file``, attaches it to a
world spec being built (optionally with a name prefix), and adds what a URDF cannot say:

- a free joint on the root link (MuJoCo's URDF importer welds the root to the world);
- a position actuator per joint (stiff joint servos as on HRP-2: ``kp``, ``kv`` from the
  gain groups of robot.yaml, force range = the URDF effort limit, control range = the
  joint range), joint armature and passive damping;
- sites and sensors: 6-axis force/torque (MuJoCo ``force`` + ``torque``) at both wrists and
  both ankles, on a site at the origin of the body beyond the sensor (``hand_link`` /
  ``foot_link``, whose origin is where the F/T sensor sits); ``jointpos``/``jointvel``
  encoders for every body and finger joint; ``actuatorfrc`` (the servo's output torque,
  N m) on the torque-sensed joints of robot.yaml (``sensors.joint_torque``); a trunk IMU
  (``framequat``, ``gyro``, ``accelerometer``) at the ``imu`` frame;
- contact filtering: robot collision geoms have ``contype=2, conaffinity=1`` so they collide
  with world geoms (which must keep bit 0 of ``contype``, MuJoCo's default) but never with
  each other (no self-collision, legs included). Finger cylinders become capsules with
  stiff contacts. Collision geoms are named ``<body>/collision<i>`` (e.g.
  ``left_foot_link/collision0``, the sole).

Physics options (``implicitfast`` integrator, time step) are set on the world spec by
``set_physics_options`` (called by ``add_robot``).

Units: metres, radians, newtons, seconds. Frames: world z up.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import mujoco
import numpy as np

from csgc.robots import FOOT_NAMES, HAND_NAMES, WRENCH_SENSOR_NAMES, RobotDescription

DEFAULT_TIMESTEP_S = 0.002
ROBOT_CONTYPE = 2  # bit 1: robot geoms
ROBOT_CONAFFINITY = 1  # collide with bit 0 (the world's default contype)
FINGER_SOLREF_TIMECONST = 0.004  # s; MuJoCo clamps it to >= 2 x timestep
CONTACT_IMPRATIO = 10.0  # frictional to normal constraint impedance (set_physics_options)


def set_physics_options(spec: mujoco.MjSpec, timestep: float = DEFAULT_TIMESTEP_S) -> None:
    """The physics of every csgc world (task worlds and the robot-only benches alike):
    integrator ``implicitfast`` (stable with stiff servos), the physics step (s), and
    elliptic friction cones with impedance ratio ``CONTACT_IMPRATIO``, which make static
    friction nearly rigid: a shelf pushed at 0.8 mu m g creeps < 1 mm/s (pyramidal cones,
    impratio 1: 3.5 mm/s), and a sole loaded under a 20 N push per hand no longer creeps
    (the 1 m bench walk's odometry error 2.2 -> 0.1 cm)."""
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = CONTACT_IMPRATIO
    spec.compiler.fusestatic = False  # keep fixed-joint frames (feet, hands, sensors) as bodies


@dataclass
class RobotHandles:
    """Names of the robot's MuJoCo elements, and their ids once ``bind(model)`` ran.

    Joint order follows ``RobotDescription.joint_names``; finger order follows
    ``RobotDescription.hands[hand].joints``. Wrench keys are ``WRENCH_SENSOR_NAMES``.
    """

    desc: RobotDescription
    prefix: str
    root_body: str
    free_joint: str
    joints: tuple[str, ...]
    hand_joints: dict[str, tuple[str, ...]]
    actuators: tuple[str, ...]
    hand_actuators: dict[str, tuple[str, ...]]
    wrench_sites: dict[str, str]
    wrench_sensors: dict[str, tuple[str, str]]  # key -> (force sensor, torque sensor)
    imu_site: str
    imu_sensors: tuple[str, str, str]  # framequat, gyro, accelerometer
    jointpos_sensors: tuple[str, ...]
    jointvel_sensors: tuple[str, ...]
    hand_jointpos_sensors: dict[str, tuple[str, ...]]
    torque_sensors: tuple[str, ...] = ()  # actuatorfrc, RobotDescription.torque_joints order
    # --- filled by bind(model) ---
    bound: bool = False
    qpos_adr: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    dof_adr: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    actuator_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    hand_qpos_adr: dict[str, np.ndarray] = field(default_factory=dict)
    hand_actuator_ids: dict[str, np.ndarray] = field(default_factory=dict)
    free_qpos_adr: int = -1
    free_dof_adr: int = -1
    root_body_id: int = -1
    body_ids: dict[str, int] = field(default_factory=dict)
    site_ids: dict[str, int] = field(default_factory=dict)
    sensor_adr: dict[str, int] = field(default_factory=dict)
    # sensordata indices for fast reads (see csgc.sim.sensors.read_sensors)
    q_sensor_idx: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    dq_sensor_idx: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    hand_q_sensor_idx: dict[str, np.ndarray] = field(default_factory=dict)
    tau_sensor_idx: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    wrench_keys: tuple[str, ...] = ()
    wrench_sensor_idx: np.ndarray = field(
        default_factory=lambda: np.zeros((0, 6), int)
    )  # [key, f+t]
    wrench_site_idx: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    wrench_body_idx: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    imu_sensor_idx: tuple[np.ndarray, np.ndarray, np.ndarray] = ()

    def name(self, element: str) -> str:
        """The element's name in the compiled model (prefix applied)."""
        return self.prefix + element

    def bind(self, model: mujoco.MjModel) -> RobotHandles:
        """Resolve every name to ids/addresses in ``model``; returns self."""

        def jid(n: str) -> int:
            return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)

        def check(kind: mujoco.mjtObj, n: str) -> int:
            i = mujoco.mj_name2id(model, kind, n)
            if i < 0:
                raise KeyError(f"{kind.name} {n!r} not in the compiled model")
            return i

        for n in (
            self.joints
            + tuple(j for js in self.hand_joints.values() for j in js)
            + (self.free_joint,)
        ):
            check(mujoco.mjtObj.mjOBJ_JOINT, n)
        self.qpos_adr = np.array([model.jnt_qposadr[jid(n)] for n in self.joints], dtype=int)
        self.dof_adr = np.array([model.jnt_dofadr[jid(n)] for n in self.joints], dtype=int)
        self.actuator_ids = np.array(
            [check(mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in self.actuators], dtype=int
        )
        self.hand_qpos_adr = {
            h: np.array([model.jnt_qposadr[jid(n)] for n in js], dtype=int)
            for h, js in self.hand_joints.items()
        }
        self.hand_actuator_ids = {
            h: np.array([check(mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in acts], dtype=int)
            for h, acts in self.hand_actuators.items()
        }
        free = jid(self.free_joint)
        self.free_qpos_adr = int(model.jnt_qposadr[free])
        self.free_dof_adr = int(model.jnt_dofadr[free])
        self.root_body_id = check(mujoco.mjtObj.mjOBJ_BODY, self.root_body)
        self.site_ids = {
            s: check(mujoco.mjtObj.mjOBJ_SITE, s)
            for s in (*self.wrench_sites.values(), self.imu_site)
        }
        self.body_ids = {
            key: int(model.site_bodyid[self.site_ids[s]]) for key, s in self.wrench_sites.items()
        }
        sensors = [s for pair in self.wrench_sensors.values() for s in pair]
        sensors += [*self.imu_sensors, *self.jointpos_sensors, *self.jointvel_sensors]
        sensors += [s for ss in self.hand_jointpos_sensors.values() for s in ss]
        sensors += list(self.torque_sensors)
        self.sensor_adr = {
            s: int(model.sensor_adr[check(mujoco.mjtObj.mjOBJ_SENSOR, s)]) for s in sensors
        }

        def span(name: str, n: int) -> np.ndarray:
            return np.arange(self.sensor_adr[name], self.sensor_adr[name] + n)

        self.q_sensor_idx = np.array([self.sensor_adr[s] for s in self.jointpos_sensors], dtype=int)
        self.dq_sensor_idx = np.array(
            [self.sensor_adr[s] for s in self.jointvel_sensors], dtype=int
        )
        self.hand_q_sensor_idx = {
            h: np.array([self.sensor_adr[s] for s in ss], dtype=int)
            for h, ss in self.hand_jointpos_sensors.items()
        }
        self.tau_sensor_idx = np.array([self.sensor_adr[s] for s in self.torque_sensors],
                                       dtype=int)
        self.wrench_keys = tuple(self.wrench_sensors)
        self.wrench_sensor_idx = np.array(
            [np.concatenate([span(f, 3), span(t, 3)]) for f, t in self.wrench_sensors.values()],
            dtype=int,
        )
        self.wrench_site_idx = np.array(
            [self.site_ids[self.wrench_sites[k]] for k in self.wrench_keys], dtype=int
        )
        self.wrench_body_idx = np.array([self.body_ids[k] for k in self.wrench_keys], dtype=int)
        quat_s, gyro_s, acc_s = self.imu_sensors
        self.imu_sensor_idx = (span(quat_s, 4), span(gyro_s, 3), span(acc_s, 3))
        self.bound = True
        return self

    def require_bound(self) -> None:
        if not self.bound:
            raise RuntimeError("RobotHandles.bind(model) must be called after compiling the spec")


def _yaw_quat(yaw: float) -> list[float]:
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def _configure_geoms(body: mujoco.MjsBody) -> None:
    """Robot collision filtering and finger capsules, recursively over the attached subtree."""
    collision_index = 0
    for geom in body.geoms:
        if geom.contype == 0 and geom.conaffinity == 0:
            continue  # visual geom (group 1)
        if not geom.name:
            geom.name = f"{body.name}/collision{collision_index}"
        collision_index += 1
        geom.contype = ROBOT_CONTYPE
        geom.conaffinity = ROBOT_CONAFFINITY
        geom.condim = 3
        if geom.type == mujoco.mjtGeom.mjGEOM_CYLINDER:
            geom.type = mujoco.mjtGeom.mjGEOM_CAPSULE  # same radius and half-length
            geom.solref = [FINGER_SOLREF_TIMECONST, 1.0]  # stiff finger pads: small penetration
    for child in body.bodies:
        _configure_geoms(child)


_EMPTY_PREFIX_WARNING = "Attaching a spec with an empty prefix"


def _attach_quietly(frame: mujoco.MjsFrame, body: mujoco.MjsBody, prefix: str) -> mujoco.MjsBody:
    """``frame.attach_body`` without MuJoCo's note about empty prefixes (other warnings pass)."""
    previous = mujoco.get_mju_user_warning()

    def forward(message: str) -> None:
        if not message.startswith(_EMPTY_PREFIX_WARNING):
            (previous or (lambda m: print(f"WARNING: {m}")))(message)

    mujoco.set_mju_user_warning(forward)
    try:
        return frame.attach_body(body, prefix, "")
    finally:
        mujoco.set_mju_user_warning(previous)


def _frame_pose_in(spec: mujoco.MjSpec, desc: RobotDescription, frame: str, body: mujoco.MjsBody):
    """Pose (pos, quat wxyz) of the URDF frame ``frame`` in ``body``: itself or a fixed child.

    Sensor sites sit at their robot.yaml frame but on the body whose interaction they
    measure (F/T) or which carries them (IMU).
    """
    if frame == body.name:
        return [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]
    child = spec.body(frame)
    if child is None or child.parent.name != body.name or child.joints:
        raise KeyError(
            f"{desc.urdf_path}: sensor frame {frame!r} must be {body.name!r} or a fixed child of it"
        )
    return list(child.pos), list(child.quat)


def add_robot(
    spec: mujoco.MjSpec,
    desc: RobotDescription,
    base_xyz: tuple[float, float, float] | None = None,
    base_yaw: float = 0.0,
    prefix: str = "",
    timestep: float = DEFAULT_TIMESTEP_S,
) -> RobotHandles:
    """Attach the robot to ``spec`` (a world being built) and return its handles (unbound).

    ``base_xyz`` is the initial trunk position in the world (default: the standing trunk
    height of robot.yaml above the origin); ``base_yaw`` (rad) its heading. Element names
    get ``prefix``. Also sets the world's physics options (see ``set_physics_options``).
    After ``model = spec.compile()`` call ``handles.bind(model)``, then
    ``set_initial_posture`` to stand the robot on the floor.
    """
    if base_xyz is None:
        base_xyz = (0.0, 0.0, desc.standing.trunk_height_m)
    set_physics_options(spec, timestep)
    urdf = mujoco.MjSpec.from_file(str(desc.urdf_path))
    root_name = desc.frames.trunk
    frame = spec.worldbody.add_frame(pos=list(base_xyz), quat=_yaw_quat(base_yaw))
    root = _attach_quietly(frame, urdf.body(root_name), prefix)
    root.add_freejoint(name=prefix + "root")
    _configure_geoms(root)

    def p(n: str) -> str:
        return prefix + n

    all_joints = list(desc.joint_names) + list(desc.hand_joint_names)
    for jname in all_joints:
        joint = spec.joint(p(jname))
        if joint is None:
            raise KeyError(
                f"{desc.urdf_path}: joint {jname!r} named in robot.yaml is not in the URDF"
            )
        gains = desc.gains_for(jname)
        joint.armature = gains.armature
        joint.damping[0] = gains.damping  # MuJoCo 4: damping polynomial, [0] = linear term
        effort = float(abs(joint.actfrcrange[1]))
        act = spec.add_actuator(name=p(jname), target=p(jname), trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=gains.kp, kv=gains.kv)
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.ctrlrange = np.array(joint.range, dtype=float)
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = np.array([-effort, effort])
        spec.add_sensor(
            name=p(jname + "_pos"),
            type=mujoco.mjtSensor.mjSENS_JOINTPOS,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            objname=p(jname),
        )
        spec.add_sensor(
            name=p(jname + "_vel"),
            type=mujoco.mjtSensor.mjSENS_JOINTVEL,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            objname=p(jname),
        )

    wrench_sites: dict[str, str] = {}
    wrench_sensors: dict[str, tuple[str, str]] = {}
    for key in WRENCH_SENSOR_NAMES:
        sensor = desc.sensors.wrench[key]
        body = spec.body(p(sensor.body))
        if body is None:
            raise KeyError(f"{desc.urdf_path}: sensor body {sensor.body!r} is not in the URDF")
        pos, quat = _frame_pose_in(spec, desc, p(sensor.frame), body)
        site = body.add_site(
            name=p(sensor.frame + "_site"), pos=pos, quat=quat, size=[0.01, 0.01, 0.01], group=3
        )
        force = spec.add_sensor(
            name=p(key + "_force"),
            type=mujoco.mjtSensor.mjSENS_FORCE,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            objname=site.name,
        )
        torque = spec.add_sensor(
            name=p(key + "_torque"),
            type=mujoco.mjtSensor.mjSENS_TORQUE,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            objname=site.name,
        )
        wrench_sites[key] = site.name
        wrench_sensors[key] = (force.name, torque.name)

    imu_body = spec.body(p(desc.sensors.imu.body))
    pos, quat = _frame_pose_in(spec, desc, p(desc.sensors.imu.frame), imu_body)
    imu_site = imu_body.add_site(
        name=p("imu_site"), pos=pos, quat=quat, size=[0.01, 0.01, 0.01], group=3
    )
    quat = spec.add_sensor(
        name=p("imu_quat"),
        type=mujoco.mjtSensor.mjSENS_FRAMEQUAT,
        objtype=mujoco.mjtObj.mjOBJ_SITE,
        objname=imu_site.name,
    )
    gyro = spec.add_sensor(
        name=p("imu_gyro"),
        type=mujoco.mjtSensor.mjSENS_GYRO,
        objtype=mujoco.mjtObj.mjOBJ_SITE,
        objname=imu_site.name,
    )
    acc = spec.add_sensor(
        name=p("imu_acc"),
        type=mujoco.mjtSensor.mjSENS_ACCELEROMETER,
        objtype=mujoco.mjtObj.mjOBJ_SITE,
        objname=imu_site.name,
    )

    torque_sensors = []
    for jname in desc.torque_joints:  # the servo's output torque (N m), actuatorfrc
        torque_sensors.append(spec.add_sensor(
            name=p(jname + "_tau"),
            type=mujoco.mjtSensor.mjSENS_ACTUATORFRC,
            objtype=mujoco.mjtObj.mjOBJ_ACTUATOR,
            objname=p(jname),
        ).name)

    return RobotHandles(
        torque_sensors=tuple(torque_sensors),
        desc=desc,
        prefix=prefix,
        root_body=p(root_name),
        free_joint=p("root"),
        joints=tuple(p(j) for j in desc.joint_names),
        hand_joints={h: tuple(p(j) for j in desc.hands[h].joints) for h in HAND_NAMES},
        actuators=tuple(p(j) for j in desc.joint_names),
        hand_actuators={h: tuple(p(j) for j in desc.hands[h].joints) for h in HAND_NAMES},
        wrench_sites=wrench_sites,
        wrench_sensors=wrench_sensors,
        imu_site=imu_site.name,
        imu_sensors=(quat.name, gyro.name, acc.name),
        jointpos_sensors=tuple(p(j + "_pos") for j in desc.joint_names),
        jointvel_sensors=tuple(p(j + "_vel") for j in desc.joint_names),
        hand_jointpos_sensors={
            h: tuple(p(j + "_pos") for j in desc.hands[h].joints) for h in HAND_NAMES
        },
    )


def add_floor(spec: mujoco.MjSpec, friction: float = 1.0) -> None:
    """A plane at z = 0 (contype/conaffinity 1) and a light; for robot-only models and tests."""
    spec.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0, 0, 0.05],
        friction=[friction, 0.005, 0.0001],
        rgba=[0.8, 0.8, 0.8, 1],
    )
    spec.worldbody.add_light(pos=[0, 0, 3], dir=[0, 0, -1])


def build_robot_only_model(
    desc: RobotDescription, timestep: float = DEFAULT_TIMESTEP_S
) -> tuple[mujoco.MjModel, RobotHandles]:
    """A world with a floor and the robot standing at the origin (bound handles)."""
    spec = mujoco.MjSpec()
    add_floor(spec)
    handles = add_robot(spec, desc, timestep=timestep)
    model = compile_spec(spec)
    return model, handles.bind(model)


def compile_spec(spec: mujoco.MjSpec) -> mujoco.MjModel:
    """``spec.compile()`` without MuJoCo's warning about attaching with an empty prefix.

    (The warning concerns saving the model back to XML, which csgc does not do.)
    """
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=_EMPTY_PREFIX_WARNING)
        return spec.compile()


def apply_joint_targets(data: mujoco.MjData, handles: RobotHandles, q_target) -> None:
    """Write joint position targets (rad, ``joint_names`` order) to the body servos."""
    handles.require_bound()
    q_target = np.asarray(q_target, dtype=float)
    if q_target.shape != (len(handles.joints),):
        raise ValueError(
            f"q_target must have {len(handles.joints)} entries, got shape {q_target.shape}"
        )
    data.ctrl[handles.actuator_ids] = q_target


def apply_hand_targets(
    data: mujoco.MjData, handles: RobotHandles, hand: str, finger_targets
) -> None:
    """Write finger position targets (rad, ``hands[hand].joints`` order) to one hand's servos."""
    handles.require_bound()
    data.ctrl[handles.hand_actuator_ids[hand]] = np.asarray(finger_targets, dtype=float)


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, a, b)
    return out


def set_initial_posture(
    model: mujoco.MjModel, data: mujoco.MjData, handles: RobotHandles, q=None
) -> None:
    """Put the robot in joint posture ``q`` (default: robot.yaml standing posture) on the floor.

    Keeps the current base x, y and heading; tilts the base so the left sole is level and
    sets its height so the lowest sole touches z = 0. Hands are opened; servos target ``q``;
    velocities are zeroed. Calls ``mj_forward``.
    """
    handles.require_bound()
    desc = handles.desc
    q = np.asarray(desc.standing_q() if q is None else q, dtype=float)
    fa = handles.free_qpos_adr
    data.qvel[:] = 0.0
    data.qpos[handles.qpos_adr] = q
    for hand in HAND_NAMES:
        data.qpos[handles.hand_qpos_adr[hand]] = desc.hands[hand].open
        data.ctrl[handles.hand_actuator_ids[hand]] = desc.hands[hand].open
    base_quat = data.qpos[fa + 3 : fa + 7].copy()
    yaw = math.atan2(
        2 * (base_quat[0] * base_quat[3] + base_quat[1] * base_quat[2]),
        1 - 2 * (base_quat[2] ** 2 + base_quat[3] ** 2),
    )
    # foot orientation relative to the base, with the base at identity
    data.qpos[fa + 3 : fa + 7] = [1, 0, 0, 0]
    mujoco.mj_kinematics(model, data)
    foot_body = mujoco.mj_name2id(
        model, mujoco.mjtObj.mjOBJ_BODY, handles.name(desc.frames.left_foot)
    )
    foot_quat = data.xquat[foot_body].copy()
    fyaw = math.atan2(
        2 * (foot_quat[0] * foot_quat[3] + foot_quat[1] * foot_quat[2]),
        1 - 2 * (foot_quat[2] ** 2 + foot_quat[3] ** 2),
    )
    tilt = _quat_mul(np.array(_yaw_quat(-fyaw)), foot_quat)  # foot tilt relative to base
    tilt_inv = np.array([tilt[0], -tilt[1], -tilt[2], -tilt[3]])
    data.qpos[fa + 3 : fa + 7] = _quat_mul(np.array(_yaw_quat(yaw)), tilt_inv)
    mujoco.mj_kinematics(model, data)
    lowest = min(
        data.xpos[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, handles.name(f))][2]
        for f in (desc.frames.left_foot, desc.frames.right_foot)
    )
    data.qpos[fa + 2] -= lowest
    apply_joint_targets(data, handles, q)
    mujoco.mj_forward(model, data)


def feet_body_ids(model: mujoco.MjModel, handles: RobotHandles) -> dict[str, int]:
    """Body ids of the sole frames, keyed ``left_foot`` / ``right_foot`` (``FOOT_NAMES``)."""
    frames = handles.desc.frames
    return {
        k: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, handles.name(getattr(frames, k)))
        for k in FOOT_NAMES
    }
