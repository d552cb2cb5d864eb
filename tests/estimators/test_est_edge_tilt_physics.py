"""The edge-tilt estimator against MuJoCo truth: a box tumbled onto its side by two
probe hands on its bar.

The estimator gets only what hands would measure: the probe F/T wrenches converted with
``hand_wrench_on_object_world`` and the F/T sites' poses (the hands' kinematics); the
pivot edge comes from the box's model and its pose in the task file. The truth (mass,
COM height, when the face left the floor, when the box lay on its side) is read from the
simulator only to check the estimates. The probe mounts are mocap bodies, so this tests
the estimator, not the robot (which cannot hold the bar through a tumble:
bench/tumble_reach.py)."""

import math

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from pydantic import TypeAdapter  # noqa: E402

from csgc.estimators import EdgeTiltEstimator, hand_wrench_on_object_world  # noqa: E402
from csgc.sim.objects.probe_hand import ProbeHandSpec, probe_pose_for_site  # noqa: E402
from csgc.sim.world import build_world  # noqa: E402
from csgc.spec.models import TaskObject  # noqa: E402
from csgc.strategies.kinds import ObjectBelief, behaviour_for  # noqa: E402

pytestmark = pytest.mark.physics
HANDS = ("probe_left", "probe_right")
FIRST_DEG, FIRST_S = 4.0, 3.0
STEP_DEG, STEP_S, HOLD_S = 6.0, 1.0, 0.4
"""The probes tip the box slowly through its rise (the first ``FIRST_DEG`` in
``FIRST_S``), then in steps (deg, each taking s, then held s): the mocap-driven grasp
welds add damping while the mounts move (about 80 N m per rad/s about the edge,
measured), so the estimator's quasi-static gate takes the held moments."""
END_DEG = 91.0


def tumble_with_probes(mass, com_z, yaw_deg, **est_kw):
    obj = TypeAdapter(TaskObject).validate_python(
        {"kind": "box", "pose": {"xyz": [0.6, -0.1, 0.0], "yaw_deg": yaw_deg},
         "sim": {"mass_kg": mass, "com_m": [0.0, 0.0, com_z], "friction": 0.8}},
        strict=False)
    probes = [ProbeHandSpec("probe_left", (0.0, 1.0, 1.0), max_force_n=60.0),
              ProbeHandSpec("probe_right", (0.0, -1.0, 1.0), max_force_n=60.0)]
    world = build_world({"box": obj}, None, probe_hands=probes)
    m, d = world.model, world.data
    for hand, side in zip(HANDS, ("left", "right")):
        world.set_probe_pose(hand, *probe_pose_for_site(m, d, f"box/grip_{side}"))
    world.step(hand_targets={h: 1.0 for h in HANDS}, n_substeps=500)
    # the pivot edge, from the robot-visible model and the believed pose
    model = obj.known_model()
    kind = behaviour_for("box")
    T = ObjectBelief.from_model(model).T_world_object()
    p_e, u_e = kind.pivot_edge(model)
    e, u = (T @ np.append(p_e, 1.0))[:3], T[:3, :3] @ u_e
    est = EdgeTiltEstimator(edge_point_world=e, edge_axis_world=u,
                            com_offset_prior_m=model["size_m"][0] / 2,
                            gravity_m_s2=-m.opt.gravity[2], **est_kw)
    sites = [m.site(f"{h}/ft").id for h in HANDS]
    start = {h: world.probe_pose(h) for h in HANDS}
    dt, t = 5 * m.opt.timestep, 0.0
    t_rise = t_land = None
    end = math.radians(END_DEG)  # into the floor: the new face carries the box
    e_path = e
    n_hold = int(HOLD_S / dt)
    bounds = [0.0, FIRST_DEG] + list(np.arange(FIRST_DEG + STEP_DEG, END_DEG, STEP_DEG)) + [END_DEG]
    profile = []
    for i, (a0, a1) in enumerate(zip(bounds[:-1], bounds[1:])):
        a0, a1 = math.radians(a0), math.radians(a1)
        n_step = int((FIRST_S if i == 0 else STEP_S) / dt)
        profile += [a0 + (a1 - a0) * (10 * s**3 - 15 * s**4 + 6 * s**5)
                    for s in ((k + 1) / n_step for k in range(n_step))] + [a1] * n_hold
    profile += [end] * int(1.0 / dt)
    for angle in profile:
        qt, Rt = np.zeros(4), np.zeros(9)
        mujoco.mju_axisAngle2Quat(qt, u, angle)
        mujoco.mju_quat2Mat(Rt, qt)
        for h in HANDS:
            xyz0, q0 = start[h]
            qn = np.zeros(4)
            mujoco.mju_mulQuat(qn, qt, q0)
            world.set_probe_pose(h, e_path + Rt.reshape(3, 3) @ (xyz0 - e_path), qn)
        world.step(n_substeps=5)
        t += dt
        p = np.array([d.site_xpos[s_] for s_ in sites])
        R = np.array([d.site_xmat[s_].reshape(3, 3) for s_ in sites])
        w = np.array([world.probe_wrench(h) for h in HANDS])
        f, n = hand_wrench_on_object_world(w[:, :3], w[:, 3:], R)
        est.update(t, p, R, f, n)
        tilt = world.truth()["box"]["tilt_deg"]
        if t_rise is None and tilt > 0.1:
            t_rise = t
        if t_land is None and tilt > 89.5:
            t_land = t
    return est.estimate(), t_rise, t_land, world.truth()["box"]


@pytest.mark.parametrize("seed", [0, 1])
def test_rise_landing_mass_and_com_height_follow_the_simulated_truth(seed):
    rng = np.random.default_rng(seed)  # hidden values drawn from issue 12's ranges
    mass, com_z, yaw = rng.uniform(15.0, 30.0), rng.uniform(0.2, 0.4), rng.uniform(-90, 90)
    r, t_rise, t_land, truth = tumble_with_probes(mass, com_z, yaw)
    assert truth["tilt_deg"] == pytest.approx(90.0, abs=1.0)  # on its side
    assert r["risen"] and t_rise is not None
    assert t_rise - 0.1 <= r["rise_time_s"] <= t_rise + 0.6
    assert r["mass_kg"] == pytest.approx(truth["mass_kg"], rel=0.03)
    assert r["com_height_m"] == pytest.approx(truth["com_height_m"], rel=0.03)
    assert r["tipping_angle_deg"] == pytest.approx(math.degrees(math.atan2(0.2, com_z)), abs=1.0)
    assert r["landed"] and t_land - 0.2 <= r["landing_time_s"] <= t_land + 0.6
