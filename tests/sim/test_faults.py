"""Fault injection hooks: early grasp, grasp slip, obstacle, mass change, sensor noise and dropout."""

import mujoco
import numpy as np
import pytest
from pydantic import TypeAdapter

from csgc.sim import faults
from csgc.sim.objects.probe_hand import CLOSED_Q_M, ProbeHandSpec, probe_pose_for_site
from csgc.sim.sensors import SensorFrame
from csgc.sim.world import build_world
from csgc.spec.models import Fault, TaskObject

HAND = "probe"


def _world(mass=7.7):
    basket = TypeAdapter(TaskObject).validate_python(
        {"kind": "basket", "pose": {"xyz": [0.5, 0.0, 0.0]}, "sim": {"mass_kg": mass}},
        strict=False)
    return build_world({"basket": basket}, None,
                       probe_hands=[ProbeHandSpec(HAND, (0.0, 1.0, 1.0))])


def _floor_load(world):
    total, force = 0.0, np.zeros(6)
    for i, c in enumerate(world.data.contact[: world.data.ncon]):
        mujoco.mj_contactForce(world.model, world.data, i, force)
        total += (np.asarray(c.frame).reshape(3, 3).T @ force[:3])[2]
    return abs(total)


def test_early_grasp_closes_now_and_holds_until_the_controller_releases():
    world = _world()
    xyz, quat = probe_pose_for_site(world.model, world.data, "basket/handle_left", back_off_m=0.1)
    world.set_probe_pose(HAND, xyz, quat)
    log = faults.early_grasp(world, HAND)
    assert log["fault"] == "early-grasp" and log["hand"] == HAND
    world.step(hand_targets={HAND: 0.0}, n_substeps=400)  # the controller still reaches
    assert world.finger_positions(HAND) == pytest.approx([CLOSED_Q_M] * 2, abs=1e-3)
    # the closed hand arrives at the handle: it cannot enclose it, nothing is held
    goal, _ = probe_pose_for_site(world.model, world.data, "basket/handle_left", back_off_m=0.04)
    world.set_probe_pose(HAND, goal, quat)
    world.step(hand_targets={HAND: 1.0}, n_substeps=200)  # the controller's grasp command
    assert world.grasp.held_object(HAND) is None
    # release (open after close) ends the fault: the fingers open
    world.step(hand_targets={HAND: 0.0}, n_substeps=400)
    assert max(world.finger_positions(HAND)) < 0.005
    # re-grasp now works
    world.set_probe_pose(HAND, *probe_pose_for_site(world.model, world.data, "basket/handle_left"))
    world.step(hand_targets={HAND: 1.0}, n_substeps=500)
    assert world.grasp.held_object(HAND) == "basket"


def test_grasp_slip_opens_a_holding_hand_until_the_controller_releases_it():
    world = _world()
    world.set_probe_pose(HAND, *probe_pose_for_site(world.model, world.data, "basket/handle_left"))
    world.step(hand_targets={HAND: 1.0}, n_substeps=500)
    assert world.grasp.held_object(HAND) == "basket"
    log = faults.grasp_slip(world, HAND)
    assert log["fault"] == "grasp-slip" and log["was_holding"] == "basket"
    # the controller still commands the hand closed: the fingers open anyway, the weld goes
    world.step(hand_targets={HAND: 1.0}, n_substeps=400)
    assert max(world.finger_positions(HAND)) < 0.005
    assert world.grasp.held_object(HAND) is None
    # the controller's release (open) ends the fault; its next grasp closes again
    world.step(hand_targets={HAND: 0.0}, n_substeps=50)
    world.step(hand_targets={HAND: 1.0}, n_substeps=500)
    assert world.grasp.held_object(HAND) == "basket"


def test_obstacle_appears_where_asked_and_can_be_removed():
    world = _world()
    m, d = world.model, world.data
    geomid = np.array([-1], dtype=np.int32)
    start, ray = np.array([1.5, -2.0, 0.2]), np.array([0.0, 1.0, 0.0])
    assert mujoco.mj_ray(m, d, start, ray, None, 1, -1, geomid) == -1
    log = faults.add_obstacle(world, (1.5, 0.0, 0.0), 0.0, (0.4, 0.6, 0.5))
    assert log["slot"] == world.obstacles[0]
    dist = mujoco.mj_ray(m, d, start, ray, None, 1, -1, geomid)
    assert dist == pytest.approx(2.0 - 0.3, abs=1e-6)  # the box's near face
    assert m.geom(geomid[0]).name == world.obstacles[0]
    # it is solid: a basket pushed into it stops
    faults.remove_obstacle(world, log["slot"])
    mujoco.mj_forward(m, d)
    assert mujoco.mj_ray(m, d, start, ray, None, 1, -1, geomid) == -1
    faults.add_obstacle(world, (1.0, 0.0, 0.0))
    faults.add_obstacle(world, (2.0, 0.0, 0.0))
    with pytest.raises(RuntimeError, match="slots"):
        faults.add_obstacle(world, (3.0, 0.0, 0.0))


