"""The one URDF loads in PlaCo and in MuJoCo, and both see the same robot."""

from __future__ import annotations

import mujoco
import numpy as np
import placo
import pytest

from csgc.robots import HAND_NAMES, load_robot
from csgc.sim.robot import build_robot_only_model, set_initial_posture

pytestmark = pytest.mark.physics


@pytest.fixture(scope="module")
def desc():
    return load_robot("hrp2box")


@pytest.fixture(scope="module")
def placo_robot(desc):
    return placo.HumanoidRobot(str(desc.urdf_path))


@pytest.fixture(scope="module")
def mj(desc):
    model, handles = build_robot_only_model(desc)
    data = mujoco.MjData(model)
    set_initial_posture(model, data, handles)
    return model, data, handles


def _frames(desc):
    f = desc.frames
    sensors = [s.frame for s in desc.sensors.wrench.values()] + [desc.sensors.imu.frame]
    return [f.trunk, f.left_foot, f.right_foot, f.left_hand, f.right_hand, *sensors]


def test_mass_equal_in_both_and_in_range(placo_robot, mj):
    model = mj[0]
    mj_mass = float(model.body_subtreemass[mj[2].root_body_id])
    assert 55.0 <= placo_robot.total_mass() <= 60.0
    assert mj_mass == pytest.approx(placo_robot.total_mass(), abs=1e-6)
    assert float(model.body_subtreemass[0]) == pytest.approx(
        mj_mass, abs=1e-9
    )  # robot is all there is


def test_inertias_equal_in_both(placo_robot, mj):
    """Links that pinocchio keeps as a joint's sole massive body have the same mass properties."""
    model = mj[0]
    pin = placo_robot.model
    for link in ("trunk", "left_thigh_link", "right_forearm_link", "left_thumb_link"):
        inertia = pin.inertias[pin.frames[pin.getFrameId(link)].parentJoint]
        body = model.body(link).id
        assert inertia.mass == pytest.approx(model.body_mass[body], rel=1e-9)
        # MuJoCo stores the principal moments: compare the trace, invariant under rotation
        assert float(np.trace(inertia.inertia)) == pytest.approx(
            float(model.body_inertia[body].sum()), rel=1e-6
        )


def test_joint_counts_and_limits(placo_robot, mj, desc):
    model, _, handles = mj
    placo_joints = set(placo_robot.joint_names())
    all_joints = list(desc.joint_names) + list(desc.hand_joint_names)
    assert placo_joints == set(all_joints)
    assert model.nu == len(all_joints) == 32
    for name in all_joints:
        j = model.joint(name)
        assert model.jnt_limited[j.id], name
        lo, hi = j.range
        assert lo < hi
        pin_id = placo_robot.model.getJointId(name)
        qi = placo_robot.model.joints[pin_id].idx_q
        assert placo_robot.model.lowerPositionLimit[qi] == pytest.approx(lo)
        assert placo_robot.model.upperPositionLimit[qi] == pytest.approx(hi)
        assert 0 < placo_robot.model.effortLimit[placo_robot.model.joints[pin_id].idx_v] < 1e3
        act = model.actuator(name)
        assert act.forcerange[1] == pytest.approx(
            placo_robot.model.effortLimit[placo_robot.model.joints[pin_id].idx_v]
        )
        assert np.allclose(act.ctrlrange, j.range)
    assert model.jnt_type[model.joint(handles.free_joint).id] == mujoco.mjtJoint.mjJNT_FREE


def test_servo_gains_and_options(mj, desc):
    model = mj[0]
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.opt.timestep == pytest.approx(0.002)
    knee = model.actuator("left_knee")
    assert knee.gainprm[0] == pytest.approx(10000.0) and knee.biasprm[2] == pytest.approx(-150.0)
    elbow = model.actuator("right_elbow")
    assert elbow.gainprm[0] == pytest.approx(600.0) and elbow.biasprm[2] == pytest.approx(-20.0)
    assert model.dof_armature[model.joint("left_knee").dofadr[0]] == pytest.approx(0.2)


