"""Shelf: the truth of the push's resistance is the static environment's contact wrench."""

import mujoco
import numpy as np
from pydantic import TypeAdapter

from csgc.sim.world import build_world
from csgc.spec.models import TaskObject

G, MASS, MU, DEPTH = 9.81, 15.0, 0.6, 0.4


def _shelf():
    obj = TypeAdapter(TaskObject).validate_python(
        {"kind": "shelf", "pose": {"xyz": [1.0, 0.0, 0.0]}, "size_m": [DEPTH, 0.8, 1.6],
         "sim": {"mass_kg": MASS, "friction": MU, "com_m": [0.0, 0.0, 0.8]}}, strict=False)
    return build_world({"shelf": obj}, None)


def _push(world, force, height, seconds, lateral=0.0):
    """A constant world force on the front face at ``height`` and ``lateral`` (m, object y)."""
    m, d = world.model, world.data
    bid = m.body("shelf").id
    for _ in range(int(seconds / world.physics_dt)):
        point = d.xpos[bid] + d.xmat[bid].reshape(3, 3) @ [-DEPTH / 2, lateral, height]
        d.qfrc_applied[:] = 0.0
        mujoco.mj_applyFT(m, d, np.asarray(force, float), np.zeros(3), point, bid, d.qfrc_applied)
        world.step()


def test_standing_shelf_is_carried_by_the_floor():
    world = _shelf()
    _push(world, (0, 0, 0), 1.0, 0.5)
    t = world.truth()["shelf"]
    np.testing.assert_allclose(t["env_force_world_n"], [0.0, 0.0, MASS * G], atol=0.05)
    assert abs(t["env_moment_z_nm"]) < 1e-3
    assert np.linalg.norm(t["grip_velocity_world_mps"]) < 1e-3


def test_pushed_shelf_floor_balances_the_push_force_and_its_moment():
    """A push below sliding and tipping (static): the floor's horizontal force is minus
    the push, and its moment about the vertical through the footprint centre is minus
    the push's moment (a push 0.3 m off the centre line)."""
    world = _shelf()
    push = np.array([30.0, 0.0, 0.0])  # mu m g = 88 N; tips at F h = m g d/2 -> 147 N at 0.2 m
    _push(world, push, 0.2, 1.0, lateral=0.3)
    t = world.truth()["shelf"]
    np.testing.assert_allclose(t["env_force_world_n"][:2], -push[:2], atol=0.3)
    # push moment about z through the origin: r x F with r_y = 0.3 -> -0.3 * 30 = -9 N m
    assert abs(t["env_moment_z_nm"] - 9.0) < 0.2


def test_sliding_shelf_resists_with_coulomb_friction_on_average():
    """Pushed low and above mu m g the shelf slides (and chatters on the floor: the
    contacts come and go), so the truth is an average: over the slide the floor's mean
    horizontal force against the motion is mu times its mean normal force, which carries
    the weight."""
    world = _shelf()
    _push(world, (120.0, 0.0, 0.0), 0.05, 0.2)
    forces, speeds = [], []
    for _ in range(250):
        _push(world, (120.0, 0.0, 0.0), 0.05, world.physics_dt)
        t = world.truth()["shelf"]
        forces.append(t["env_force_world_n"])
        speeds.append(t["grip_velocity_world_mps"][0])
    f = np.mean(forces, axis=0)
    assert min(speeds) > 0.05
    assert abs(-f[0] / f[2] - MU) < 0.02
    assert abs(f[2] - MASS * G) < 0.1 * MASS * G
