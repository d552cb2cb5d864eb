"""Hand impedance on the simulated robot: force-displacement slope = configured stiffness."""

import mujoco
import numpy as np
import pytest

from csgc.control.controller import ControllerConfig
from csgc.control.hand_impedance import ImpedanceGains
from csgc.robots import load_robot
from csgc.runtime.closed_loop import ClosedLoop

pytestmark = pytest.mark.physics

STIFFNESS = 400.0  # N/m


@pytest.mark.parametrize("axis", [0, 2])
def test_hand_force_displacement_slope_matches_stiffness(axis):
    desc = load_robot("hrp2box")
    loop = ClosedLoop(desc, config=ControllerConfig(hand_gains=ImpedanceGains.uniform(STIFFNESS)))
    body = mujoco.mj_name2id(loop.model, mujoco.mjtObj.mjOBJ_BODY, desc.frames.left_hand)
    forces = [-15.0, -7.5, 0.0, 7.5, 15.0]
    level = {"f": 0.0}

    def on_tick(lp, t):
        lp.data.xfrc_applied[body, :3] = 0.0
        lp.data.xfrc_applied[body, axis] = level["f"]

    positions = []
    for f in forces:
        level["f"] = f
        loop.run(1.2, on_tick)
        positions.append(loop.data.xpos[body][axis])  # truth, for evaluation
    assert not loop.record.fell
    slope = np.polyfit(np.array(positions), np.array(forces), 1)[0]
    print(f"[impedance] axis {axis}: measured {slope:.1f} N/m for {STIFFNESS} N/m")
    assert slope == pytest.approx(STIFFNESS, rel=0.10)