def _placo_pose(robot, desc, q_joints):
    robot.state.q[:] = 0.0
    robot.state.q[6] = 1.0  # pinocchio free-flyer quaternion is xyzw: identity
    for name, value in zip(desc.joint_names, q_joints):
        robot.set_joint(name, value)
    for hand in HAND_NAMES:
        for name, value in zip(desc.hands[hand].joints, desc.hands[hand].open):
            robot.set_joint(name, value)
    robot.update_kinematics()


def test_frames_exist_and_agree(placo_robot, mj, desc):
    """Every frame's pose relative to the trunk is the same in PlaCo and MuJoCo."""
    model, data, handles = mj
    q = np.array(desc.standing_q())
    q[desc.joint_names.index("left_shoulder_yaw")] = 0.4
    q[desc.joint_names.index("right_wrist_pitch")] = -0.3
    q[desc.joint_names.index("chest_yaw")] = 0.2
    _placo_pose(placo_robot, desc, q)
    set_initial_posture(model, data, handles, q)
    t_trunk_p = placo_robot.get_T_world_frame(desc.frames.trunk)
    root = handles.root_body_id
    r_trunk = data.xmat[root].reshape(3, 3)
    for frame in _frames(desc):
        t_p = np.linalg.inv(t_trunk_p) @ placo_robot.get_T_world_frame(frame)
        body = model.body(frame).id
        pos_m = r_trunk.T @ (data.xpos[body] - data.xpos[root])
        rot_m = r_trunk.T @ data.xmat[body].reshape(3, 3)
        assert np.allclose(t_p[:3, 3], pos_m, atol=1e-9), frame
        assert np.allclose(t_p[:3, :3], rot_m, atol=1e-9), frame
    set_initial_posture(model, data, handles)


def test_standing_posture_geometry(mj, desc):
    """Feet flat on the floor, trunk at the robot.yaml height, robot about 1.5 m tall."""
    model, data, handles = mj
    set_initial_posture(model, data, handles)
    for foot in (desc.frames.left_foot, desc.frames.right_foot):
        body = model.body(foot).id
        assert data.xpos[body][2] == pytest.approx(0.0, abs=1e-9)
        assert data.xmat[body].reshape(3, 3)[2, 2] == pytest.approx(1.0, abs=1e-9)
    assert data.xpos[handles.root_body_id][2] == pytest.approx(
        desc.standing.trunk_height_m, abs=5e-4
    )
    # top of the highest geom
    tops = []
    for g in range(model.ngeom):
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
            rot = data.geom_xmat[g].reshape(3, 3)
            tops.append(data.geom_xpos[g][2] + np.abs(rot[2]) @ model.geom_size[g])
    height = max(tops)
    assert 1.45 <= height <= 1.55
    # the sole box is 0.24 x 0.14 and its bottom face is at the sole frame
    sole = [
        g
        for g in range(model.ngeom)
        if model.geom_bodyid[g] == model.body("left_foot_link").id and model.geom_contype[g]
    ]
    assert len(sole) == 1
    assert np.allclose(2 * model.geom_size[sole[0]][:2], [desc.foot.length_m, desc.foot.width_m])
    assert data.geom_xpos[sole[0]][2] - model.geom_size[sole[0]][2] == pytest.approx(0.0, abs=1e-9)


def test_collision_filtering(mj):
    """Robot collision geoms collide with the world (contype bit 0) but not with each other."""
    model = mj[0]
    robot = [
        g
        for g in range(model.ngeom)
        if model.geom_bodyid[g] != 0 and (model.geom_contype[g] or model.geom_conaffinity[g])
    ]
    bodies = {model.body(model.geom_bodyid[g]).name for g in robot}
    assert {
        "left_foot_link",
        "right_foot_link",
        "left_hand_link",
        "left_thumb_link",
        "left_fingers_link",
        "left_forearm_link",
        "right_forearm_link",
    } <= bodies
    assert not any("thigh" in b or "shin" in b for b in bodies)
    for g1 in robot:
        for g2 in robot:
            assert not (model.geom_contype[g1] & model.geom_conaffinity[g2])
        assert model.geom_contype[g1] & 1 == 0 and model.geom_conaffinity[g1] & 1
    fingers = [g for g in robot if "thumb" in model.body(model.geom_bodyid[g]).name]
    assert all(model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE for g in fingers)


