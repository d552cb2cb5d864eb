"""Physical grasping: fingers stop on the handle; the firm grasp needs real contact."""

import numpy as np
import pytest
from pydantic import TypeAdapter

from csgc.sim.grasp import weld_name
from csgc.sim.objects.probe_hand import (
    CLOSED_Q_M,
    OPEN_GAP_M,
    ProbeHandSpec,
    probe_pose_for_site,
)
from csgc.sim.world import build_world
from csgc.spec.models import TaskObject

HAND = "probe"


def _world():
    obj = TypeAdapter(TaskObject).validate_python(
        {"kind": "basket", "pose": {"xyz": [0.5, 0.0, 0.0]}, "sim": {"mass_kg": 3.0}},
        strict=False)
    return build_world({"basket": obj}, None, probe_hands=[ProbeHandSpec(HAND, (0.0, 1.0, 1.0))])


def _weld_active(world):
    return bool(world.data.eq_active[world.model.equality(weld_name(HAND, "basket")).id])


def _lift(world, dz, steps=250):
    for _ in range(steps):
        xyz, quat = world.probe_pose(HAND)
        world.set_probe_pose(HAND, xyz + [0, 0, dz / steps], quat)
        world.step()


def _basket_z(world):
    return world.truth()["basket"]["pose_xyz_yaw"][2]


def test_fingers_stop_at_the_handle_and_the_weld_needs_that_contact():
    world = _world()
    world.set_probe_pose(HAND, *probe_pose_for_site(world.model, world.data, "basket/handle_left"))
    world.step(n_substeps=100)
    assert not _weld_active(world)  # open hand around the handle: no grasp
    events = []
    for _ in range(500):
        events += world.step(hand_targets={HAND: 1.0})
        if _weld_active(world):
            # switched on only with both fingers pressing on the handle
            n, enclosing = world.grasp.finger_contacts(world.data)[(HAND, "basket")]
            assert n == 2 and enclosing
    world.step(hand_targets={HAND: 1.0}, n_substeps=100)
    stop = OPEN_GAP_M / 2 - 0.032 / 2  # pad travel until it touches a 32 mm bar
    assert world.finger_positions(HAND) == pytest.approx([stop, stop], abs=1.5e-3)
    assert max(world.finger_positions(HAND)) < CLOSED_Q_M - 0.01
    assert [e.kind for e in events] == ["weld-on"]
    assert world.grasp.held_object(HAND) == "basket"
    _lift(world, 0.05)
    world.step(n_substeps=200)
    assert _basket_z(world) == pytest.approx(0.05, abs=3e-3)
    # opening releases: the weld goes off; the hand backs away and the basket drops
    events = world.step(hand_targets={HAND: 0.0}, n_substeps=200)
    assert [(e.kind, e.reason) for e in events] == [("weld-off", "hand opened")]
    assert world.grasp.held_object(HAND) is None
    xyz, quat = world.probe_pose(HAND)
    for _ in range(200):
        xyz = xyz + [0.0, 0.1 / 200, 0.0]  # back along -approach (+y for the left handle)
        world.set_probe_pose(HAND, xyz, quat)
        world.step(hand_targets={HAND: 0.0})
    world.step(n_substeps=300)
    assert abs(_basket_z(world)) < 2e-3


def test_a_grasp_that_misses_closes_on_air_and_holds_nothing():
    world = _world()
    xyz, quat = probe_pose_for_site(world.model, world.data, "basket/handle_left", back_off_m=0.12)
    world.set_probe_pose(HAND, xyz, quat)  # 12 cm short of the handle
    events = world.step(hand_targets={HAND: 1.0}, n_substeps=500)
    assert world.finger_positions(HAND) == pytest.approx([CLOSED_Q_M] * 2, abs=1e-3)
    assert events == [] and not _weld_active(world)
    _lift(world, 0.05)
    assert abs(_basket_z(world)) < 1e-3  # the basket did not follow the hand


def test_closed_fingers_pushed_onto_a_handle_do_not_grasp_it():
    world = _world()
    xyz, quat = probe_pose_for_site(world.model, world.data, "basket/handle_left", back_off_m=0.12)
    world.set_probe_pose(HAND, xyz, quat)
    world.step(hand_targets={HAND: 1.0}, n_substeps=400)  # fist closed on air
    # push the closed pads' front faces onto the bar from outside (along the approach)
    goal, _ = probe_pose_for_site(world.model, world.data, "basket/handle_left", back_off_m=0.04)
    path = np.asarray(goal) - xyz
    for k in range(300):
        world.set_probe_pose(HAND, np.asarray(xyz) + path * min(1.0, (k + 1) / 250), quat)
        world.step(hand_targets={HAND: 1.0})
    touching = world.grasp.finger_contacts(world.data).get((HAND, "basket"), (0, False))
    assert touching[0] >= 1 and not touching[1]  # in contact, but not enclosing
    assert not _weld_active(world)


def test_the_held_hands_contact_check_agrees_with_the_full_test():
    """While every closed hand holds its object the supervisor asks only which fingers
    press which handles (``_pressing``): the same pairs as ``finger_contacts`` finds, at
    every step of a grasp, a lift and a release."""
    world = _world()
    world.set_probe_pose(HAND, *probe_pose_for_site(world.model, world.data, "basket/handle_left"))
    world.step(n_substeps=100)
    seen = set()
    for k in range(900):
        closure = 1.0 if k < 700 else 0.0
        world.step(hand_targets={HAND: closure})
        if 300 <= k < 550:
            xyz, quat = world.probe_pose(HAND)
            world.set_probe_pose(HAND, xyz + [0, 0, 0.05 / 250], quat)
        full = {key for key, (n, _) in world.grasp.finger_contacts(world.data).items() if n > 0}
        assert world.grasp._pressing(world.data) == full
        seen |= full
    assert seen == {(HAND, "basket")}
    assert [e.kind for e in world.grasp.events] == ["weld-on", "weld-off"]
