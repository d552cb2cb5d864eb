"""The strategies' grasp frames (from the task file's geometry) match the simulated handles."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from csgc.sim.world import build_world
from csgc.spec import load_task_file
from csgc.strategies.geometry import T_world_object
from csgc.strategies.kinds import behaviour_for
from csgc.strategies.kinds.door import hinge_angle_from_knob


def T_object_grasp(known, handle, hinge_rad=0.0):
    return behaviour_for(known["kind"]).T_object_grasp(known, handle, hinge_rad)

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def paper():
    loaded = load_task_file(ROOT / "tasks" / "paper-experiment.yaml")
    world = build_world(loaded.model.objects, None)
    return loaded.model, world


def _site_T(world, name):
    m, d = world.model, world.data
    sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, name)
    assert sid >= 0, name
    T = np.eye(4)
    T[:3, :3] = d.site_xmat[sid].reshape(3, 3)
    T[:3, 3] = d.site_xpos[sid]
    return T


@pytest.mark.parametrize("obj,handle,site", [
    ("cart", "left", "cart/grip_left"), ("cart", "right", "cart/grip_right"),
    ("basket", "left", "basket/handle_left"), ("basket", "right", "basket/handle_right"),
    ("shelf", "left", "shelf/grip_left"), ("shelf", "right", "shelf/grip_right"),
    ("door", "front", "door/knob_front"),
])
def test_grasp_frames_match_the_simulated_handles(paper, obj, handle, site):
    model, world = paper
    known = model.objects[obj].known_model()
    pose = known["pose"]
    T = T_world_object(pose["xyz"][0], pose["xyz"][1], math.radians(pose["yaw_deg"]))
    T_expected = _site_T(world, site)
    T_got = T @ T_object_grasp(known, handle)
    T_got[2, 3] += pose["xyz"][2]
    np.testing.assert_allclose(T_got[:3, 3], T_expected[:3, 3], atol=1e-6)
    np.testing.assert_allclose(T_got[:3, :3], T_expected[:3, :3], atol=1e-6)


def test_door_knob_follows_the_hinge(paper):
    model, world = paper
    known = model.objects["door"].known_model()
    jid = next(j for j in range(world.model.njnt)
               if world.model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
               and world.model.joint(j).name.startswith("door"))
    for angle in (0.3, 0.9):
        world.data.qpos[world.model.jnt_qposadr[jid]] = angle
        mujoco.mj_forward(world.model, world.data)
        pose = known["pose"]
        T_wo = T_world_object(pose["xyz"][0], pose["xyz"][1], math.radians(pose["yaw_deg"]))
        T_got = T_wo @ T_object_grasp(known, "front", angle)
        T_exp = _site_T(world, "door/knob_front")
        np.testing.assert_allclose(T_got[:3, 3], T_exp[:3, 3], atol=1e-6)
        np.testing.assert_allclose(T_got[:3, :3], T_exp[:3, :3], atol=1e-6)
        p_obj = np.linalg.inv(T_wo) @ np.append(T_exp[:3, 3], 1.0)
        assert hinge_angle_from_knob(known, p_obj[:3]) == pytest.approx(angle, abs=1e-9)
    world.data.qpos[world.model.jnt_qposadr[jid]] = 0.0
    mujoco.mj_forward(world.model, world.data)


def test_hands_take_their_own_side():
    cart, door = behaviour_for("cart"), behaviour_for("door")
    assert [cart.handle_of({}, h) for h in ("left_hand", "right_hand")] == ["left", "right"]
    assert door.handle_of({}, "right_hand") == "front"