def test_obstacle_blocks_a_pushed_object():
    world = _world()
    faults.add_obstacle(world, (0.95, 0.0, 0.0), 0.0, (0.2, 1.0, 0.5))  # 15 cm ahead
    bid = world.model.body("basket").id
    for _ in range(1500):
        world.data.xfrc_applied[bid, 0] = 80.0
        world.step()
    x = world.truth()["basket"]["pose_xyz_yaw"][0]
    assert 0.6 < x < 0.66  # stopped at the obstacle's face (0.85) minus half its depth


def test_mass_change_changes_the_physics_and_the_truth():
    world = _world(mass=7.7)
    world.step(n_substeps=300)
    assert _floor_load(world) == pytest.approx(7.7 * 9.81, rel=2e-3)
    inertia = world.model.body_inertia[world.model.body("basket").id].copy()
    log = faults.change_mass(world, "basket", delta_kg=2.3)
    assert log["mass_before_kg"] == 7.7 and log["mass_after_kg"] == pytest.approx(10.0)
    world.step(n_substeps=300)
    assert _floor_load(world) == pytest.approx(10.0 * 9.81, rel=2e-3)
    assert world.truth()["basket"]["mass_kg"] == pytest.approx(10.0)
    bid = world.model.body("basket").id
    assert world.model.body_inertia[bid] == pytest.approx(inertia * 10.0 / 7.7)
    assert world.model.body_subtreemass[0] == pytest.approx(world.model.body_mass.sum())


def _frame(t, value=1.0):
    return SensorFrame(t=t, q=np.full(3, value), dq=np.zeros(3),
                       hand_q={"left_hand": np.zeros(2), "right_hand": np.zeros(2)},
                       wrench={k: np.full(6, value) for k in
                               ("left_hand", "right_hand", "left_foot", "right_foot")},
                       imu_quat_wxyz=np.array([1.0, 0, 0, 0]), imu_gyro=np.zeros(3),
                       imu_acc=np.array([0, 0, 9.81]))


def test_sensor_noise_and_dropout_windows():
    sf = faults.SensorFaults(seed=3)
    sf.noise_windows.append(("wrench:left_hand", 1.0, 2.0, 0.5))
    sf.dropout_windows.append(("q", 1.0, 1.5))
    quiet = sf.apply(_frame(0.5, value=1.0))
    assert np.all(quiet.wrench["left_hand"] == 1.0)
    samples = np.array([sf.apply(_frame(1.0 + k * 1e-3, value=2.0)).wrench["left_hand"]
                        for k in range(400)])
    assert samples.std() == pytest.approx(0.5, rel=0.1)
    assert samples.mean() == pytest.approx(2.0, abs=0.05)
    # q holds the value delivered before the dropout (1.0) inside its window...
    assert np.all(sf.apply(_frame(1.2, value=3.0)).q == 1.0)
    # ...and is fresh again after it; other channels are untouched
    after = sf.apply(_frame(2.5, value=4.0))
    assert np.all(after.q == 4.0) and np.all(after.wrench["left_hand"] == 4.0)
    assert np.all(after.wrench["right_hand"] == 4.0)
    # deterministic for a seed
    a, b = faults.SensorFaults(seed=9), faults.SensorFaults(seed=9)
    for s in (a, b):
        s.noise_windows.append(("q", 0.0, None, 0.1))
    assert np.array_equal(a.apply(_frame(0.1)).q, b.apply(_frame(0.1)).q)


def test_task_file_faults_dispatch_and_log():
    world = _world()
    fault = TypeAdapter(Fault).validate_python(
        {"task": "t", "phase": "sep1-manip", "kind": "mass-change", "delta_kg": -1.7},
        strict=False)
    log = faults.apply_fault(world, fault, task_object="basket")
    assert log["mass_after_kg"] == pytest.approx(6.0)
    fault = TypeAdapter(Fault).validate_python(
        {"task": "t", "phase": "sep1-manip", "kind": "obstacle",
         "pose": {"xyz": [2.0, 1.0, 0.0]}, "size_m": [0.2, 0.2, 0.2]}, strict=False)
    log = faults.apply_fault(world, fault)
    assert log["fault"] == "obstacle" and log["size_m"] == [0.2, 0.2, 0.2]
    fault = TypeAdapter(Fault).validate_python(
        {"task": "t", "phase": "sep1->dbl-f", "kind": "early-grasp"}, strict=False)
    with pytest.raises(ValueError, match="hand"):
        faults.apply_fault(world, fault)
    assert faults.apply_fault(world, fault, hand=HAND)["hand"] == HAND
    fault = TypeAdapter(Fault).validate_python(
        {"task": "t", "phase": "dbl-f-manip", "kind": "grasp-slip", "hand": "left"}, strict=False)
    with pytest.raises(ValueError, match="hand"):
        faults.apply_fault(world, fault)
    assert faults.apply_fault(world, fault, hand=HAND)["fault"] == "grasp-slip"
    fault = TypeAdapter(Fault).validate_python(
        {"task": "t", "phase": "x", "kind": "sensor-dropout", "sensor": "nose"}, strict=False)
    with pytest.raises(ValueError, match="known: imu, joint_velocities, joints"):
        faults.apply_fault(world, fault)
