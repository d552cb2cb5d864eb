import numpy as np
import pytest

from csgc.control.com_preview import ZmpPreviewController, compute_preview_gains
from csgc.control.zmp import HandForceZmpCompensation, zmp_with_hand_forces

DT, ZC, G = 0.002, 0.75, 9.81


@pytest.fixture(scope="module")
def gains():
    return compute_preview_gains(DT, ZC, preview_time_s=1.6)


def _run(gains, ref, n):
    ctl = ZmpPreviewController(gains, ref[0])
    N = gains.horizon
    coms, zmps = [], []
    for k in range(n):
        ctl.step(ref[k], ref[k + 1:k + 1 + N])
        coms.append(ctl.com)
        zmps.append(ctl.zmp)
    return ctl, np.array(coms), np.array(zmps)


def test_zmp_tracks_a_stepping_reference(gains):
    n = 4000
    t = np.arange(n + gains.horizon + 1) * DT
    ref = np.zeros((t.size, 2))
    ref[:, 1] = 0.1 * np.sign(np.sin(2 * np.pi * t / 1.6))  # left-right every 0.8 s
    ref[:, 0] = 0.1 * np.floor(t / 0.8)  # forward 0.1 m per step
    ctl, coms, zmps = _run(gains, ref, n)
    err = np.abs(zmps[500:] - ref[500:n])
    # the cart-table ZMP follows the step reference apart from the jumps themselves
    assert np.median(err) < 0.01
    # the COM stays between the footholds (no divergence)
    assert np.max(np.abs(coms[:, 1])) < 0.1


def test_constant_reference_is_reached(gains):
    ref = np.tile([0.03, -0.02], (6000, 1))
    ctl = ZmpPreviewController(gains, np.zeros(2))
    for k in range(4000):
        ctl.step(ref[k], ref[k + 1:k + 1 + gains.horizon])
    np.testing.assert_allclose(ctl.com, [0.03, -0.02], atol=1e-4)


def test_backward_hand_force_shifts_steady_com_forward(gains):
    m, F, h = 58.0, -40.0, 0.9  # backward force on the robot at hand height h
    comp = HandForceZmpCompensation.from_hand_forces(m, [[0.35, 0.2, h], [0.35, -0.2, h]],
                                                    [[F / 2, 0, 0], [F / 2, 0, 0]])
    ref = comp.apply(np.zeros((6000, 2)))
    ctl = ZmpPreviewController(gains, np.zeros(2))
    for k in range(4000):
        ctl.step(ref[k], ref[k + 1:k + 1 + gains.horizon])
    expected = -F * h / (m * G)
    assert expected > 0
    assert ctl.com[0] == pytest.approx(expected, rel=0.02)
    total = zmp_with_hand_forces(np.array([*ctl.com, ZC]), ctl.com_acc, m,
                                 [[0.35, 0.2, h], [0.35, -0.2, h]], [[F / 2, 0, 0], [F / 2, 0, 0]])
    np.testing.assert_allclose(total, 0.0, atol=1e-3)
