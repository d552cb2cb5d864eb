"""Closed-loop behaviour of the Contact-force Controller on the hrp2box robot in MuJoCo.

Each test is one short, seeded scenario; the ZMP margin (measured by the foot sensors,
inside the true support polygon) is printed for the report. Ground truth is read here
only to evaluate.
"""

import numpy as np
import pytest

from csgc.benchkit import walk_scenario
from csgc.control.inputs import ControllerInputs, WalkCommand
from csgc.robots import load_robot
from csgc.runtime.closed_loop import ClosedLoop

pytestmark = pytest.mark.physics


@pytest.fixture(scope="module")
def desc():
    return load_robot("hrp2box")


def _report(name, value):
    print(f"[zmp-margin] {name}: {value:.4f} m")


MIN_WALK_MARGIN_M = 0.005
"""The measured ZMP stays inside the support polygon by at least this while walking (m);
with the single-support ZMP reference 1 cm inside the sole centre these walks measure
13-42 mm (the 1.5 m walk, seed 1, -1.7 mm with it on the centre)."""


def test_stands_still_for_10_s(desc):
    loop = ClosedLoop(desc)
    base0, yaw0 = loop.base_pose()
    rec = loop.run(10.0)
    base, yaw = loop.base_pose()
    _report("stand 10 s", rec.zmp_margin_min)
    assert not rec.fell
    assert np.linalg.norm(base[:2] - base0[:2]) < 0.02
    assert abs(yaw - yaw0) < 0.02
    assert rec.zmp_margin_min > 0.02  # the ZMP stays well inside the feet


def test_walks_1_5_m_forward(desc):
    metrics, loop = walk_scenario(desc, distance_m=1.5, seed=1)
    _report("forward 1.5 m", metrics["zmp_margin_min_m"])
    assert not metrics["fell"], metrics
    assert metrics["distance_m"] == pytest.approx(1.5, abs=0.1)
    assert metrics["path_error_m"] < 0.1
    assert metrics["zmp_margin_min_m"] > MIN_WALK_MARGIN_M


def test_walks_sideways_then_turns_90_deg_and_stops(desc):
    loop = ClosedLoop(desc)
    commands = [WalkCommand(target_pose=(0.0, 0.3, 0.0)), WalkCommand(target_pose=(0.0, 0.3, np.pi / 2))]
    sent = []

    def on_tick(lp, t):
        if not sent:
            for c in commands:  # queued: the second starts when the first ends
                lp.controller.set_inputs(ControllerInputs(walk=c))
            sent.append(t)

    fb = loop._foot_body
    d = loop.data
    mid0 = 0.5 * (d.xpos[fb["left_foot"]][:2] + d.xpos[fb["right_foot"]][:2])
    _, yaw0 = loop.base_pose()
    rec = loop.run(19.0, on_tick)
    assert not rec.fell
    assert not loop.controller.walking  # stopped
    mid = rec.feet_mid[-1]
    _, yaw = loop.base_pose()
    _report("sideways 0.3 m + turn 90 deg", rec.zmp_margin_min)
    assert np.linalg.norm(mid - mid0 - np.array([0.0, 0.3])) < 0.08
    assert abs((yaw - yaw0) - np.pi / 2) < 0.15
    # still standing after the walk: the trunk is high and upright
    assert loop.base_pose()[0][2] > 0.75
    assert rec.zmp_margin_min > MIN_WALK_MARGIN_M


def test_walks_1_m_against_20_n_per_hand(desc):
    """Hands on a fixture resisting 20 N each (xfrc on the hand bodies, opposing the walk);
    the controller is told nothing: it feels the fixture in its wrist sensors only."""
    metrics, loop = walk_scenario(desc, distance_m=1.0, push_force_n=20.0, seed=2)
    _report("push 20 N/hand, 1 m", metrics["zmp_margin_min_m"])
    assert not metrics["fell"], metrics
    assert metrics["path_error_m"] < 0.05, metrics
    # the controller felt the fixture through its wrist sensors only
    fx = [f[0] for f in loop.controller.status.hand_forces_world.values()]
    assert all(-25.0 < f < -15.0 for f in fx)
    assert metrics["zmp_margin_min_m"] > MIN_WALK_MARGIN_M


