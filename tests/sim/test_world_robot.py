"""The world with the humanoid: it stands, its hands grasp physically, its sensors read."""

from types import SimpleNamespace

import mujoco
import numpy as np
import pytest

from csgc.paths import tasks_dir
from csgc.sim import faults
from csgc.sim.grasp import weld_name
from csgc.sim.objects.base import BuiltObject, Handle, ObjectKind, add_cylinder
from csgc import object_kinds
from csgc.sim.objects.registry import known_object_kinds
from csgc.sim.world import build_world
from csgc.spec.loader import load_task_file

HANDLE_D = 0.032


class _TestBar(ObjectKind):
    """A handle bar on a mocap mount that the test can put anywhere (extensibility too)."""

    kind = "test-bar"

    def params_from_spec(self, name, obj):
        return obj

    def build(self, spec, name, p):
        body = spec.worldbody.add_body(name=name, mocap=True, pos=[0, 0, 3.0])
        bar = add_cylinder(body, f"{name}/bar", HANDLE_D / 2, 0.06, (0, 0, 0), "y")
        body.add_site(name=f"{name}/grip")
        return BuiltObject(name, self.kind, name, (name,), {"bar": Handle("bar", (bar.name,),
                                                                           f"{name}/grip",
                                                                           HANDLE_D)})

    def truth(self, model, data, built):
        return {"pose_xyz_yaw": [float(v) for v in data.xpos[model.body(built.name).id]] + [0.0]}


if "test-bar" not in known_object_kinds():
    object_kinds.register(object_kinds.ObjectKindBundle(name="test-bar", sim_builder=_TestBar))


@pytest.fixture(scope="module")
def paper_world():
    loaded = load_task_file(tasks_dir() / "paper-experiment.yaml")
    return build_world(loaded.model, loaded.model.robot)


def test_robot_stands_in_the_paper_room(paper_world):
    world = paper_world
    q0 = world.robot.desc.standing_q()
    world.step(q0, {"left_hand": 0.0, "right_hand": 0.0}, n_substeps=500)
    frame = world.sensors()
    weight = world.model.body_subtreemass[world.robot.root_body_id] * 9.81
    feet = frame.wrench["left_foot"][2] + frame.wrench["right_foot"][2]
    assert feet == pytest.approx(weight, rel=0.03)
    assert world.data.xpos[world.robot.root_body_id][2] > 0.75
    assert set(world.truth()) == {"cart", "basket", "shelf", "door", "stand"}
    # the door sits in the +x wall of the room
    names = [world.model.geom(i).name for i in range(world.model.ngeom)]
    assert sum(n.startswith("wall_east") for n in names) == 3


def _bar_world():
    return build_world({"bar": SimpleNamespace(kind="test-bar")}, "hrp2box")


def _put_bar_in_hand(world, hand, offset=(0.0, 0.0, 0.0)):
    m, d = world.model, world.data
    frame = m.body(world.robot.name(getattr(world.robot.desc.frames, hand))).id
    rot = d.xmat[frame].reshape(3, 3)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rot.reshape(-1))
    mocap = m.body_mocapid[m.body("bar").id]
    d.mocap_pos[mocap] = d.xpos[frame] + rot @ np.asarray(offset)
    d.mocap_quat[mocap] = quat
    mujoco.mj_forward(m, d)


def test_robot_fingers_stop_on_a_handle_and_close_fully_on_air():
    world = _bar_world()
    desc = world.robot.desc
    q0 = desc.standing_q()
    weld = world.model.equality(weld_name("left_hand", "bar")).id
    world.step(q0, {"left_hand": 0.0}, n_substeps=100)
    _put_bar_in_hand(world, "left_hand")
    events = world.step(q0, {"left_hand": 1.0}, n_substeps=500)
    fingers = world.sensors().hand_q["left_hand"]
    success = np.asarray(desc.grasp_references["left_hand"]["success"])
    fail1 = np.asarray(desc.grasp_references["left_hand"]["fail1"])
    assert np.linalg.norm(fingers - success) < np.linalg.norm(fingers - fail1)
    assert fingers == pytest.approx(success, abs=0.08)
    assert [e.kind for e in events] == ["weld-on"] and world.data.eq_active[weld]
    events = world.step(q0, {"left_hand": 0.0}, n_substeps=300)
    assert [e.kind for e in events] == ["weld-off"] and not world.data.eq_active[weld]
    # the bar is taken away: the hand closes on air to the fail1 posture, no weld
    _put_bar_in_hand(world, "left_hand", offset=(0.0, 0.0, 0.5))
    events = world.step(q0, {"left_hand": 1.0}, n_substeps=500)
    fingers = world.sensors().hand_q["left_hand"]
    assert fingers == pytest.approx(fail1, abs=0.05)
    assert events == [] and not world.data.eq_active[weld]


def test_sensor_dropout_on_a_wrist_sensor_holds_its_last_value():
    world = _bar_world()
    q0 = world.robot.desc.standing_q()
    world.step(q0, n_substeps=50)
    before = world.sensors().wrench["right_hand"].copy()
    log = faults.sensor_dropout(world, "right_hand", 0.2)
    assert log["channel"] == "wrench:right_hand"
    world.data.xfrc_applied[world.robot.body_ids["right_hand"], 2] = 30.0  # a push
    world.step(q0, n_substeps=20)
    assert np.array_equal(world.sensors().wrench["right_hand"], before)
    world.step(q0, n_substeps=100)
    assert abs(world.sensors().wrench["right_hand"][:3]).max() > 10.0
    assert faults.sensor_noise(world, "left_hand_fingers", 0.01)["channel"] == "hand_q:left_hand"


def test_seeded_sensor_noise_is_reproducible_and_off_by_default():
    from csgc.sim.noise import NoiseConfig

    config = NoiseConfig(force_std=0.5, q_std=1e-3)
    readings = []
    for seed in (4, 4, 5):
        world = build_world({"bar": SimpleNamespace(kind="test-bar")}, "hrp2box",
                            noise=config, seed=seed)
        readings.append(world.sensors().wrench["left_foot"])
    assert np.array_equal(readings[0], readings[1])
    assert not np.array_equal(readings[0], readings[2])
    exact = _bar_world()
    assert np.array_equal(exact.sensors().q, exact.sensors().q)
