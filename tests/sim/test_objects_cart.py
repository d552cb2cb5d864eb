"""Cart: its resistance force and moment are exact (planar joints with Coulomb friction)."""

import numpy as np
import pytest
from pydantic import TypeAdapter

from csgc.sim.world import build_world
from csgc.spec.models import TaskObject

RESISTANCE_N, RESISTANCE_NM, MASS = 7.5, 0.8, 12.0


def _cart(yaw_deg=0.0, **sim):
    obj = TypeAdapter(TaskObject).validate_python(
        {"kind": "cart", "pose": {"xyz": [1.0, 0.5, 0.0], "yaw_deg": yaw_deg},
         "sim": {"mass_kg": MASS, "resistance_force_n": RESISTANCE_N,
                 "resistance_moment_nm": RESISTANCE_NM, **sim}}, strict=False)
    return build_world({"cart": obj}, None)


def _run(world, seconds, force=(0, 0, 0), torque=(0, 0, 0)):
    bid = world.model.body("cart").id
    for _ in range(int(seconds / world.physics_dt)):
        world.data.xfrc_applied[bid, :3] = force
        world.data.xfrc_applied[bid, 3:] = torque
        world.step()


def _planar(world):
    x, y, _, yaw = world.truth()["cart"]["pose_xyz_yaw"]
    return np.array([x, y]), yaw


@pytest.mark.parametrize("yaw_deg", [0.0, 90.0])
def test_force_below_resistance_does_not_move_the_cart_above_does(yaw_deg):
    forward = np.array([np.cos(np.radians(yaw_deg)), np.sin(np.radians(yaw_deg)), 0.0])
    world = _cart(yaw_deg)
    start, _ = _planar(world)
    _run(world, 1.0, force=0.97 * RESISTANCE_N * forward)
    assert np.linalg.norm(_planar(world)[0] - start) < 5e-4
    world = _cart(yaw_deg)
    _run(world, 1.0, force=1.2 * RESISTANCE_N * forward)
    moved = _planar(world)[0] - start
    expected = 0.5 * (0.2 * RESISTANCE_N / MASS) * 1.0**2  # s = a t^2 / 2
    assert np.dot(moved, forward[:2]) == pytest.approx(expected, rel=0.03)


def _steady_effort(world, axis, target_speed, seconds=3.0, rotational=False):
    """PI velocity servo on the cart; the mean effort over the last second is what the
    cart needs to keep moving steadily."""
    dof = world.model.joint("cart/yaw" if rotational else "cart/forward").dofadr[0]
    integral, efforts = 0.0, []
    steps = int(seconds / world.physics_dt)
    for k in range(steps):
        err = target_speed - world.data.qvel[dof]
        integral += err * world.physics_dt
        effort = 60.0 * err + 400.0 * integral
        if rotational:
            _run(world, world.physics_dt, torque=effort * np.asarray(axis))
        else:
            _run(world, world.physics_dt, force=effort * np.asarray(axis))
        if k > steps - int(1.0 / world.physics_dt):
            efforts.append(effort)
    assert world.data.qvel[dof] == pytest.approx(target_speed, rel=0.02)
    return float(np.mean(efforts))


def test_steady_push_force_equals_resistance_force():
    world = _cart()
    force = _steady_effort(world, (1.0, 0.0, 0.0), 0.1)
    assert force == pytest.approx(RESISTANCE_N, rel=0.02)


def test_steady_turning_moment_equals_resistance_moment():
    world = _cart()
    moment = _steady_effort(world, (0.0, 0.0, 1.0), 0.3, rotational=True)
    assert moment == pytest.approx(RESISTANCE_NM, rel=0.02)
    # the cart turns about its own centre: the deck centre stays put
    assert np.linalg.norm(_planar(world)[0] - [1.0, 0.5]) < 1e-3


def test_moment_below_resistance_does_not_turn_the_cart():
    world = _cart()
    _run(world, 1.0, torque=(0, 0, 0.95 * RESISTANCE_NM))
    assert abs(_planar(world)[1]) < 0.05
    _run(world, 1.0, torque=(0, 0, 1.5 * RESISTANCE_NM))
    assert _planar(world)[1] > 5.0


