"""The replay log (replay.json + replay.bin): layout, rate, torn rows, and that a world
rebuilt from its header is posed where the logged one was (a turned cart included)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from csgc.compiler import CompileContext, load_checked
from csgc.robots import load_robot
from csgc.runtime.replay_log import (DATA_FILE, HEADER_FILE, ReplayError, ReplayRecorder,
                                     read_replay)
from csgc.sim.objects.registry import object_kind
from csgc.sim.world import build_world

ROOT = Path(__file__).resolve().parents[2]


def _world(file: str):
    loaded = load_checked(ROOT / "tasks" / file, (), CompileContext.default())
    model = loaded.model
    return build_world(model.objects, load_robot(model.robot), room=model.room), model


def test_header_names_every_joint_and_the_rows_hold_the_state(tmp_path):
    world, spec = _world("cart-push.yaml")
    rec = ReplayRecorder(tmp_path, world, spec, rate_hz=30.0)
    q0 = world.data.qpos.copy()
    world.data.qpos[world.robot.free_qpos_adr] += 0.25  # the base 25 cm further in x
    rec.record(1.5)
    rec.close()
    header = json.loads((tmp_path / HEADER_FILE).read_text())
    assert header["nq"] == world.model.nq
    assert {j["name"] for j in header["joints"]} >= {world.robot.free_joint, *world.robot.joints}
    assert header["world"]["robot"] == "hrp2box" and "cart" in header["world"]["objects"]
    assert header["world"]["objects"]["cart"]["sim"]["resistance_force_n"] == 7.5
    replay = read_replay(tmp_path)
    assert len(replay) == 1 and replay.t[0] == pytest.approx(1.5)
    np.testing.assert_allclose(replay.qpos[0, world.robot.free_qpos_adr],
                               q0[world.robot.free_qpos_adr] + 0.25, atol=1e-6)
    np.testing.assert_allclose(replay.qpos[0], world.data.qpos, atol=1e-5)  # float32
    cart = world.model.body("cart").id
    np.testing.assert_allclose(replay.object_pose["cart"][0, :3], world.data.xpos[cart],
                               atol=1e-6)


def test_rows_follow_a_fixed_grid_of_sim_time(tmp_path):
    world, spec = _world("cart-push.yaml")
    rec = ReplayRecorder(tmp_path, world, spec, rate_hz=30.0)
    t, written = 0.3, []
    while t < 2.3 - 1e-9:  # 500 Hz control ticks for 2 s
        if rec.maybe_record(t):
            written.append(t)
        t = round(t + 0.002, 6)
    rec.close()
    assert len(written) == 60  # 2 s at 30 Hz: on the grid 0.3 + k/30, not drifting
    assert np.all(np.diff(written) <= 1 / 30 + 0.002 + 1e-9)
    assert written[-1] == pytest.approx(0.3 + 59 / 30, abs=0.002)
    assert len(read_replay(tmp_path)) == 60


def test_a_torn_last_row_is_dropped_and_a_missing_log_is_an_error(tmp_path):
    world, spec = _world("cart-push.yaml")
    rec = ReplayRecorder(tmp_path, world, spec, rate_hz=30.0)
    for k in range(3):
        rec.record(k / 30)
    rec.close()
    with open(tmp_path / DATA_FILE, "ab") as f:
        f.write(b"\x00" * 10)  # an interrupted write
    assert len(read_replay(tmp_path)) == 3
    with pytest.raises(ReplayError, match="no replay log"):
        read_replay(tmp_path / "elsewhere")


def test_disabled_recorder_writes_nothing(tmp_path):
    world, spec = _world("cart-push.yaml")
    rec = ReplayRecorder(tmp_path, world, spec, rate_hz=0.0)
    assert rec.maybe_record(1.0) is False
    rec.close()
    assert not (tmp_path / DATA_FILE).exists()


def test_a_turned_cart_is_posed_where_it_was(tmp_path):
    """The cart's slide axes follow its heading during a run; the rebuilt world has the
    original axes, and the scene solves the slides for the logged root pose."""
    from csgc.video.scene import ReplayScene

    world, spec = _world("cart-push.yaml")
    m, d = world.model, world.data
    built = world.objects["cart"]
    fwd, lat, yaw = (m.joint(j) for j in built.joints)
    kind = object_kind("cart")
    for heading, forward, lateral in ((0.6, 0.4, -0.1), (1.4, 0.3, 0.2)):
        d.qpos[yaw.qposadr[0]] = heading
        kind.before_step(m, d, built)  # turn the axes, as the runner's steps do
        d.qpos[fwd.qposadr[0]] += forward
        d.qpos[lat.qposadr[0]] += lateral
    mujoco.mj_forward(m, d)
    assert not np.allclose(m.jnt_axis[fwd.id], [1, 0, 0])  # the live axes have turned
    rec = ReplayRecorder(tmp_path, world, spec, rate_hz=30.0)
    rec.record(0.0)
    rec.close()
    scene = ReplayScene(read_replay(tmp_path))
    scene.pose(0)
    cart = m.body("cart").id
    np.testing.assert_allclose(scene.data.xpos[cart], d.xpos[cart], atol=1e-5)
    np.testing.assert_allclose(np.abs(scene.data.xquat[cart] @ d.xquat[cart]), 1.0, atol=1e-6)
    # qpos alone (no slide fit) would put it elsewhere: the test can fail
    naive = mujoco.MjData(scene.model)
    naive.qpos[:] = read_replay(tmp_path).qpos[0]
    mujoco.mj_kinematics(scene.model, naive)
    assert np.linalg.norm(naive.xpos[cart] - d.xpos[cart]) > 0.05
    robot = world.robot.root_body_id
    np.testing.assert_allclose(scene.data.xpos[robot], d.xpos[robot], atol=1e-5)
    assert math.isclose(scene.root_error_m, 0.0, abs_tol=1e-5)
