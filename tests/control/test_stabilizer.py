import numpy as np

from csgc.control.stabilizer import StabilizerGains, WalkingStabilizer


def test_dcm_ahead_pulls_com_target_back():
    st = WalkingStabilizer(0.002, 0.75, StabilizerGains(dcm_gain=0.5))
    off = None
    for k in range(200):  # measured COM drifting forward at 0.1 m/s, reference at rest
        off = st.update(np.zeros(2), np.zeros(2), np.zeros(2), np.array([0.1 * k * 0.002, 0]), None)
    assert off[0] < 0 and abs(off[1]) < 1e-12
    omega = np.sqrt(9.81 / 0.75)
    # the DCM law on the ramp, less the offset filter's ramp lag (critically damped,
    # 2 / wn times the raw offset's rate -0.5 * 0.1 m/s)
    wn = 2 * np.pi * st.gains.offset_cutoff_hz
    expected = -0.5 * (0.1 * 199 * 0.002 + 0.1 / omega) + 0.5 * 0.1 * 2 / wn
    assert abs(off[0] - expected) < 0.1 * abs(expected)


def test_zmp_behind_reference_pulls_com_back_and_is_clipped():
    st = WalkingStabilizer(0.002, 0.75, StabilizerGains(dcm_gain=0.0, zmp_gain=2.0, max_offset_m=0.03))
    for _ in range(5000):
        off = st.update(np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2), np.array([-0.05, 0.0]))
    assert -0.03 - 1e-12 <= off[0] < -0.02
    st.reset()
    assert np.all(st.offset == 0)
