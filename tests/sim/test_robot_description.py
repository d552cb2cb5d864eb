"""robot.yaml loading and validation, and the grasp references' geometry (pure Python)."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import pytest
import yaml

from csgc.robots import (
    HAND_NAMES,
    RobotDescriptionError,
    jaw_contact_angle,
    jaw_tip_contact_angle,
    list_robots,
    load_robot,
)


@pytest.fixture(scope="module")
def desc():
    return load_robot("hrp2box")


@pytest.fixture(scope="module")
def urdf_joints(desc):
    root = ET.parse(desc.urdf_path).getroot()
    return {j.get("name"): j for j in root.iter("joint")}


def test_list_and_load(desc):
    assert "hrp2box" in list_robots()
    assert desc.urdf_path.is_file()
    assert load_robot(desc.folder).joint_names == desc.joint_names
    assert load_robot(desc.folder / "robot.yaml").name == "hrp2box"
    assert (desc.folder / "LICENSE").read_text().count("Apache License") == 1


def test_joint_groups(desc):
    names = desc.joint_names
    assert (
        len(
            [
                n
                for n in names
                if n.startswith("left_") and any(k in n for k in ("hip", "knee", "ankle"))
            ]
        )
        == 6
    )
    assert (
        len(
            [
                n
                for n in names
                if n.startswith("right_") and any(k in n for k in ("hip", "knee", "ankle"))
            ]
        )
        == 6
    )
    assert [n for n in names if n.startswith("chest_")] == ["chest_yaw", "chest_pitch"]
    for side in ("left", "right"):
        arm = [
            n
            for n in names
            if n.startswith(side) and any(k in n for k in ("shoulder", "elbow", "wrist"))
        ]
        assert len(arm) == 7
    for hand in HAND_NAMES:
        assert len(desc.hands[hand].joints) >= 2
    assert len(desc.standing_q()) == len(names) == 28


def test_gain_groups(desc):
    assert desc.gains_for("left_knee").kp == 10000.0
    assert desc.gains_for("right_elbow").kp == 600.0
    assert desc.gains_for("left_thumb").kp < desc.gains_for("left_elbow").kp
    with pytest.raises(KeyError):
        desc.gains_for("no_such_joint")


def test_standing_posture_is_bent_and_feet_flat(desc):
    p = desc.standing.posture
    for side in ("left", "right"):
        assert p[f"{side}_knee"] > 0.3  # straight knees are singular for the IK
        # hip + knee + ankle pitch = 0: the sole stays parallel to the trunk
        assert abs(p[f"{side}_hip_pitch"] + p[f"{side}_knee"] + p[f"{side}_ankle_pitch"]) < 1e-9


def test_grasp_references_follow_from_hand_geometry(desc):
    r = desc.handle_diameter_m / 2
    success = jaw_contact_angle(desc.hand_geometry, r)
    fail2 = jaw_tip_contact_angle(desc.hand_geometry, r)
    for hand in HAND_NAMES:
        refs = desc.grasp_references[hand]
        assert refs["success"] == pytest.approx([success] * 2, abs=1e-4)
        assert refs["fail2"] == pytest.approx([fail2] * 2, abs=1e-4)
        assert refs["fail1"] == pytest.approx(desc.hands[hand].closed)
        # open < caught on the edge < on the handle < closed on air, for every finger
        for i in range(2):
            assert (
                desc.hands[hand].open[i] < refs["fail2"][i] < refs["success"][i] < refs["fail1"][i]
            )


def test_contact_angle_geometry_by_brute_force(desc):
    """The closed form agrees with a sampled distance from the handle centre to the jaw."""
    g = desc.hand_geometry
    r = desc.handle_diameter_m / 2
    d, a, rho = g.hinge_offset_m, g.hinge_to_grasp_m, r + g.finger_radius_m
    for theta in [i * 1e-4 for i in range(15000)]:
        # distance from C=(a, 0) to the jaw segment H + s u, s in [0, L]
        ux, uy = math.cos(theta), -math.sin(theta)
        s = min(max(a * ux + (0 - d) * uy, 0.0), g.finger_length_m)
        dist = math.hypot(a - s * ux, 0 - (d + s * uy))
        if dist <= rho:
            break
    assert theta == pytest.approx(jaw_contact_angle(g, r), abs=2e-4)
    with pytest.raises(ValueError):
        jaw_contact_angle(g, d)  # a handle as wide as the hand does not fit


def test_hand_geometry_matches_urdf(desc, urdf_joints):
    g = desc.hand_geometry
    for side in ("left", "right"):
        thumb = [float(v) for v in urdf_joints[f"{side}_thumb"].find("origin").get("xyz").split()]
        fingers = [
            float(v) for v in urdf_joints[f"{side}_fingers"].find("origin").get("xyz").split()
        ]
        grasp = [
            float(v) for v in urdf_joints[f"{side}_grasp_frame"].find("origin").get("xyz").split()
        ]
        assert thumb[0] == pytest.approx(g.hinge_offset_m) and fingers[0] == pytest.approx(
            -g.hinge_offset_m
        )
        assert thumb[2] - grasp[2] == pytest.approx(g.hinge_to_grasp_m)
    root = ET.parse(desc.urdf_path).getroot()
    thumb_link = next(link for link in root.iter("link") if link.get("name") == "left_thumb_link")
    cyl = thumb_link.find("collision/geometry/cylinder")
    assert float(cyl.get("radius")) == pytest.approx(g.finger_radius_m)
    assert float(cyl.get("length")) == pytest.approx(g.finger_length_m)
    # the palm's collision box ends palm_to_grasp_m above the grasp frame (the approach
    # is the hand link's -z)
    hand_link = next(link for link in root.iter("link") if link.get("name") == "left_hand_link")
    box = hand_link.find("collision")
    z_box = float(box.find("origin").get("xyz").split()[2])
    half_z = float(box.find("geometry/box").get("size").split()[2]) / 2
    grasp_z = [float(v) for v in urdf_joints["left_grasp_frame"].find("origin").get("xyz").split()][2]
    assert (z_box - half_z) - grasp_z == pytest.approx(g.palm_to_grasp_m)


def test_every_urdf_joint_has_limits(urdf_joints):
    revolute = [j for j in urdf_joints.values() if j.get("type") == "revolute"]
    assert len(revolute) == 28 + 4
    for j in revolute:
        lim = j.find("limit")
        assert lim is not None, j.get("name")
        assert float(lim.get("lower")) < float(lim.get("upper"))
        assert float(lim.get("effort")) > 0 and float(lim.get("velocity")) > 0
    assert not any(j.get("type") == "floating" for j in urdf_joints.values())


def _write(tmp_path, data) -> str:
    folder = tmp_path / "badbot"
    folder.mkdir()
    (folder / "robot.yaml").write_text(yaml.safe_dump(data))
    return str(folder / "robot.yaml")


@pytest.fixture()
def raw_yaml(desc):
    return yaml.safe_load((desc.folder / "robot.yaml").read_text())


def test_unknown_key_is_rejected_with_file_and_path(tmp_path, raw_yaml):
    raw_yaml["gains"]["groups"]["legs"]["kd"] = 3.0
    path = _write(tmp_path, raw_yaml)
    with pytest.raises(RobotDescriptionError) as err:
        load_robot(path)
    assert path in str(err.value) and "gains.groups.legs.kd" in str(err.value)


def test_missing_urdf_and_missing_reference_are_reported(tmp_path, raw_yaml, desc):
    raw_yaml["urdf"] = str(desc.urdf_path)  # absolute path keeps it loadable from tmp
    del raw_yaml["grasp_references"]["left_hand"]["fail2"]
    raw_yaml["standing"]["posture"]["left_kne"] = 0.3
    path = _write(tmp_path, raw_yaml)
    with pytest.raises(RobotDescriptionError) as err:
        load_robot(path)
    msg = str(err.value)
    assert "grasp_references.left_hand: missing 'fail2'" in msg and "left_kne" in msg
    raw_yaml["grasp_references"]["left_hand"]["fail2"] = [0.3, 0.3]
    del raw_yaml["standing"]["posture"]["left_kne"]
    raw_yaml["urdf"] = "nowhere.urdf"
    (tmp_path / "badbot" / "robot.yaml").write_text(yaml.safe_dump(raw_yaml))
    with pytest.raises(RobotDescriptionError, match="nowhere.urdf"):
        load_robot(path)


def test_unknown_robot_name_lists_known_ones():
    with pytest.raises(RobotDescriptionError, match="hrp2box"):
        load_robot("no_such_robot")


def test_robots_path_override_and_pure_python(tmp_path, monkeypatch, desc):
    import shutil
    import subprocess
    import sys

    shutil.copytree(desc.folder, tmp_path / "mybot")
    (tmp_path / "not_a_robot").mkdir()
    monkeypatch.setenv("CSGC_ROBOTS_PATH", str(tmp_path))
    assert list_robots() == ["mybot"]
    assert load_robot("mybot").urdf_path == (tmp_path / "mybot" / "hrp2box.urdf").resolve()
    code = (
        "import sys, csgc.robots; sys.exit(int('mujoco' in sys.modules or 'placo' in sys.modules))"
    )
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0


def test_torque_sensing_and_overload_settings(desc, urdf_joints):
    arm = [j for j in desc.joint_names if "shoulder" in j or "elbow" in j or "wrist" in j]
    assert desc.torque_joints == tuple(arm)  # joint_names order
    for j in desc.joint_names:  # the effort limits are the URDF's
        assert desc.effort_nm[j] == float(urdf_joints[j].find("limit").get("effort"))
    cfg = desc.joint_overload
    assert 0 < cfg.fraction <= 1 and cfg.hold_s > 0
    watched = desc.joints_matching(cfg.joints)
    assert set(watched) == {j for j in arm if "wrist" not in j}


@pytest.mark.parametrize("change, message", [
    (lambda r: r["joint_overload"].update(joints=["*_knee"]), "not torque-sensed"),
    (lambda r: r["joint_overload"].update(joints=["*_nothing"]), "matches no joint"),
    (lambda r: r["sensors"]["joint_torque"].update(joints=["*_nothing"]), "matches no joint"),
    (lambda r: r["joint_overload"].update(fraction=1.5), "joint_overload.fraction"),
    (lambda r: r["joint_overload"].update(hold_s=0), "joint_overload.hold_s"),
])
def test_bad_overload_settings_are_reported(tmp_path, raw_yaml, desc, change, message):
    raw_yaml["urdf"] = str(desc.urdf_path)
    change(raw_yaml)
    path = _write(tmp_path, raw_yaml)
    with pytest.raises(RobotDescriptionError) as err:
        load_robot(path)
    assert path in str(err.value) and message in str(err.value)
