"""A box tumbled onto its side by two probe hands on its bar, feeding the edge-tilt
estimator (fixture of ``tests/estimators/test_est_edge_tilt_physics.py`` and
``bench/edge_tilt_probe.py``).

The estimator gets only what hands would measure: the probe F/T wrenches converted with
``hand_wrench_on_object_world`` and the F/T sites' poses (the hands' kinematics); the
pivot edge comes from the box's robot-visible model and its pose in the task file. The
truth (when the box's tilt passed 0.1 deg and 89.5 deg, and its ``truth()`` at the end)
is returned beside the estimate, for the caller to compare. The probe mounts are mocap
bodies, so this exercises the estimator, not the robot (which cannot hold the bar
through a tumble: ``bench/tumble_reach.py``).
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

FIRST_DEG, FIRST_S = 4.0, 3.0
STEP_DEG, STEP_S, HOLD_S = 6.0, 1.0, 0.4
"""The probes tip the box slowly through its rise (the first ``FIRST_DEG`` in
``FIRST_S``), then in steps (deg, each taking s, then held s): the mocap-driven grasp
welds add damping while the mounts move (about 80 N m per rad/s about the edge,
measured), so the estimator's quasi-static gate takes the held moments."""
END_DEG = 91.0
"""The mounts end a degree past lying: the new face carries the box."""
HANDS = ("probe_left", "probe_right")


def tumble_with_probes(mass_kg: float, com_z_m: float, yaw_deg: float,
                       **estimator_kw: Any) -> tuple[dict, float | None, float | None, dict]:
    """Tumble a 0.4 x 0.4 x 0.6 m box of ``mass_kg`` with its COM ``com_z_m`` up (centred
    horizontally), turned ``yaw_deg``, about its +x bottom edge onto its side.

    Returns (the estimate at the end, the true rise time s, the true landing time s, the
    box's truth at the end)."""
    from pydantic import TypeAdapter

    from csgc.estimators import EdgeTiltEstimator, hand_wrench_on_object_world
    from csgc.sim.objects.probe_hand import ProbeHandSpec, probe_pose_for_site
    from csgc.sim.world import build_world
    from csgc.spec.models import TaskObject
    from csgc.strategies.kinds import ObjectBelief, behaviour_for

    obj = TypeAdapter(TaskObject).validate_python(
        {"kind": "box", "pose": {"xyz": [0.6, -0.1, 0.0], "yaw_deg": yaw_deg},
         "sim": {"mass_kg": mass_kg, "com_m": [0.0, 0.0, com_z_m], "friction": 0.8}},
        strict=False)
    probes = [ProbeHandSpec("probe_left", (0.0, 1.0, 1.0), max_force_n=60.0),
              ProbeHandSpec("probe_right", (0.0, -1.0, 1.0), max_force_n=60.0)]
    world = build_world({"box": obj}, None, probe_hands=probes)
    m, d = world.model, world.data
    for hand, side in zip(HANDS, ("left", "right")):
        world.set_probe_pose(hand, *probe_pose_for_site(m, d, f"box/grip_{side}"))
    world.step(hand_targets={h: 1.0 for h in HANDS}, n_substeps=500)
    model = obj.known_model()
    kind = behaviour_for("box")
    T = ObjectBelief.from_model(model).T_world_object()
    p_e, u_e = kind.pivot_edge(model)
    e, u = (T @ np.append(p_e, 1.0))[:3], T[:3, :3] @ u_e
    est = EdgeTiltEstimator(edge_point_world=e, edge_axis_world=u,
                            com_offset_prior_m=model["size_m"][0] / 2,
                            gravity_m_s2=-m.opt.gravity[2], **estimator_kw)
    sites = [m.site(f"{h}/ft").id for h in HANDS]
    start = {h: world.probe_pose(h) for h in HANDS}
    dt, t = 5 * m.opt.timestep, 0.0
    t_rise = t_land = None
    n_hold = int(HOLD_S / dt)
    bounds = [0.0, FIRST_DEG] + list(np.arange(FIRST_DEG + STEP_DEG, END_DEG, STEP_DEG)) + [END_DEG]
    profile: list[float] = []
    for i, (a0, a1) in enumerate(zip(bounds[:-1], bounds[1:])):
        a0, a1 = math.radians(a0), math.radians(a1)
        n_step = int((FIRST_S if i == 0 else STEP_S) / dt)
        profile += [a0 + (a1 - a0) * (10 * s**3 - 15 * s**4 + 6 * s**5)
                    for s in ((k + 1) / n_step for k in range(n_step))] + [a1] * n_hold
    profile += [math.radians(END_DEG)] * int(1.0 / dt)
    qt, Rt, qn = np.zeros(4), np.zeros(9), np.zeros(4)
    for angle in profile:
        mujoco.mju_axisAngle2Quat(qt, u, angle)
        mujoco.mju_quat2Mat(Rt, qt)
        for h in HANDS:
            xyz0, q0 = start[h]
            mujoco.mju_mulQuat(qn, qt, q0)
            world.set_probe_pose(h, e + Rt.reshape(3, 3) @ (xyz0 - e), qn.copy())
        world.step(n_substeps=5)
        t += dt
        p = np.array([d.site_xpos[s] for s in sites])
        R = np.array([d.site_xmat[s].reshape(3, 3) for s in sites])
        w = np.array([world.probe_wrench(h) for h in HANDS])
        f, n = hand_wrench_on_object_world(w[:, :3], w[:, 3:], R)
        est.update(t, p, R, f, n)
        tilt = world.truth()["box"]["tilt_deg"]
        if t_rise is None and tilt > 0.1:
            t_rise = t
        if t_land is None and tilt > 89.5:
            t_land = t
    return est.estimate(), t_rise, t_land, world.truth()["box"]
