"""Basket: the built body's mass and COM are the task file's truth; lifted, it weighs m g."""

import numpy as np
import pytest
from pydantic import TypeAdapter

from csgc.sim.objects.probe_hand import ProbeHandSpec, probe_pose_for_site
from csgc.sim.world import build_world
from csgc.spec.models import TaskObject

G = 9.81


def _basket(mass=7.7, com=(0.03, -0.02, 0.1), yaw_deg=30.0, hands=()):
    obj = TypeAdapter(TaskObject).validate_python(
        {"kind": "basket", "pose": {"xyz": [0.5, 0.2, 0.0], "yaw_deg": yaw_deg},
         "sim": {"mass_kg": mass, "com_m": list(com)}}, strict=False)
    return build_world({"basket": obj}, None, probe_hands=hands)


def test_compiled_mass_and_com_equal_the_truth():
    world = _basket(mass=6.1, com=(0.03, -0.02, 0.12))
    bid = world.model.body("basket").id
    assert world.model.body_mass[bid] == pytest.approx(6.1, abs=1e-12)
    assert world.model.body_ipos[bid] == pytest.approx([0.03, -0.02, 0.12], abs=1e-12)
    # the whole subtree (geoms carry no mass of their own)
    assert world.model.body_subtreemass[bid] == pytest.approx(6.1, abs=1e-12)
    yaw = np.radians(30.0)
    rot = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    com_world = world.truth()["basket"]["com_world_m"]
    assert com_world[:2] == pytest.approx(np.array([0.5, 0.2]) + rot @ [0.03, -0.02], abs=1e-6)
    assert world.truth()["basket"]["com_m"] == pytest.approx([0.03, -0.02, 0.12])


def test_resting_basket_weighs_m_g_on_the_floor():
    world = _basket(mass=7.7)
    for _ in range(300):
        world.step()
    import mujoco

    total = np.zeros(3)
    force = np.zeros(6)
    for i, c in enumerate(world.data.contact[: world.data.ncon]):
        mujoco.mj_contactForce(world.model, world.data, i, force)
        total += np.asarray(c.frame).reshape(3, 3).T @ force[:3]
    assert abs(total[2]) == pytest.approx(7.7 * G, rel=1e-3)


def test_lifted_by_two_hands_it_weighs_m_g():
    hands = [ProbeHandSpec("probe_left", (0.0, 1.0, 1.0)), ProbeHandSpec("probe_right", (0.0, -1.0, 1.0))]
    world = _basket(mass=7.7, hands=hands, yaw_deg=0.0)
    pairs = (("probe_left", "left"), ("probe_right", "right"))
    for hand, side in pairs:
        world.set_probe_pose(hand, *probe_pose_for_site(world.model, world.data,
                                                        f"basket/handle_{side}"))
    world.step(hand_targets={"probe_left": 1.0, "probe_right": 1.0}, n_substeps=500)
    assert all(world.grasp.held_object(h) == "basket" for h, _ in pairs)
    for _ in range(400):  # lift 0.1 m in 0.8 s
        for hand, _ in pairs:
            xyz, quat = world.probe_pose(hand)
            world.set_probe_pose(hand, xyz + [0, 0, 0.1 / 400], quat)
        world.step()
    world.step(n_substeps=300)
    assert world.truth()["basket"]["pose_xyz_yaw"][2] == pytest.approx(0.1, abs=3e-3)
    total = world.probe_wrench("probe_left")[:3] + world.probe_wrench("probe_right")[:3]
    # palm frames are level here, so their z is world z: the basket pulls down with m g
    assert total[2] == pytest.approx(-7.7 * G, rel=0.01)
    assert np.linalg.norm(total[:2]) < 0.5


def test_the_robot_side_touch_geometry_matches_the_built_notch_and_fingers():
    """The basket's grasp searches along the bar for the notch's end (strategies): its
    constants are the built notch (half its width) and the hrp2box lower jaw's fingers."""
    import importlib.util
    import sys
    from pathlib import Path

    from csgc.sim.objects.basket import BasketParams
    from csgc.strategies.kinds.basket import BasketBehaviour

    params = BasketParams(xyz=(0.0, 0.0, 0.0), yaw_deg=0.0, mass_kg=1.0, com_m=(0.0, 0.0, 0.1))
    assert BasketBehaviour.NOTCH_HALF_WIDTH_M == pytest.approx(params.handle_length_m / 2)
    tool = Path(__file__).resolve().parents[2] / "tools" / "build_hrp2box_urdf.py"
    spec = importlib.util.spec_from_file_location("build_hrp2box_urdf", tool)
    urdf = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = urdf  # (its dataclasses look their module up)
    try:
        spec.loader.exec_module(urdf)
    finally:
        sys.modules.pop(spec.name, None)
    assert BasketBehaviour.FINGER_HALF_SPAN_M == pytest.approx(urdf.FINGER_PAIR_Y + urdf.FINGER_RADIUS)
    # the search covers the touch whichever side of the centre the odometry put the hands
    assert BasketBehaviour.bar_search_m > 2 * BasketBehaviour.bar_touch_m
