"""The frame "walk" hand targets ride on does not depend on where the robot stands in the
world, also when a hand force shifts the ZMP (its compensation's offset holds moments about
the world origin; the lean taken out of the hand frame must not)."""

import math

import mujoco
import numpy as np
import pytest

from csgc.control.controller import walk_frame
from csgc.robots import load_robot
from csgc.runtime.closed_loop import ClosedLoop
from csgc.sim.sensors import read_sensors

pytestmark = pytest.mark.physics

PRESS_N = 100.0  # the floor of an object pushing the left hand up (it presses down on it)


@pytest.fixture(scope="module")
def desc():
    return load_robot("hrp2box")


def _hand_frame_in_feet(desc, start_pose):
    loop = ClosedLoop(desc)
    frame = read_sensors(loop.model, loop.data, loop.handles, None)
    loop.controller.reset(frame, start_pose=start_pose,
                          q_servo=loop.data.ctrl[loop.handles.actuator_ids].copy())
    hand = mujoco.mj_name2id(loop.model, mujoco.mjtObj.mjOBJ_BODY, loop.handles.name(desc.frames.left_hand))

    def press(lp, t):
        lp.data.xfrc_applied[hand, 2] = PRESS_N * min(1.0, t / 0.5)

    rec = loop.run(2.0, press)
    assert not rec.fell
    ctl = loop.controller
    feet = ctl.placed_feet
    T_feet = walk_frame(feet["left"].T_world_sole(), feet["right"].T_world_sole())
    assert ctl._comp_scale < 0.9  # the press is in the ZMP compensation
    return np.linalg.inv(T_feet) @ ctl.walk_hand_frame()


def test_walk_hand_frame_is_the_same_wherever_the_robot_stands(desc):
    here = _hand_frame_in_feet(desc, (0.0, 0.0, 0.0))
    far = _hand_frame_in_feet(desc, (2.4, -0.4, math.pi / 2))
    # the same physics, only the controller's world differs: the same frame on the feet
    np.testing.assert_allclose(far[:3, 3], here[:3, 3], atol=2e-3)
    # and it rides on the COM reference, the lean for the press taken out: near the feet
    assert np.linalg.norm(here[:2, 3]) < 0.05
