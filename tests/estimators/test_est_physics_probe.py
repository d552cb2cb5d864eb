"""Estimators against MuJoCo truth: a basket lifted and tilted by two probe hands.

The estimators get only what the hands would measure: F/T wrenches (the sim's convention:
environment on hand, sensor frame, hand weight compensated) converted with
``hand_wrench_on_object_world``, and the F/T sites' poses (the hands' kinematics). The
truth (mass, COM, lift-off time) is read from the simulator only to check the estimates.
Probe hands hang from mocap mounts, whose grasp welds add damping forces while moving,
so the mass/COM estimator's quasi-static gate matters here.
"""

import math

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from pydantic import TypeAdapter  # noqa: E402

from csgc.estimators import MassComEstimator, OEReactionEstimator, hand_wrench_on_object_world  # noqa: E402
from csgc.sim.objects.probe_hand import ProbeHandSpec, probe_pose_for_site  # noqa: E402
from csgc.sim.world import build_world  # noqa: E402
from csgc.spec.models import TaskObject  # noqa: E402

pytestmark = pytest.mark.physics
HANDS = ("probe_left", "probe_right")


def lift_and_tilt(mass, com, yaw_deg, tilt_deg=12.0):
    obj = TypeAdapter(TaskObject).validate_python(
        {"kind": "basket", "pose": {"xyz": [0.5, 0.2, 0.0], "yaw_deg": yaw_deg},
         "sim": {"mass_kg": mass, "com_m": list(com)}}, strict=False)
    probes = [ProbeHandSpec("probe_left", (0.0, 1.0, 1.0)), ProbeHandSpec("probe_right", (0.0, -1.0, 1.0))]
    world = build_world({"basket": obj}, None, probe_hands=probes)
    m, d = world.model, world.data
    for hand, side in zip(HANDS, ("left", "right")):
        world.set_probe_pose(hand, *probe_pose_for_site(m, d, f"basket/handle_{side}"))
    world.step(hand_targets={h: 1.0 for h in HANDS}, n_substeps=500)
    sites = [m.site(f"{h}/ft").id for h in HANDS]
    oe, mc = OEReactionEstimator(), MassComEstimator(gravity_m_s2=-m.opt.gravity[2])
    dt, t, t_lift = 5 * m.opt.timestep, 0.0, None
    z0 = world.truth()["basket"]["pose_xyz_yaw"][2]

    def tick():
        nonlocal t, t_lift
        world.step(n_substeps=5)
        t += dt
        p = np.array([d.site_xpos[s] for s in sites])
        R = np.array([d.site_xmat[s].reshape(3, 3) for s in sites])
        w = np.array([world.probe_wrench(h) for h in HANDS])
        f, n = hand_wrench_on_object_world(w[:, :3], w[:, 3:], R)
        oe.update(t, p, f)
        if oe.rising:
            mc.update(t, p, R, f, n)
        if t_lift is None and world.truth()["basket"]["pose_xyz_yaw"][2] > z0 + 1e-3:
            t_lift = t

    n_lift = int(0.08 / 0.02 / dt)  # 8 cm at 2 cm/s, then 1 s still
    for k in range(n_lift + int(1.0 / dt)):
        if k < n_lift:
            for h in HANDS:
                xyz, q = world.probe_pose(h)
                world.set_probe_pose(h, xyz + [0, 0, 0.02 * dt], q)
        tick()
    # tilt about the handle-to-handle axis (through the handles), hold, back, hold
    hl, hr = (d.site_xpos[m.site(f"basket/handle_{s}").id].copy() for s in ("left", "right"))
    c, axis = (hl + hr) / 2, (hl - hr) / np.linalg.norm(hl - hr)
    start = {h: world.probe_pose(h) for h in HANDS}
    n_ramp, n_hold = int(2.0 / dt), int(1.0 / dt)
    profile = ([0.5 - 0.5 * math.cos(math.pi * k / n_ramp) for k in range(n_ramp)] + [1.0] * n_hold
               + [0.5 + 0.5 * math.cos(math.pi * k / n_ramp) for k in range(n_ramp)] + [0.0] * n_hold)
    for s in profile:
        qt, Rt = np.zeros(4), np.zeros(9)
        mujoco.mju_axisAngle2Quat(qt, axis, math.radians(tilt_deg) * s)
        mujoco.mju_quat2Mat(Rt, qt)
        for h in HANDS:
            xyz0, q0 = start[h]
            qn = np.zeros(4)
            mujoco.mju_mulQuat(qn, qt, q0)
            world.set_probe_pose(h, c + Rt.reshape(3, 3) @ (xyz0 - c), qn)
        tick()
    com_true_hold = mc.express_in_hold_frame(world.truth()["basket"]["com_world_m"])
    return mc.estimate(), oe.estimate(), t_lift, com_true_hold


@pytest.mark.parametrize("mass, com, yaw", [(7.7, (0.03, -0.02, 0.10), 20.0), (11.0, (-0.05, 0.03, 0.14), -40.0)])
def test_mass_com_and_rising_follow_the_simulated_truth(mass, com, yaw):
    e, o, t_lift, com_true = lift_and_tilt(mass, com, yaw)
    assert abs(e["mass_kg"] - mass) / mass < 0.01
    assert e["com_observable"] == [True, True, True]
    assert np.max(np.abs(np.array(e["com_m"]) - com_true)) < 0.01
    assert o["rising"] and t_lift is not None
    assert t_lift <= o["rising_time_s"] <= t_lift + 0.6
