"""Door: hinge friction and damping are the task file's truth; the doorway is open."""

import mujoco
import numpy as np
import pytest
from pydantic import TypeAdapter

from csgc.sim.objects.room import Room
from csgc.sim.world import build_world
from csgc.spec.models import TaskObject

DAMPING, FRICTION = 2.0, 1.0


def _door(room=None, **fields):
    sim = {"hinge_damping": DAMPING, "hinge_friction_nm": FRICTION, **fields.pop("sim", {})}
    obj = TypeAdapter(TaskObject).validate_python(
        {"kind": "door", "pose": {"xyz": [3.0, 0.5, 0.0]}, "sim": sim, **fields}, strict=False)
    return build_world({"door": obj}, None, room=room)


def _hinge_dof(world):
    return world.model.joint("door/hinge").dofadr[0]


def _torque(world, tau, seconds):
    dof = _hinge_dof(world)
    for _ in range(int(seconds / world.physics_dt)):
        world.data.qfrc_applied[dof] = tau
        world.step()
    world.data.qfrc_applied[dof] = 0.0


def test_hinge_turns_only_under_a_torque_above_its_friction():
    world = _door()
    _torque(world, 0.8 * FRICTION, 1.0)
    assert world.truth()["door"]["hinge_deg"] < 0.05
    _torque(world, 3.0 * FRICTION, 1.0)
    assert world.truth()["door"]["hinge_deg"] > 5.0


def test_truth_keeps_the_hinge_resistance_while_the_leaf_turns():
    """Under a constant torque the leaf settles at the rate where damping and friction
    take it all: the mean resistance over the turning steps approaches that torque."""
    world = _door()
    truth = world.truth()["door"]
    assert truth["hinge_resistance_nm"] is None  # it has not turned yet
    tau = 1.5 * FRICTION
    _torque(world, tau, 3.0)  # I / b = 1.4 s: about 88 % of the terminal rate at the end
    dof = _hinge_dof(world)
    rate = float(world.data.qvel[dof])
    truth = world.truth()["door"]
    assert rate > 0.5 * (tau - FRICTION) / DAMPING
    assert FRICTION < truth["hinge_resistance_nm"] < FRICTION + DAMPING * rate + 1e-9
    # the slab leaf (the default 0.8 m wide, 10 kg) about its edge: m w^2 / 3
    assert truth["leaf_inertia_kgm2"] == pytest.approx(10.0 * 0.8**2 / 3, rel=0.05)


def test_damping_measured_from_a_free_swing_matches_the_truth():
    """Swing the door freely and fit I dw/dt = -b w - f sign(w) to the motion."""
    world = _door(sim={"hinge_damping": 3.0})
    dof = _hinge_dof(world)
    world.data.qpos[world.model.joint("door/hinge").qposadr[0]] = np.radians(20)
    world.data.qvel[dof] = 1.5
    mujoco.mj_forward(world.model, world.data)
    full_m = np.zeros((world.model.nv, world.model.nv))
    mujoco.mj_fullM(world.model, world.data, full_m)
    inertia = full_m[dof, dof]
    omega = []
    for _ in range(int(1.0 / world.physics_dt)):
        omega.append(world.data.qvel[dof])
        world.step()
    omega = np.array(omega)
    alpha = np.diff(omega) / world.physics_dt
    w = omega[:-1]
    moving = w > 0.05
    a = np.column_stack([w[moving], np.ones(moving.sum())])
    (slope, intercept), *_ = np.linalg.lstsq(a, alpha[moving], rcond=None)
    assert -slope * inertia == pytest.approx(3.0, rel=0.10)
    assert -intercept * inertia == pytest.approx(FRICTION, rel=0.10)


def test_push_door_opens_away_from_the_robot_and_pull_door_towards_it():
    for opens, sign in (("push", 1.0), ("pull", -1.0)):
        for side in ("left", "right"):
            world = _door(opens=opens, hinge_side=side)
            _torque(world, 5.0, 1.0)
            leaf = world.data.geom_xpos[world.model.geom("door/leaf").id]
            assert sign * (leaf[0] - 3.0) > 0.1, (opens, side)
            assert world.truth()["door"]["hinge_deg"] > 10.0


def test_the_doorway_is_cut_into_the_wall():
    room = Room(x_min=-1.0, x_max=3.0, y_min=-2.0, y_max=2.0)
    world = _door(room=room)
    names = [world.model.geom(i).name for i in range(world.model.ngeom)]
    assert sum(n.startswith("wall_east") for n in names) == 3  # two sides and a lintel
    m, d = world.model, world.data
    geomid = np.array([-1], dtype=np.int32)
    start, through = np.array([2.0, 0.5, 1.0]), np.array([1.0, 0.0, 0.0])
    mujoco.mj_ray(m, d, start, through, None, 1, -1, geomid)
    assert m.geom(geomid[0]).name == "door/leaf"  # closed: the leaf blocks the doorway
    _torque(world, 10.0, 1.5)
    assert world.truth()["door"]["hinge_deg"] > 80
    assert mujoco.mj_ray(m, d, start, through, None, 1, -1, geomid) == -1  # open: clear
    beside = np.array([2.0, 1.5, 1.0])  # through the wall beside the door
    mujoco.mj_ray(m, d, beside, through, None, 1, -1, geomid)
    assert m.geom(geomid[0]).name.startswith("wall_east")
