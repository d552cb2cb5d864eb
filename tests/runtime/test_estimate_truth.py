"""The truth of each estimate, taken when it is published (runtime/evaluation.py)."""

import pytest

from csgc.runtime.evaluation import EstimateTruth, estimate_errors

PUSH = "dual-push-pull/dbl-f-manip"


def _shelf_truth(fx=0.0, vx=0.0, moment=0.0, yaw_rate=0.0, tilt=0.0):
    return {"mass_kg": 15.0, "tilt_deg": tilt, "env_force_world_n": [fx, 0.0, 147.0],
            "env_moment_z_nm": moment, "grip_velocity_world_mps": [vx, 0.0, 0.0],
            "yaw_rate_rad_s": yaw_rate}


def test_same_key_and_alias_are_read_when_published():
    tr = EstimateTruth()
    tr.published(3.0, "p", {"mass_kg": 14.0, "inclination_deg": 1.2}, _shelf_truth(tilt=0.5))
    assert tr.truth == {"mass_kg": 15.0, "inclination_deg": 0.5}
    assert tr.truth_t == {"mass_kg": 3.0, "inclination_deg": 3.0}
    # a later publication replaces it with the truth of that instant
    tr.published(4.0, "p", {"inclination_deg": 2.0}, _shelf_truth(tilt=0.9))
    assert tr.truth["inclination_deg"] == 0.9


def test_push_resistance_truth_averages_the_moving_samples_of_the_publishing_phase():
    tr = EstimateTruth()
    tr.observe(0.0, PUSH, _shelf_truth(fx=-50.0, vx=0.0))  # not moving: left out
    tr.observe(0.1, PUSH, _shelf_truth(fx=-40.0, vx=0.1, moment=3.0, yaw_rate=0.1))
    tr.observe(0.2, PUSH, _shelf_truth(fx=-60.0, vx=0.1, moment=-1.0, yaw_rate=-0.1))
    tr.observe(0.3, "other-phase", _shelf_truth(fx=-500.0, vx=0.1))  # another phase
    tr.published(0.3, PUSH, {"resistance_force_n": 1.0, "resistance_moment_nm": 1.0},
                 _shelf_truth(), moment_model="coulomb")
    assert tr.truth["resistance_force_n"] == pytest.approx(50.0)
    # Coulomb: -M_env sign(rate) over the turning samples: -3 * (+1) and +1 * (-1)
    assert tr.truth["resistance_moment_nm"] == pytest.approx((-3.0 + -1.0) / 2)
    tr.published(0.3, PUSH, {"resistance_moment_nm": 1.0}, _shelf_truth(), moment_model="steady")
    assert tr.truth["resistance_moment_nm"] == pytest.approx((-3.0 + 1.0) / 2)  # -M_env


def test_pivot_inclination_truth_is_the_largest_tilt_of_the_phase_visit():
    tr = EstimateTruth()
    tr.observe(0.0, "a", _shelf_truth(tilt=9.0))
    for t, tilt in ((1.0, 1.0), (1.1, 3.5), (1.2, 2.0)):
        tr.observe(t, "tilt", _shelf_truth(tilt=tilt))
    tr.published(1.2, "tilt", {"pivot_inclination_deg": 3.4}, _shelf_truth(tilt=2.0))
    assert tr.truth["pivot_inclination_deg"] == 3.5


def test_robot_frame_truth_and_no_truth():
    tr = EstimateTruth()
    tr.published(1.0, "p", {"com_root_m": [0.3, 0.0, 0.1], "carried_m": 1.0},
                 {"mass_kg": 7.7}, robot_frame={"com_root_m": [0.31, 0.0, 0.1]})
    assert tr.truth == {"com_root_m": [0.31, 0.0, 0.1]}


def test_estimate_errors():
    errs = estimate_errors({"a": 11.0, "v": [1.0, 2.0], "s": "x", "d": {"k": 1}, "n": None},
                           {"a": 10.0, "v": [1.0, 1.0], "s": "y", "d": {"k": 2}, "n": 1.0})
    assert errs["a"] == pytest.approx({"abs": 1.0, "rel": 0.1})
    assert errs["v"]["abs"] == pytest.approx(1.0)
    assert set(errs) == {"a", "v"}
