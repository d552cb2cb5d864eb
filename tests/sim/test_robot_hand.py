"""Closing the fingers in MuJoCo lands on the grasp references computed from the hand geometry."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from csgc.robots import HAND_NAMES, load_robot
from csgc.sim.robot import (
    add_floor,
    add_robot,
    apply_hand_targets,
    apply_joint_targets,
    compile_spec,
    set_initial_posture,
)
from csgc.sim.sensors import read_sensors

pytestmark = pytest.mark.physics
TOL_RAD = 0.03  # finger angle tolerance against a reference


@pytest.fixture(scope="module")
def desc():
    return load_robot("hrp2box")


def _grasp_frames(desc):
    """World poses of both grasp frames with the robot standing at the origin."""
    spec = mujoco.MjSpec()
    add_floor(spec)
    handles = add_robot(spec, desc)
    model = compile_spec(spec)
    handles.bind(model)
    data = mujoco.MjData(model)
    set_initial_posture(model, data, handles)
    out = {}
    for hand in HAND_NAMES:
        body = model.body(getattr(desc.frames, hand)).id
        out[hand] = (data.xpos[body].copy(), data.xmat[body].reshape(3, 3).copy())
    return out


def _world_with_handles(desc, depth_offset: float, geom_type):
    """Robot standing plus one fixed handle per hand, on the hand's grasp axis.

    ``depth_offset`` (m) moves the handle centre beyond the grasp point along the approach
    axis (hand frame x); the handle axis is the hand frame y.
    """
    frames = _grasp_frames(desc)
    spec = mujoco.MjSpec()
    add_floor(spec)
    handles = add_robot(spec, desc)
    radius = desc.handle_diameter_m / 2
    for hand, (pos, rot) in frames.items():
        centre = pos + rot[:, 0] * depth_offset
        axis = rot[:, 1]
        spec.worldbody.add_geom(
            name=f"{hand}_handle",
            type=geom_type,
            size=[radius, 0.06, 0],
            fromto=np.concatenate([centre - 0.06 * axis, centre + 0.06 * axis]),
        )
    model = compile_spec(spec)
    return model, handles.bind(model)


def _close_hands(model, handles, desc, seconds=0.8):
    data = mujoco.MjData(model)
    set_initial_posture(model, data, handles)
    q = np.array(desc.standing_q())
    for _ in range(int(seconds / model.opt.timestep)):
        apply_joint_targets(data, handles, q)
        for hand in HAND_NAMES:
            apply_hand_targets(data, handles, hand, desc.hands[hand].closed)
        mujoco.mj_step(model, data)
    return read_sensors(model, data, handles)


def _assert_jaws_at(angles, reference) -> None:
    """The jaws' mean angle (the opening the handle's size sets) is the reference's, each
    jaw within 2 x TOL_RAD. On a handle fixed in the world the hand cannot slide to centre
    it: with the worlds' nearly rigid static friction (elliptic cones, impratio 10) the
    first jaw to touch keeps its contact point, and the jaws end up to ~0.035 rad apart."""
    angles, reference = np.asarray(angles, dtype=float), np.asarray(reference, dtype=float)
    assert abs(angles.mean() - reference.mean()) < TOL_RAD, (angles, reference)
    assert np.all(np.abs(angles - reference) < 2 * TOL_RAD), (angles, reference)


def _nearest(desc, hand, angles) -> str:
    refs = desc.grasp_references[hand]
    return min(refs, key=lambda name: np.linalg.norm(np.asarray(refs[name]) - angles))


@pytest.mark.parametrize(
    "geom_type", [mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_CAPSULE]
)
def test_fingers_stop_on_handle_at_success(desc, geom_type):
    model, handles = _world_with_handles(desc, 0.0, geom_type)
    frame = _close_hands(model, handles, desc)
    for hand in HAND_NAMES:
        _assert_jaws_at(frame.hand_q[hand], desc.grasp_references[hand]["success"])
        assert _nearest(desc, hand, frame.hand_q[hand]) == "success"
        # the squeeze is balanced across the jaws (sensor x = closing direction at zero pose),
        # while the tilted jaws draw the handle into the palm: the fixed handle pulls the
        # hand along the approach (sensor -z) with about 2 x grip x sin(angle)
        fx, _, fz = frame.wrench[hand][:3]
        assert abs(fx) < 3.0
        assert fz < -5.0


def test_fingers_on_handle_edge_stop_at_fail2(desc):
    """A handle beyond the fingertips' reach centre is caught on its edge by the tips only."""
    g = desc.hand_geometry
    theta = desc.grasp_references["left_hand"]["fail2"][0]
    rho = desc.handle_diameter_m / 2 + g.finger_radius_m
    depth = g.finger_length_m * np.cos(theta) - rho * np.sin(
        theta
    )  # handle centre beyond the hinges
    model, handles = _world_with_handles(
        desc, depth - g.hinge_to_grasp_m, mujoco.mjtGeom.mjGEOM_CYLINDER
    )
    frame = _close_hands(model, handles, desc)
    for hand in HAND_NAMES:
        _assert_jaws_at(frame.hand_q[hand], desc.grasp_references[hand]["fail2"])
        assert _nearest(desc, hand, frame.hand_q[hand]) == "fail2"


def test_fingers_close_on_air_at_fail1(desc):
    spec = mujoco.MjSpec()
    add_floor(spec)
    handles = add_robot(spec, desc)
    model = compile_spec(spec)
    handles.bind(model)
    frame = _close_hands(model, handles, desc)
    for hand in HAND_NAMES:
        assert frame.hand_q[hand] == pytest.approx(
            desc.grasp_references[hand]["fail1"], abs=TOL_RAD
        )
        assert _nearest(desc, hand, frame.hand_q[hand]) == "fail1"