def test_cart_never_touches_the_floor_and_resistance_follows_the_task_file():
    world = _cart(resistance_force_n=11.5)
    _run(world, 0.5, force=(20.0, 0.0, 0.0))
    floor = world.model.geom("floor").id
    cart = world.model.body("cart").id
    for c in world.data.contact[: world.data.ncon]:
        bodies = {world.model.geom_bodyid[c.geom1], world.model.geom_bodyid[c.geom2]}
        assert not (floor in (c.geom1, c.geom2) and cart in bodies)
    assert world.truth()["cart"]["resistance_force_n"] == 11.5
    assert world.model.body_mass[cart] == MASS


def test_the_deck_carries_a_basket_along():
    cart = {"kind": "cart", "pose": {"xyz": [1.0, 0.0, 0.0]}}
    basket = {"kind": "basket", "pose": {"xyz": [1.0, 0.0, 0.75]}, "sim": {"mass_kg": 7.7}}
    adapter = TypeAdapter(TaskObject)
    world = build_world({"cart": adapter.validate_python(cart, strict=False),
                         "basket": adapter.validate_python(basket, strict=False)}, None)
    world.step(n_substeps=250)
    assert world.truth()["basket"]["pose_xyz_yaw"][2] == pytest.approx(0.75, abs=1e-3)
    _run(world, 1.0, force=(RESISTANCE_N + 0.2 * (MASS + 7.7), 0.0, 0.0))  # ~0.2 m/s^2
    _run(world, 0.5)  # coast to a stop on the resistance
    cart_x = world.truth()["cart"]["pose_xyz_yaw"][0]
    basket_x = world.truth()["basket"]["pose_xyz_yaw"][0]
    assert cart_x - 1.0 > 0.05
    assert basket_x - 1.0 == pytest.approx(cart_x - 1.0, abs=5e-3)  # rode on the deck


def test_turned_cart_meets_the_same_resistance_along_its_new_heading():
    world = _cart()
    _run(world, 0.9, torque=(0, 0, 2.0 * RESISTANCE_NM))  # turn it by about 40 deg
    _run(world, 1.5)  # and let it stop
    _, yaw = _planar(world)
    assert 30.0 < yaw < 60.0
    heading = np.array([np.cos(np.radians(yaw)), np.sin(np.radians(yaw)), 0.0])
    force = _steady_effort(world, heading, 0.1)
    assert force == pytest.approx(RESISTANCE_N, rel=0.02)  # a fixed box law would need ~1.4x
    world2 = _cart()
    _run(world2, 0.9, torque=(0, 0, 2.0 * RESISTANCE_NM))
    _run(world2, 1.5)
    before, _ = _planar(world2)
    _run(world2, 1.0, force=0.97 * RESISTANCE_N * heading)
    assert np.linalg.norm(_planar(world2)[0] - before) < 5e-4


def _loaded_cart(scales: bool):
    cart = {"kind": "cart", "pose": {"xyz": [1.0, 0.0, 0.0]},
            "sim": {"mass_kg": MASS, "resistance_force_n": RESISTANCE_N,
                    "resistance_moment_nm": RESISTANCE_NM,
                    "resistance_scales_with_load": scales}}
    basket = {"kind": "basket", "pose": {"xyz": [1.0, 0.0, 0.75]}, "sim": {"mass_kg": 7.7}}
    adapter = TypeAdapter(TaskObject)
    return build_world({"cart": adapter.validate_python(cart, strict=False),
                        "basket": adapter.validate_python(basket, strict=False)}, None)


def test_a_load_on_the_deck_raises_the_resistance_in_proportion_to_the_weight():
    world = _loaded_cart(scales=True)
    _run(world, 1.5)  # the basket settles, the load filter converges
    scale = (MASS + 7.7) / MASS
    truth = world.truth()["cart"]
    assert truth["resistance_force_n"] == pytest.approx(RESISTANCE_N * scale, rel=0.01)
    assert truth["resistance_moment_nm"] == pytest.approx(RESISTANCE_NM * scale, rel=0.01)
    # and the simulator applies it: the steady push force is the loaded resistance
    force = _steady_effort(world, (1.0, 0.0, 0.0), 0.1)
    assert force == pytest.approx(RESISTANCE_N * scale, rel=0.03)


def test_without_load_scaling_the_basket_changes_nothing_but_the_inertia():
    world = _loaded_cart(scales=False)
    _run(world, 1.5)
    assert world.truth()["cart"]["resistance_force_n"] == pytest.approx(RESISTANCE_N)
