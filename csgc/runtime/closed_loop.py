"""A minimal closed loop: MuJoCo physics substeps + the Contact-force Controller.

Each control period: read the sensors (:func:`csgc.sim.sensors.read_sensors`), run the
controller (which sees only the :class:`SensorFrame`), write the servo targets, step the
physics ``substeps`` times. The loop also records, for evaluation only (never fed to the
controller): the ZMP measured by the foot sensors expressed with the true sensor poses, the
margin of that ZMP inside the true support polygon of the feet in contact, and the true
base path.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from csgc.control.controller import ContactForceController, ControllerConfig
from csgc.control.zmp import support_margins
from csgc.sim.robot import apply_joint_targets, build_robot_only_model, set_initial_posture
from csgc.sim.sensors import read_sensors

FOOT_KEYS = ("left_foot", "right_foot")
_MIN_ZMP_FORCE_N = 20.0  # less vertical force on the feet: no ZMP (zmp_from_foot_wrenches)


@dataclass
class LoopRecord:
    """Time series of one run (truth-based evaluation; world frame of the simulator)."""

    t: list[float] = field(default_factory=list)
    zmp: list[np.ndarray] = field(default_factory=list)
    zmp_margin: list[float] = field(default_factory=list)
    base_xyz: list[np.ndarray] = field(default_factory=list)
    base_yaw: list[float] = field(default_factory=list)
    feet_mid: list[np.ndarray] = field(default_factory=list)
    # the controller's estimated trunk position (its odometry frame) and the true trunk
    # body position, per tick: compared, after their initial offset, by odometry_error
    est_trunk_xyz: list[np.ndarray] = field(default_factory=list)
    trunk_xyz: list[np.ndarray] = field(default_factory=list)
    tick_wall_s: list[float] = field(default_factory=list)
    fell: bool = False
    fall_time: float | None = None
    error: str | None = None
    wall_time_s: float = 0.0

    @property
    def zmp_margin_min(self) -> float:
        return float(np.min(self.zmp_margin)) if self.zmp_margin else float("nan")

    @property
    def sim_time_s(self) -> float:
        return self.t[-1] - self.t[0] if self.t else 0.0


class ClosedLoop:
    """Robot + controller in a MuJoCo world.

    Args:
        desc: robot description.
        model, handles: a compiled world with the robot (bound handles); default: the
            robot alone on a floor (:func:`build_robot_only_model`).
        control_dt: controller period (s), a multiple of the physics step.
        config: controller configuration.
        data: an MjData to use (e.g. prepared by a test), else a new one standing.
    """

    def __init__(self, desc, model=None, handles=None, control_dt: float = 0.002,
                 config: ControllerConfig | None = None, data=None, noise=None) -> None:
        if model is None:
            model, handles = build_robot_only_model(desc)
        self.desc, self.model, self.handles = desc, model, handles
        self.data = data if data is not None else mujoco.MjData(model)
        if data is None:
            set_initial_posture(model, self.data, handles)
        self.substeps = max(1, int(round(control_dt / model.opt.timestep)))
        if abs(self.substeps * model.opt.timestep - control_dt) > 1e-9:
            raise ValueError(f"control_dt {control_dt} is not a multiple of the physics step "
                             f"{model.opt.timestep}")
        self.noise = noise
        # a foot pressing the floor with more than this is part of the support polygon
        self.contact_threshold_n = 10.0
        self.controller = ContactForceController(desc, control_dt, config)
        self.record = LoopRecord()
        self._site_ids = {k: handles.site_ids[handles.wrench_sites[k]] for k in FOOT_KEYS}
        self._foot_body = {k: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY,
                                                handles.name(getattr(desc.frames, k)))
                           for k in FOOT_KEYS}
        # evaluation reads: the feet's sensor sites and sole bodies as index arrays, so
        # each tick does one vectorised read of mjData per quantity
        self._foot_sites = np.array([self._site_ids[k] for k in FOOT_KEYS])
        self._foot_bodies = np.array([self._foot_body[k] for k in FOOT_KEYS])
        self._trunk_body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY,
                                             handles.name(desc.frames.trunk))
        # the bodies whose true positions are recorded: the soles, then the trunk
        self._xpos_bodies = np.array([*self._foot_bodies, self._trunk_body])
        self._pending = {k: [] for k in _PENDING_KEYS}
        # the sole corners in the sole frame (x, y), counter-clockwise (foot_corners_world)
        hx, hy = desc.foot.length_m / 2.0, desc.foot.width_m / 2.0
        self._sole_corners = ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))
        self._settle()

    def _settle(self, seconds: float = 0.3) -> None:
        """Let the robot settle on the floor under its standing servo targets."""
        for _ in range(int(seconds / self.model.opt.timestep)):
            mujoco.mj_step(self.model, self.data)
        frame = read_sensors(self.model, self.data, self.handles, self.noise)
        self.controller.reset(frame, q_servo=self.data.ctrl[self.handles.actuator_ids].copy())

    def base_pose(self) -> tuple[np.ndarray, float]:
        """True base position and yaw (evaluation only)."""
        a = self.handles.free_qpos_adr
        q0, q1, q2, q3 = self.data.qpos[a + 3 : a + 7].tolist()
        yaw = math.atan2(2 * (q0 * q3 + q1 * q2), 1 - 2 * (q2 ** 2 + q3 ** 2))
        return self.data.qpos[a : a + 3].copy(), yaw

    def _fallen(self) -> bool:
        a = self.handles.free_qpos_adr
        z, _, q1, q2, _ = self.data.qpos[a + 2 : a + 7].tolist()
        up_z = 1 - 2 * (q1 ** 2 + q2 ** 2)  # z component of the base z axis
        return bool(z < 0.5 * self.desc.standing.trunk_height_m or up_z < 0.7)

    def _evaluate_zmp(self, frame) -> None:
        """Keep this tick's inputs of the truth-based ZMP evaluation: the foot wrenches the
        sensors measured (``frame``) and the true poses of the foot sensors and soles. The
        ZMP and its margin are computed for the whole run at its end (:meth:`_flush`),
        vectorised over the ticks, by :func:`_zmp_and_margin`."""
        d, p = self.data, self._pending
        w = frame.wrench
        # the frame's own arrays (a reading: nothing writes into a SensorFrame's arrays)
        p["left_foot"].append(w["left_foot"])
        p["right_foot"].append(w["right_foot"])
        # (``take`` along an axis: a faster copy than indexing with an array, same values)
        p["site_xmat"].append(d.site_xmat.take(self._foot_sites, 0))
        p["site_xpos"].append(d.site_xpos.take(self._foot_sites, 0))
        p["sole_xmat"].append(d.xmat.take(self._foot_bodies, 0))
        p["threshold"].append(self.contact_threshold_n)

    def run(self, duration_s: float,
            on_tick: Callable[["ClosedLoop", float], None] | None = None,
            stop_when_fallen: bool = True) -> LoopRecord:
        """Run for ``duration_s`` of sim time; ``on_tick(loop, t)`` runs before each tick
        (set controller inputs, apply test forces through ``data.xfrc_applied``). The
        record's evaluation (ZMP, margins, true base and feet) is computed from the ticks'
        inputs when the run ends (:meth:`_flush`): complete when ``run`` returns or raises."""
        m, d, h, ctl, rec = self.model, self.data, self.handles, self.controller, self.record
        n_ticks = int(round(duration_s / (self.substeps * m.opt.timestep)))
        h.require_bound()
        fa, xpos_bodies = h.free_qpos_adr, self._xpos_bodies
        act_ids, q_shape = h.actuator_ids, (len(h.joints),)
        # each hand's actuators as a slice where they are consecutive (a cheaper write)
        hand_act_ids = {hand: slice(int(ids[0]), int(ids[-1]) + 1)
                        if len(ids) and np.array_equal(ids, np.arange(ids[0], ids[0] + len(ids)))
                        else ids for hand, ids in h.hand_actuator_ids.items()}
        # the record's inputs, kept per tick and turned into the record at the end (_flush)
        self._pending = p = {k: [] for k in _PENDING_KEYS}
        p_t, p_qpos, p_xpos, p_est_i, p_est = p["t"], p["qpos"], p["xpos"], p["est_i"], p["est"]
        wall0 = time.perf_counter()
        try:
            for _ in range(n_ticks):
                frame = read_sensors(m, d, h, self.noise)
                if on_tick is not None:
                    on_tick(self, frame.t)
                t0 = time.perf_counter()
                try:
                    q_cmd = ctl.step(frame)
                except Exception as exc:  # recorded; the caller decides (tests re-raise)
                    rec.error = f"{type(exc).__name__}: {exc}"
                    raise
                rec.tick_wall_s.append(time.perf_counter() - t0)
                # apply_joint_targets / apply_hand_targets, with the ids looked up once
                q_cmd = np.asarray(q_cmd, dtype=float)
                if q_cmd.shape != q_shape:
                    apply_joint_targets(d, h, q_cmd)  # raises with the expected shape
                d.ctrl[act_ids] = q_cmd
                for hand, ft in ctl.finger_targets().items():
                    d.ctrl[hand_act_ids[hand]] = ft
                self._evaluate_zmp(frame)
                # the truth for the record: the free joint (base), the soles and the trunk
                p_t.append(frame.t)
                p_qpos.append(d.qpos[fa : fa + 7].copy())
                p_xpos.append(d.xpos.take(xpos_bodies, 0))
                est = getattr(ctl, "estimated", None)
                if est is not None:
                    p_est_i.append(len(p_t) - 1)
                    p_est.append(est.T_world_trunk[:3, 3].copy())
                for _ in range(self.substeps):
                    mujoco.mj_step(m, d)
                if self._fallen():
                    rec.fell = True
                    rec.fall_time = float(d.time)
                    if stop_when_fallen:
                        break
        finally:
            self._flush(rec)
        rec.wall_time_s += time.perf_counter() - wall0
        return rec

    def _flush(self, rec: LoopRecord) -> None:
        """Append the pending ticks to ``rec``: the truth-based evaluation of the run,
        computed over all its ticks at once (vectorised)."""
        p, self._pending = self._pending, {k: [] for k in _PENDING_KEYS}
        n = len(p["t"])
        if n == 0:
            return
        rec.t.extend(p["t"])
        # the base: position and yaw (from the free joint's quaternion w, x, y, z)
        qpos = np.array(p["qpos"])
        rec.base_xyz.extend(np.array(qpos[:, :3]))  # rows of a copy (3,) each
        q0, q1, q2, q3 = qpos[:, 3:7].T
        rec.base_yaw.extend(np.arctan2(2 * (q0 * q3 + q1 * q2), 1 - 2 * (q2 * q2 + q3 * q3)).tolist())
        xpos = np.array(p["xpos"])  # (n, 3, 3): left sole, right sole, trunk
        rec.feet_mid.extend(np.stack([0.5 * (xpos[:, 0, 0] + xpos[:, 1, 0]),
                                      0.5 * (xpos[:, 0, 1] + xpos[:, 1, 1])], axis=1))
        rec.est_trunk_xyz.extend(p["est"])
        rec.trunk_xyz.extend(xpos[p["est_i"], 2])  # rows of a copy
        zmp, margin = _zmp_and_margin(np.stack([np.array(p[k]) for k in FOOT_KEYS], axis=1),
                                      np.array(p["site_xmat"]),
                                      np.array(p["site_xpos"]), np.array(p["sole_xmat"]),
                                      xpos[:, :2], np.array(p["threshold"]), self._sole_corners)
        rec.zmp.extend(zmp)
        rec.zmp_margin.extend(x for x in margin if math.isfinite(x))


_PENDING_KEYS = ("t", "qpos", "xpos", "est_i", "est", *FOOT_KEYS, "site_xmat", "site_xpos",
                 "sole_xmat", "threshold")


def _zmp_and_margin(wrench, site_xmat, site_xpos, sole_xmat, sole_xpos, threshold, corners):
    """The truth-based ZMP evaluation of ``n`` ticks at once: the ZMP (n, 2) measured by
    the foot sensors (``wrench`` (n, 2, 6), sensor frames) expressed with the true sensor
    poses (``site_xmat`` (n, 2, 9), ``site_xpos`` (n, 2, 3)), NaN below
    ``_MIN_ZMP_FORCE_N`` of vertical force, and its margin (a list of n floats, NaN
    without ZMP or contact) inside the true support polygon: the hull of the ``corners``
    ((x, y) in the sole frame) of the soles (``sole_xmat`` (n, 2, 9), ``sole_xpos``
    (n, 2, 3)) pressed with more than ``threshold`` (n,) N
    (:func:`csgc.control.zmp.support_margins`).

    Raises:
        ValueError: a sole pose is not finite (the simulation diverged).
    """
    if not (np.isfinite(sole_xmat).all() and np.isfinite(sole_xpos).all()):
        bad = int(np.flatnonzero(~(np.isfinite(sole_xmat).all(axis=(1, 2))
                                   & np.isfinite(sole_xpos).all(axis=(1, 2))))[0])
        raise ValueError(f"NaN or infinite sole pose at evaluated tick {bad}: the simulation diverged")
    R = site_xmat.reshape(-1, 2, 3, 3)
    f_world = np.einsum("nsij,nsj->nsi", R, wrench[:, :, :3])
    t_world = np.einsum("nsij,nsj->nsi", R, wrench[:, :, 3:])
    px, py, pz = site_xpos[..., 0], site_xpos[..., 1], site_xpos[..., 2]
    fx, fy, fz = f_world[..., 0], f_world[..., 1], f_world[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        fz_tot = fz.sum(axis=1)
        mx = (py * fz - pz * fy + t_world[..., 0]).sum(axis=1)
        my = (pz * fx - px * fz + t_world[..., 1]).sum(axis=1)
        zmp = np.stack([-my / fz_tot, mx / fz_tot], axis=1)
    has_zmp = fz_tot >= _MIN_ZMP_FORCE_N
    zmp[~has_zmp] = np.nan
    contact = wrench[:, :, 2] > threshold[:, None]  # (n, 2)
    # the sole corners in the world (n, 2 soles, 4 corners, xy), all 8 with a mask
    local = np.asarray(corners, dtype=float)  # (4, 2)
    Rs = sole_xmat.reshape(-1, 2, 3, 3)[:, :, :2, :2]
    world = np.einsum("nsij,cj->nsci", Rs, local) + sole_xpos[:, :, None, :2]
    active = np.repeat(contact, local.shape[0], axis=1)
    margin = np.full(len(zmp), np.nan)
    rows = np.flatnonzero(has_zmp & contact.any(axis=1) & np.isfinite(zmp).all(axis=1))
    margin[rows] = support_margins(zmp[rows], world[rows].reshape(len(rows), -1, 2), active[rows])
    return zmp, margin.tolist()



def build_payload_world(desc, mass_kg: float, size_x_m: float = 0.2, size_z_m: float = 0.2):
    """Robot on a floor holding a box of ``mass_kg`` welded between its hand frames.

    The box (no collision, explicit inertia of a solid box) is centred between the hand
    frames of the standing posture and welded to both hand bodies; its COM is the origin of
    the controller's hands frame (:mod:`csgc.control.payload`). Returns (model, handles,
    data) with the robot standing, for tests and benches of carrying.
    """
    from csgc.sim.robot import add_floor, add_robot

    probe_model, probe_handles = build_robot_only_model(desc)
    probe = mujoco.MjData(probe_model)
    set_initial_posture(probe_model, probe, probe_handles)
    hand_ids = {h: mujoco.mj_name2id(probe_model, mujoco.mjtObj.mjOBJ_BODY, getattr(desc.frames, h))
                for h in ("left_hand", "right_hand")}
    pl, pr = probe.xpos[hand_ids["left_hand"]].copy(), probe.xpos[hand_ids["right_hand"]].copy()
    centre = (pl + pr) / 2.0
    width = float(np.linalg.norm(pl - pr)) - 0.04
    spec = mujoco.MjSpec()
    add_floor(spec)
    handles = add_robot(spec, desc)
    box = spec.worldbody.add_body(name="payload", pos=centre.tolist(), explicitinertial=True,
                                  mass=mass_kg, ipos=[0.0, 0.0, 0.0], iquat=[1.0, 0.0, 0.0, 0.0],
                                  inertia=[mass_kg / 12 * (width**2 + size_z_m**2),
                                           mass_kg / 12 * (size_x_m**2 + size_z_m**2),
                                           mass_kg / 12 * (size_x_m**2 + width**2)])
    box.add_freejoint(name="payload_free")
    box.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[size_x_m / 2, width / 2, size_z_m / 2],
                 contype=0, conaffinity=0, group=2, rgba=[0.8, 0.5, 0.2, 1], density=0.0)
    for h in ("left_hand", "right_hand"):
        R_hand = probe.xmat[hand_ids[h]].reshape(3, 3)
        p_hand = probe.xpos[hand_ids[h]]
        q = np.zeros(4)
        mujoco.mju_mat2Quat(q, R_hand.flatten())  # box axes are world axes
        eq = spec.add_equality(type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY,
                               name1="payload", name2=handles.name(getattr(desc.frames, h)))
        data = np.zeros(12)
        data[3:6] = p_hand - centre  # pose of the hand (body2) in the box (body1) frame
        data[6:10] = q
        data[10] = 1.0
        eq.data = data
        eq.solref = [0.005, 1.0]
    model = spec.compile()
    handles.bind(model)
    data_ = mujoco.MjData(model)
    set_initial_posture(model, data_, handles)
    fa = model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "payload_free")]
    data_.qpos[fa:fa + 3] = centre
    data_.qpos[fa + 3:fa + 7] = [1, 0, 0, 0]
    mujoco.mj_forward(model, data_)
    return model, handles, data_


def odometry_error(rec: LoopRecord) -> tuple[float, float]:
    """(final, largest) horizontal distance (m) between the controller's estimated trunk
    position and the true one, after removing their offset at the first tick (the
    controller's world is the declared start pose, not the simulator's origin). The
    frames' headings are taken as aligned (both start at yaw 0 in the benches)."""
    if not rec.est_trunk_xyz:
        return float("nan"), float("nan")
    est, true = np.asarray(rec.est_trunk_xyz)[:, :2], np.asarray(rec.trunk_xyz)[:, :2]
    err = np.linalg.norm((true - est) - (true[0] - est[0]), axis=1)
    return float(err[-1]), float(err.max())


