"""Box: builds with its bar, stands, tips about its +x bottom edge past its tipping point,
and the robot's grasp frames and tumble geometry meet what the simulator built."""

import math

import mujoco
import numpy as np
import pytest
from pydantic import TypeAdapter

from csgc.sim.truth import truth_keys
from csgc.sim.world import build_world
from csgc.spec.models import TaskObject
from csgc.strategies.kinds import ObjectBelief, behaviour_for

DEPTH, HEIGHT, MASS = 0.4, 0.6, 20.0
HANDS = ("left_hand", "right_hand")


def _spec(com_z=0.3, yaw_deg=0.0, **sim):
    return TypeAdapter(TaskObject).validate_python(
        {"kind": "box", "pose": {"xyz": [1.0, 0.2, 0.0], "yaw_deg": yaw_deg},
         "size_m": [DEPTH, 0.4, HEIGHT], "bar_height_m": 0.55,
         "sim": {"mass_kg": MASS, "com_m": [0.0, 0.0, com_z], "friction": 0.6, **sim}},
        strict=False)


def _box(**kw):
    return build_world({"box": _spec(**kw)}, None)


def _tilt_about_edge(world, angle_rad):
    """Place the box turned by ``angle_rad`` about its +x bottom edge (at rest)."""
    m, d = world.model, world.data
    j = m.joint("box/free")
    q = d.qpos[j.qposadr[0]:j.qposadr[0] + 7]
    pos, quat = q[:3].copy(), q[3:].copy()
    R0 = np.zeros(9)
    mujoco.mju_quat2Mat(R0, quat)
    R0 = R0.reshape(3, 3)
    edge = pos + R0 @ [DEPTH / 2, 0.0, 0.0]
    axis = R0 @ [0.0, 1.0, 0.0]
    dq = np.zeros(4)
    mujoco.mju_axisAngle2Quat(dq, axis, angle_rad)
    Rd = np.zeros(9)
    mujoco.mju_quat2Mat(Rd, dq)
    q[:3] = edge + Rd.reshape(3, 3) @ (pos - edge) + [0, 0, 1e-4]
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, dq, quat)
    q[3:] = out
    d.qpos[j.qposadr[0]:j.qposadr[0] + 7] = q
    d.qvel[:] = 0.0
    mujoco.mj_forward(m, d)


def _settle(world, seconds):
    world.step(n_substeps=int(seconds / world.physics_dt))
    return world.truth()["box"]


def test_truth_is_the_task_files_and_the_documented_keys():
    world = _box(com_z=0.25)
    t = world.truth()["box"]
    assert set(t) == truth_keys("box")
    assert t["mass_kg"] == pytest.approx(MASS)
    assert t["com_m"] == pytest.approx([0.0, 0.0, 0.25])
    assert t["com_height_m"] == pytest.approx(0.25)
    assert t["friction"] == pytest.approx(0.6)
    assert t["pose_xyz_yaw"][:2] == pytest.approx([1.0, 0.2])


def test_stands_alone_and_balances_about_its_edge_at_the_tipping_point():
    world = _box()
    t = _settle(world, 1.0)
    assert t["tilt_deg"] < 0.05 and t["pose_xyz_yaw"][:2] == pytest.approx([1.0, 0.2], abs=1e-3)
    for com_z in (0.22, 0.38):
        tip = math.atan((DEPTH / 2) / com_z)  # the COM above the +x bottom edge
        world = _box(com_z=com_z)
        _tilt_about_edge(world, tip - math.radians(4.0))
        assert _settle(world, 1.5)["tilt_deg"] < 1.0  # falls back onto its bottom
        world = _box(com_z=com_z)
        _tilt_about_edge(world, tip + math.radians(4.0))
        t = _settle(world, 2.0)
        assert t["tilt_deg"] == pytest.approx(90.0, abs=1.0)  # over, onto its +x side
        # it turned about the edge (no slide): its frame origin is now beside the edge
        assert t["pose_xyz_yaw"][0] == pytest.approx(1.0 + DEPTH / 2, abs=0.03)


def test_grasp_frames_meet_the_bar_sites_and_follow_a_tumble():
    obj = _spec(yaw_deg=25.0)
    world = build_world({"box": obj}, None)
    model = obj.known_model()
    kind = behaviour_for("box")
    belief = ObjectBelief.from_model(model)
    grasps = kind.grasp_frames(model, belief, HANDS)
    for hand, side in (("left_hand", "left"), ("right_hand", "right")):
        sid = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_SITE,
                                world.objects["box"].handles[side].site)
        assert np.allclose(grasps[hand][:3, 3], world.data.site_xpos[sid], atol=1e-9)
        assert np.allclose(grasps[hand][:3, :3], world.data.site_xmat[sid].reshape(3, 3),
                           atol=1e-9)
    # turned 90 deg about the edge, the box lies on its +x face: the bar is on top,
    # DEPTH + standoff above the floor, the hands' approach pointing down
    T = kind.tumbled(belief.T_world_object(), model, math.pi / 2)
    over = {h: T @ kind.T_object_grasp(model, h.split("_")[0]) for h in HANDS}
    for h in HANDS:
        assert over[h][2, 3] == pytest.approx(DEPTH + 0.05)
        assert over[h][:3, 0] == pytest.approx([0.0, 0.0, -1.0], abs=1e-9)
    # the frame origin (footprint centre) turns about the edge's midpoint, up to DEPTH / 2
    yaw = math.radians(25.0)
    edge = [1.0 + DEPTH / 2 * math.cos(yaw), 0.2 + DEPTH / 2 * math.sin(yaw), DEPTH / 2]
    assert T[:3, 3] == pytest.approx(edge, abs=1e-9)
