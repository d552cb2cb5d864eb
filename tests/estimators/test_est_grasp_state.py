"""Grasp state as the nearest reference hand posture (Fig. 9 gamma/delta)."""

import numpy as np
import pytest

from csgc.estimators import EstimatorInputError, GraspStateEstimator

JOINTS = ["thumb_yaw", "thumb_pitch", "index", "middle", "ring"]
REFS = {
    "success": {"thumb_yaw": 0.9, "thumb_pitch": 0.6, "index": 0.8, "middle": 0.8, "ring": 0.7},
    "fail1": {"thumb_yaw": 0.9, "thumb_pitch": 1.2, "index": 1.5, "middle": 1.5, "ring": 1.4},
    "fail2": {"thumb_yaw": 0.2, "thumb_pitch": 0.1, "index": 0.3, "middle": 0.3, "ring": 0.2},
}


def closing(target, rng, T=1.0, rate=100.0, close_s=0.5, noise=0.01):
    """Fingers close from open (0) to ``target`` in close_s seconds, then stay (encoder noise)."""
    q_t = np.array([target[j] for j in JOINTS])
    for t in np.arange(0.0, T, 1.0 / rate):
        s = min(t / close_s, 1.0)
        yield float(t), s * q_t + rng.normal(scale=noise, size=q_t.size) * (s >= 1.0) * 0.2


@pytest.mark.parametrize("truth", ["success", "fail1", "fail2"])
def test_classifies_the_nearest_reference_once_fingers_stop(truth):
    rng = np.random.default_rng(41)
    # the final posture is near, not equal to, the reference
    target = {j: v + rng.normal(scale=0.05) for j, v in REFS[truth].items()}
    est = GraspStateEstimator(REFS, stable_tol_rad=0.02, stable_duration_s=0.2)
    ready_times = []
    for t, q in closing(target, rng):
        est.update(t, dict(zip(JOINTS, q)))
        if est.ready:
            ready_times.append(t)
    e = est.estimate()
    assert e["grasp_state"] == truth
    assert e["grasp_success"] == (truth == "success")
    assert min(e["grasp_distances"], key=e["grasp_distances"].get) == truth
    assert set(e["grasp_distances"]) == set(REFS)
    assert ready_times and 0.6 <= ready_times[0] <= 0.75  # stopped at 0.5 s, + 0.2 s stability (minus the band)


def test_distances_are_joint_angle_distances_and_references_drive_the_result():
    est = GraspStateEstimator(REFS, joint_names=JOINTS, stable_duration_s=0.0)
    q = [REFS["fail1"][j] for j in JOINTS]
    label, d = est.classify(q)
    assert label == "fail1" and d["fail1"] == pytest.approx(0.0)
    expected = np.linalg.norm(np.array(q) - [REFS["success"][j] for j in JOINTS])
    assert d["success"] == pytest.approx(expected)
    # swapped references swap the answer (no hard-coded labels)
    swapped = {"success": REFS["fail1"], "fail1": REFS["success"], "fail2": REFS["fail2"]}
    assert GraspStateEstimator(swapped).classify(dict(zip(JOINTS, q)))[0] == "success"


def test_list_references_weights_and_errors():
    refs = {"success": [1.0, 0.0], "fail1": [0.0, 1.0], "fail2": [0.0, 0.0]}
    est = GraspStateEstimator(refs, weights=[1.0, 0.0], stable_duration_s=0.0)
    assert est.classify([0.9, 1.0])[0] == "success"  # the second joint is ignored
    est.update(0.0, [0.1, 0.9])
    assert est.ready and est.estimate()["grasp_state"] in ("fail1", "fail2")
    with pytest.raises(EstimatorInputError):
        est.update(0.1, [0.1, 0.2, 0.3])
    with pytest.raises(EstimatorInputError):
        GraspStateEstimator({"ok": [1.0]})  # no "success" label
    with pytest.raises(EstimatorInputError):
        GraspStateEstimator({"success": {"a": 1.0}, "fail1": {"b": 1.0}})


def test_moving_fingers_are_not_ready():
    est = GraspStateEstimator(REFS, stable_tol_rad=0.02, stable_duration_s=0.2)
    for k in range(50):
        est.update(k * 0.01, {j: 0.01 * k for j in JOINTS})  # 1 rad/s
    assert not est.ready and est.estimate()["grasp_stable"] is False


ROBOT_STYLE = {
    "left_hand": {"success": [0.4572, 0.4572], "fail1": [1.2, 1.2], "fail2": [0.2939, 0.2939]},
    "right_hand": {"success": [0.5, 0.45], "fail1": [1.2, 1.2], "fail2": [0.3, 0.28]},
}


def test_for_hand_reads_robot_yaml_style_references():
    est = GraspStateEstimator.for_hand(ROBOT_STYLE, "right_hand", joint_names=["right_thumb", "right_fingers"])
    est.update(0.0, {"right_thumb": 1.15, "right_fingers": 1.19})  # closed on air
    assert est.estimate()["grasp_state"] == "fail1"
    assert est.classify([0.48, 0.46])[0] == "success"
    assert est.classify([0.33, 0.27])[0] == "fail2"
    with pytest.raises(EstimatorInputError, match="left_hand"):
        GraspStateEstimator.for_hand(ROBOT_STYLE, "middle_hand")