def test_com_height_matches_description(placo_robot, mj, desc):
    model, data, handles = mj
    set_initial_posture(model, data, handles)
    com = data.subtree_com[handles.root_body_id]
    assert com[2] == pytest.approx(desc.standing.com_height_m, abs=5e-4)
    _placo_pose(placo_robot, desc, desc.standing_q())
    com_p = placo_robot.com_world() - placo_robot.get_T_world_frame(desc.frames.left_foot)[:3, 3]
    assert com_p[2] == pytest.approx(desc.standing.com_height_m, abs=5e-4)
    # the COM stands over the middle of the support polygon (feet side by side)
    assert (
        abs(com[0] - data.xpos[model.body(desc.frames.left_foot).id][0]) < 0.02
        and abs(com[1]) < 1e-6
    )


def test_placo_whole_body_ik_uses_the_frames(desc):
    """PlaCo's kinematics solver holds both soles and moves the COM down: frames are usable."""
    robot = placo.HumanoidRobot(str(desc.urdf_path))
    _placo_pose(robot, desc, desc.standing_q())
    feet = {
        f: robot.get_T_world_frame(f).copy()
        for f in (desc.frames.left_foot, desc.frames.right_foot)
    }
    solver = placo.KinematicsSolver(robot)
    solver.mask_fbase(False)
    solver.enable_joint_limits(True)
    for name, pose in feet.items():
        solver.add_frame_task(name, pose).configure(name, "hard", 1.0, 1.0)
    target = robot.com_world() + np.array([0.01, 0.0, -0.04])
    solver.add_com_task(target).configure("com", "soft", 1.0)
    solver.add_orientation_task(desc.frames.trunk, np.eye(3)).configure("trunk", "soft", 1.0)
    for _ in range(30):
        solver.solve(True)
        robot.update_kinematics()
    assert np.linalg.norm(robot.com_world() - target) < 0.005
    for name, pose in feet.items():
        assert np.allclose(robot.get_T_world_frame(name), pose, atol=1e-5)
    assert (
        robot.get_joint("left_knee") > desc.standing.posture["left_knee"]
    )  # crouched to lower the COM


def test_two_prefixed_robots_in_one_world(desc):
    """add_robot prefixes every name, so a world may hold several robots side by side."""
    from csgc.sim.robot import add_floor, add_robot, compile_spec
    from csgc.sim.sensors import read_sensors

    spec = mujoco.MjSpec()
    add_floor(spec)
    a = add_robot(spec, desc, prefix="a/")
    b = add_robot(
        spec,
        desc,
        base_xyz=(0.0, 1.0, desc.standing.trunk_height_m),
        base_yaw=np.pi / 2,
        prefix="b/",
    )
    model = compile_spec(spec)
    a.bind(model)
    b.bind(model)
    assert model.nu == 2 * 32
    assert set(a.actuator_ids).isdisjoint(b.actuator_ids)
    data = mujoco.MjData(model)
    set_initial_posture(model, data, a)
    set_initial_posture(model, data, b)
    assert data.xpos[b.root_body_id][:2] == pytest.approx([0.0, 1.0], abs=1e-9)
    heading = data.xmat[b.root_body_id].reshape(3, 3)[:, 0]
    assert heading == pytest.approx([0.0, 1.0, 0.0], abs=1e-9)
    for _ in range(250):
        mujoco.mj_step(model, data)
    weight = float(model.body_subtreemass[a.root_body_id]) * 9.81
    for h in (a, b):
        frame = read_sensors(model, data, h)
        assert frame.wrench["left_foot"][2] + frame.wrench["right_foot"][2] == pytest.approx(
            weight, rel=0.03
        )
