"""PlaCo whole-body solver: tracking, payload in the model, failures with evidence."""

import numpy as np
import pytest

from csgc.control.errors import WholeBodySolveError
from csgc.control.payload import Payload, T_world_hands_frame
from csgc.control.whole_body import WholeBodySolver, WholeBodyTargets
from csgc.robots import load_robot


@pytest.fixture(scope="module")
def desc():
    return load_robot("hrp2box")


def _solver(desc):
    frames = {k: getattr(desc.frames, k) for k in ("trunk", "left_foot", "right_foot", "left_hand", "right_hand")}
    posture = dict(zip(desc.joint_names, desc.standing_q()))
    wb = WholeBodySolver(str(desc.urdf_path), desc.joint_names, desc.hand_joint_names, frames, posture, 0.002)
    wb.reset(np.array(desc.standing_q()), np.eye(4))
    return wb


def _targets(wb, com_shift=(0.0, 0.0, 0.0), left_foot_shift=(0.0, 0.0, 0.0)):
    Tl = wb.T_world("left_foot")
    Tl[:3, 3] += left_foot_shift
    return WholeBodyTargets(Tl, wb.T_world("right_foot"), wb.com_world() + np.array(com_shift),
                            np.eye(3), wb.T_world("left_hand"), wb.T_world("right_hand"))


def test_com_target_is_reached_with_feet_fixed(desc):
    wb = _solver(desc)
    feet0 = wb.T_world("left_foot")[:3, 3].copy(), wb.T_world("right_foot")[:3, 3].copy()
    tg = _targets(wb, com_shift=(0.03, 0.04, 0.0))
    q0 = wb.joint_targets()
    q = wb.converge(tg, iterations=100)
    assert np.linalg.norm(wb.com_world() - tg.com_world) < 2e-3
    assert np.linalg.norm(wb.T_world("left_foot")[:3, 3] - feet0[0]) < 1e-3
    assert np.linalg.norm(wb.T_world("right_foot")[:3, 3] - feet0[1]) < 1e-3
    assert q.shape == (len(desc.joint_names),) and np.max(np.abs(q - q0)) > 0.01


def test_payload_changes_mass_and_com(desc):
    wb = _solver(desc)
    m0, c0 = wb.total_mass, wb.com_world()
    T = T_world_hands_frame(wb.T_world("left_hand"), wb.T_world("right_hand"))
    wb.set_payload(Payload(7.7, (0.05, 0.0, 0.0)))
    p = T[:3, :3] @ np.array([0.05, 0.0, 0.0]) + T[:3, 3]
    assert wb.total_mass == pytest.approx(m0 + 7.7)
    np.testing.assert_allclose(wb.com_world(), (m0 * c0 + 7.7 * p) / (m0 + 7.7), atol=1e-6)
    wb.set_payload(None)
    assert wb.total_mass == pytest.approx(m0)
    np.testing.assert_allclose(wb.com_world(), c0, atol=1e-9)


def test_unreachable_foot_raises_with_evidence(desc):
    wb = _solver(desc)
    tg = _targets(wb, left_foot_shift=(0.0, 0.0, 0.6))  # above the knee's reach
    with pytest.raises(WholeBodySolveError) as info:
        for _ in range(50):
            wb.solve(tg, t=1.25)
    err = info.value
    assert "left_foot" in err.reason and err.task_errors["left_foot"] > wb.w.foot_tolerance_m
    assert err.q is not None and err.t == 1.25
    assert "whole-body solve failed" in str(err)


def test_gravity_torques_balance_single_support(desc):
    wb = _solver(desc)
    tau_l = wb.gravity_torques({desc.frames.left_foot: 1.0})
    tau_r = wb.gravity_torques({desc.frames.right_foot: 1.0})
    knee_l = desc.joint_names.index("left_knee")
    knee_r = desc.joint_names.index("right_knee")
    # the supporting knee holds the body, the hanging one only its shank and foot
    assert abs(tau_l[knee_l]) > 5 * abs(tau_l[knee_r])
    np.testing.assert_allclose(wb.gravity_torques({desc.frames.left_foot: 0.5, desc.frames.right_foot: 0.5}),
                               0.5 * (tau_l + tau_r))