def path_error(feet_mid: np.ndarray, start_xy: np.ndarray, goal_xy: np.ndarray) -> float:
    """Largest distance (m) of the true mid-feet path from the planned straight segment,
    including the final position's distance to the goal (evaluation, truth)."""
    a, b = np.asarray(start_xy, float), np.asarray(goal_xy, float)
    ab = b - a
    L2 = float(np.dot(ab, ab))
    pts = np.asarray(feet_mid, float)
    if L2 < 1e-12:
        dev = np.linalg.norm(pts - a, axis=1)
    else:
        u = np.clip((pts - a) @ ab / L2, 0.0, 1.0)
        dev = np.linalg.norm(pts - (a + u[:, None] * ab), axis=1)
    return float(max(dev.max(), np.linalg.norm(pts[-1] - b)))


def walk_scenario(desc, distance_m: float = 1.0, push_force_n: float = 0.0,
                  payload_kg: float = 0.0, seed: int = 0, control_dt: float = 0.002,
                  config: ControllerConfig | None = None, noise: bool = True,
                  settle_after_s: float = 1.5, payload_told: bool = True,
                  noslip_iterations: int | None = None) -> tuple[dict, ClosedLoop]:
    """Walk ``distance_m`` straight ahead, optionally resisted at each hand and carrying.

    ``push_force_n``: a constant force opposing the walk on each hand body (N), ramped in
    over 0.5 s before the walk (a fixture the hands push; the controller only sees it in its
    wrist sensors). ``payload_kg``: a box welded between the hands, given to the controller
    as a payload (``payload_told``); its weight is handed over as when someone passes a
    box to the robot: an upward support force on the box, ``payload_kg`` g at first,
    falls linearly to zero over the controller's payload blend time (``payload_ramp_s``),
    and the walk starts once the box is the robot's alone. ``seed``: seeds small sensor
    noise.
    ``noslip_iterations``: MuJoCo's no-slip solver passes for the world (None keeps the
    world's setting). MuJoCo's soft friction lets a loaded foot creep under a sustained
    tangential force (about 5 mm per step at 20 N per hand here); no-slip removes most of it.
    Returns the bench metrics (truth-based) and the loop.
    """
    from csgc.control.inputs import ControllerInputs, WalkCommand
    from csgc.control.payload import Payload
    from csgc.sim.noise import NoiseConfig, SensorNoise

    sensor_noise = None
    if noise:
        sensor_noise = SensorNoise(NoiseConfig(q_std=1e-4, dq_std=1e-3, force_std=0.5,
                                               torque_std=0.05, gyro_std=2e-3, acc_std=0.02,
                                               attitude_std=1e-3), seed)
    if payload_kg > 0:
        model, handles, data = build_payload_world(desc, payload_kg)
    else:
        model, handles = build_robot_only_model(desc)
        data = mujoco.MjData(model)
        set_initial_posture(model, data, handles)
    if noslip_iterations is not None:
        model.opt.noslip_iterations = int(noslip_iterations)
    loop = ClosedLoop(desc, model, handles, control_dt, config, data=data, noise=sensor_noise)
    ctl = loop.controller
    hand_bodies = [mujoco.mj_name2id(loop.model, mujoco.mjtObj.mjOBJ_BODY, loop.handles.name(h))
                   for h in (desc.frames.left_hand, desc.frames.right_hand)]
    state = {"started": False, "t0": None}
    handover_s = ctl.cfg.payload_ramp_s if payload_kg > 0 else 0.0
    walk_after_s = 0.6 + handover_s
    box_body = mujoco.mj_name2id(loop.model, mujoco.mjtObj.mjOBJ_BODY, "payload") if payload_kg > 0 else -1
    box_weight_n = payload_kg * float(-loop.model.opt.gravity[2])

    def on_tick(lp: ClosedLoop, t: float) -> None:
        if state["t0"] is None:
            state["t0"] = t
            lp.controller.set_inputs(ControllerInputs(
                payload=Payload(payload_kg) if (payload_kg > 0 and payload_told) else None))
        ramp = min(1.0, (t - state["t0"]) / 0.5)
        for b in hand_bodies:
            lp.data.xfrc_applied[b, 0] = -push_force_n * ramp
        if box_body >= 0:  # the hand-over: the support under the box fades out
            lp.data.xfrc_applied[box_body, 2] = box_weight_n * max(0.0, 1.0 - (t - state["t0"]) / handover_s)
        if not state["started"] and t - state["t0"] >= walk_after_s:
            state["started"] = True
            lp.controller.set_inputs(ControllerInputs(
                walk=WalkCommand(target_pose=(distance_m, 0.0, 0.0)) if distance_m > 0 else None,
                payload=lp.controller.inputs.payload))

    d = loop.data
    fb = loop._foot_body
    start_mid = 0.5 * (d.xpos[fb["left_foot"]][:2] + d.xpos[fb["right_foot"]][:2])
    # duration: the planned walk plus a settling time
    from csgc.control.footsteps import plan_to_pose
    steps = plan_to_pose(ctl.feet["left"], ctl.feet["right"], np.array([distance_m, 0.0, 0.0]),
                         ctl.cfg.limits) if distance_m > 0 else []
    tm = ctl.cfg.timing
    walk_s = (tm.start_delay_s + tm.start_shift_s + len(steps) * (tm.single_support_s + tm.double_support_s)
              - tm.double_support_s + tm.end_shift_s) if steps else 0.0
    duration = walk_after_s + walk_s + settle_after_s
    error = None
    try:
        rec = loop.run(duration, on_tick)
    except Exception as exc:  # a controller failure counts as a failed run, with its reason
        rec = loop.record
        error = f"{type(exc).__name__}: {exc}"
    mids = np.array(rec.feet_mid) if rec.feet_mid else start_mid[None]
    goal = start_mid + np.array([distance_m, 0.0])
    metrics = {
        "fell": bool(rec.fell or error is not None),
        "distance_m": float(np.linalg.norm(mids[-1] - start_mid)),
        "path_error_m": path_error(mids, start_mid, goal),
        "zmp_margin_min_m": rec.zmp_margin_min,
        "odometry_error_m": odometry_error(rec)[0],
        "sim_time_s": float(rec.sim_time_s),
        "wall_time_s": float(rec.wall_time_s),
        "rtf": float(rec.sim_time_s / rec.wall_time_s) if rec.wall_time_s > 0 else float("nan"),
    }
    if error is not None:
        metrics["error"] = error
    return metrics, loop