def test_carries_7_7_kg_for_1_m(desc):
    metrics, loop = walk_scenario(desc, distance_m=1.0, payload_kg=7.7, seed=3)
    _report("carry 7.7 kg, 1 m", metrics["zmp_margin_min_m"])
    assert not metrics["fell"], metrics
    assert loop.controller.wb.total_mass == pytest.approx(57.64 + 7.7, abs=0.05)
    assert metrics["zmp_margin_min_m"] > MIN_WALK_MARGIN_M  # hand-over included


def test_walks_1_m_against_20_n_per_hand_carrying_12_kg(desc):
    """Push and payload together: the Harada term takes the hand forces beyond the
    modelled payload's weight (the push), so the COM leans against it."""
    metrics, _ = walk_scenario(desc, distance_m=1.0, push_force_n=20.0, payload_kg=12.0, seed=0)
    _report("push 20 N/hand + carry 12 kg, 1 m", metrics["zmp_margin_min_m"])
    assert not metrics["fell"], metrics
    assert metrics["zmp_margin_min_m"] > MIN_WALK_MARGIN_M


@pytest.mark.parametrize("follow", [False, True])
def test_footsteps_follow_the_hands_when_told(desc, follow):
    """A sideways pull on both hands (an object drifting sideways): with the footstep
    modifier on, the hands' impedance displacement shifts the coming footsteps and the
    robot walks after them; with it off, the robot keeps its planned path."""
    import mujoco

    from csgc.control.controller import ControllerConfig
    from csgc.control.hand_impedance import ImpedanceGains

    loop = ClosedLoop(desc, config=ControllerConfig(hand_gains=ImpedanceGains.uniform(300.0)))
    bodies = [mujoco.mj_name2id(loop.model, mujoco.mjtObj.mjOBJ_BODY, h)
              for h in (desc.frames.left_hand, desc.frames.right_hand)]
    fb, d = loop._foot_body, loop.data
    mid0 = 0.5 * (d.xpos[fb["left_foot"]][:2] + d.xpos[fb["right_foot"]][:2])
    t0 = []

    def on_tick(lp, t):
        if not t0:
            t0.append(t)
            lp.controller.set_inputs(ControllerInputs(walk=WalkCommand(target_pose=(1.0, 0.0, 0.0)),
                                                      follow_hands=follow))
        for b in bodies:
            lp.data.xfrc_applied[b, 1] = 10.0 * min(1.0, (t - t0[0]) / 0.5)

    rec = loop.run(10.5, on_tick)
    assert not rec.fell
    lateral = (rec.feet_mid[-1] - mid0)[1]
    if follow:
        assert lateral > 0.08  # followed the pull
    else:
        assert abs(lateral) < 0.03  # kept the plan


def test_walks_at_200_hz_control_with_1_ms_physics(desc):
    from csgc.sim.robot import build_robot_only_model

    model, handles = build_robot_only_model(desc, timestep=0.001)
    loop = ClosedLoop(desc, model, handles, control_dt=0.005)
    assert loop.substeps == 5
    fb, d = loop._foot_body, loop.data
    mid0 = 0.5 * (d.xpos[fb["left_foot"]][:2] + d.xpos[fb["right_foot"]][:2])
    sent = []

    def on_tick(lp, t):
        if not sent:
            sent.append(t)
            lp.controller.set_inputs(ControllerInputs(walk=WalkCommand(target_pose=(1.0, 0.0, 0.0))))

    rec = loop.run(10.5, on_tick)
    _report("200 Hz control, 1 m", rec.zmp_margin_min)
    assert not rec.fell
    assert np.linalg.norm(rec.feet_mid[-1] - mid0 - np.array([1.0, 0.0])) < 0.08
