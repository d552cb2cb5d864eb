"""Shelf: stands alone, tips when pushed high, slides (or stays) when pushed low."""

import mujoco
import numpy as np
import pytest
from pydantic import TypeAdapter

from csgc.sim.world import build_world
from csgc.spec.models import TaskObject

G, MASS, MU, DEPTH, COM_Z = 9.81, 15.0, 0.6, 0.4, 0.8


def _shelf(**sim):
    obj = TypeAdapter(TaskObject).validate_python(
        {"kind": "shelf", "pose": {"xyz": [1.0, 0.0, 0.0]}, "size_m": [DEPTH, 0.8, 1.6],
         "sim": {"mass_kg": MASS, "friction": MU, "com_m": [0.0, 0.0, COM_Z], **sim}},
        strict=False)
    return build_world({"shelf": obj}, None)


def _push(world, force_x, height, seconds):
    """Horizontal push along +x on the shelf's front face centre line at ``height`` (m)."""
    m, d = world.model, world.data
    bid = m.body("shelf").id
    for _ in range(int(seconds / world.physics_dt)):
        rot = d.xmat[bid].reshape(3, 3)
        point = d.xpos[bid] + rot @ [-DEPTH / 2, 0.0, height]
        d.qfrc_applied[:] = 0.0
        mujoco.mj_applyFT(m, d, np.array([force_x, 0.0, 0.0]), np.zeros(3), point, bid,
                          d.qfrc_applied)
        world.step()
    d.qfrc_applied[:] = 0.0


def _state(world):
    t = world.truth()["shelf"]
    return np.array(t["pose_xyz_yaw"][:2]), t["tilt_deg"]


def test_stands_stably_alone_for_5_s():
    world = _shelf()
    xy0, _ = _state(world)
    world.step(n_substeps=int(5.0 / world.physics_dt))
    xy, tilt = _state(world)
    assert tilt < 0.05 and np.linalg.norm(xy - xy0) < 1e-3


def test_push_high_tips_it_over_before_it_slides():
    world = _shelf()
    height = 1.5
    tipping = MASS * G * (DEPTH / 2) / height  # 19.6 N, far below sliding (88 N)
    _push(world, 1.5 * tipping, height, 0.4)
    _, tilt_early = _state(world)
    _push(world, 1.5 * tipping, height, 0.4)
    xy, tilt = _state(world)
    assert 1.0 < tilt_early < tilt  # the tilt grows
    assert tilt > 5.0
    assert abs(xy[0] - 1.0) < 0.2  # it rotates about its back edge rather than sliding


def test_push_low_slides_above_friction_and_stays_below():
    sliding = MU * MASS * G  # 88 N; tipping at 0.1 m would need 294 N
    world = _shelf()
    _push(world, 0.8 * sliding, 0.1, 0.5)
    xy, tilt = _state(world)
    assert abs(xy[0] - 1.0) < 1e-3 and tilt < 0.5
    world = _shelf()
    _push(world, 1.3 * sliding, 0.1, 0.5)
    xy, tilt = _state(world)
    expected = 0.5 * (0.3 * sliding / MASS) * 0.5**2
    assert xy[0] - 1.0 == pytest.approx(expected, rel=0.15)
    assert tilt < 2.0


def test_friction_comes_from_the_task_file():
    world = _shelf(friction=0.3)
    assert world.truth()["shelf"]["friction"] == 0.3
    world_push = _shelf(friction=0.3)
    _push(world_push, 0.8 * MU * MASS * G, 0.1, 0.3)  # would hold at 0.6, slides at 0.3
    assert _state(world_push)[0][0] - 1.0 > 0.01


def test_it_pivots_on_a_bottom_corner():
    """Tipped onto one bottom edge and twisted about z, it turns on that edge (pivoting)."""
    world = _shelf()
    m, d = world.model, world.data
    bid = m.body("shelf").id
    # lift the -y side a little by a force at the top side edge, and twist about z
    for _ in range(int(1.0 / world.physics_dt)):
        rot = d.xmat[bid].reshape(3, 3)
        d.qfrc_applied[:] = 0.0
        top_left = d.xpos[bid] + rot @ [0.0, 0.4, 1.6]
        mujoco.mj_applyFT(m, d, rot @ np.array([0.0, 40.0, 0.0]), rot @ [0, 0, 25.0], top_left,
                          bid, d.qfrc_applied)
        world.step()
    d.qfrc_applied[:] = 0.0
    t = world.truth()["shelf"]
    assert t["tilt_deg"] > 2.0  # standing on its +y bottom edge
    assert abs(t["pose_xyz_yaw"][3]) > 5.0  # and it turned about the vertical
