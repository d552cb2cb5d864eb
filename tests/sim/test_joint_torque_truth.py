"""Arm joint torque sensing and the overload decision against the simulator's truth.

The robot hangs from a weld at its trunk (feet off the floor), the right arm held
forward by its servos, and an external force pushes its hand back (a cart's resistance
met by one arm), rising from 0 to a peak drawn in 80-100 N and then falling. The measured torques
(``SensorFrame.tau`` through the ``--noise`` model) are checked against the joints' true
actuator forces, and these against the statics of the arm (the servo holds gravity and
the hand's load: ``tau = bias - J^T f``). The overload estimator fed with the measured
torques must decide as one fed with the truth does.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from csgc.estimators import JointOverloadEstimator
from csgc.robots import load_robot
from csgc.sim.noise import NoiseConfig, SensorNoise
from csgc.sim.robot import add_floor, add_robot, compile_spec, set_initial_posture
from csgc.sim.sensors import read_sensors

pytestmark = pytest.mark.physics

SETTLE_S = 2.5
"""The hung robot swings on its weld at first: the load comes after this (s)."""
PUSH_POSE = {"right_shoulder_pitch": -0.4, "right_elbow": -0.4}
"""The right arm forward and down: the hand 0.3 m ahead of the trunk at its height."""


def _hung_robot(desc):
    spec = mujoco.MjSpec()
    add_floor(spec)
    h = add_robot(spec, desc, base_xyz=(0.0, 0.0, 1.3))
    spec.add_equality(type=mujoco.mjtEq.mjEQ_WELD, name1=h.root_body,
                      objtype=mujoco.mjtObj.mjOBJ_BODY)
    model = compile_spec(spec)
    return model, h.bind(model)


@pytest.mark.parametrize("seed, load_n, overloads", [
    (0, (80.0, 100.0), True),  # one arm cannot hold it
    (1, (30.0, 45.0), False),  # it can
])
def test_measured_torque_is_the_actuator_force_and_overload_decides_as_truth(
        seed, load_n, overloads):
    desc = load_robot("hrp2box")
    model, h = _hung_robot(desc)
    data = mujoco.MjData(model)
    q = desc.standing_q()
    for j, v in PUSH_POSE.items():
        q[desc.joint_names.index(j)] = v
    set_initial_posture(model, data, h, q)
    data.qpos[h.free_qpos_adr + 2] = 1.3  # the weld holds it up there
    mujoco.mj_forward(model, data)
    joints = desc.torque_joints
    act = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, j) for j in joints])
    dofs = np.array([model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j)]
                     for j in joints])
    hand = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "right_hand_link")
    cfg = desc.joint_overload
    make = lambda: JointOverloadEstimator(  # noqa: E731
        joints, desc.effort_nm, cfg.fraction, cfg.hold_s, watch=desc.joints_matching(cfg.joints))
    measured, truth = make(), make()
    noise_cfg = NoiseConfig.datasheet()
    noise = SensorNoise(noise_cfg, seed)
    rng = np.random.default_rng(seed)
    peak_n = rng.uniform(*load_n)  # the load's peak, N
    jac = np.zeros((3, model.nv))
    errors, statics = [], []
    S, T, dt = SETTLE_S, SETTLE_S + 7.0, model.opt.timestep
    for k in range(int(T / dt)):
        t = k * dt
        u = t - S  # the load: 0 while the body settles, ramped up over 3 s, held, ramped down
        ramp = min(1.0, u / 3.0) if u < 4.0 else max(0.0, 1.0 - (u - 4.0) / 2.0)
        f = 0.0 if u < 0 else peak_n * ramp
        data.xfrc_applied[hand, :3] = [-f, 0.0, 0.0]  # the environment pushes the hand back
        mujoco.mj_step(model, data)
        frame = noise.apply(read_sensors(model, data, h))
        true_tau = data.actuator_force[act]
        errors.append(frame.tau - true_tau)
        measured.update(t, frame.tau)
        truth.update(t, true_tau)
        if k % 50 == 0 and S < t < S + 4.0:  # quasi-static: the servo holds bias - J^T f
            mujoco.mj_jacBodyCom(model, data, jac, None, hand)  # xfrc acts at the COM
            expect = data.qfrc_bias[dofs] - data.qfrc_passive[dofs] - data.qfrc_constraint[dofs] \
                - jac[:, dofs].T @ data.xfrc_applied[hand, :3]
            statics.append(true_tau - expect)
    errors = np.array(errors)
    # the same signal apart from noise: a constant bias per joint and white noise
    assert np.all(np.abs(errors.mean(axis=0)) < 4 * noise_cfg.joint_torque_bias_std)
    assert np.allclose(errors.std(axis=0), noise_cfg.joint_torque_std, rtol=0.1)
    # the truth is the arm's statics: J^T f reaches 35-45 N m at the shoulder; what is left
    # is the inertia of the body swinging on its weld (0.5 N m)
    assert np.max(np.abs(statics)) < 1.0
    em, et = measured.estimate(), truth.estimate()
    assert em["peak_torque_ratio"] == pytest.approx(et["peak_torque_ratio"], abs=0.03)
    assert et["overloaded"] is overloads and em["overloaded"] is overloads, (em, et, peak_n)
    if overloads:
        assert em["overload_joint"] == et["overload_joint"]
        assert em["overload_time_s"] == pytest.approx(et["overload_time_s"], abs=0.1)
