"""The model is walkable: PlaCo's own walk pattern, played open loop on the MuJoCo servos.

This checks the robot (masses, frames, joint ranges, servo gains, soles), not the
Contact-force Controller: no feedback at all, so it is a lower bound on what the robot can do.
"""

from __future__ import annotations

import mujoco
import numpy as np
import placo
import pytest

from csgc.robots import load_robot
from csgc.sim.robot import apply_joint_targets, build_robot_only_model, set_initial_posture
from csgc.sim.sensors import read_sensors

pytestmark = pytest.mark.physics
STEP_M = 0.15
N_STEPS = 8
IK_DT = 0.01


def _walk_parameters(desc) -> placo.HumanoidParameters:
    p = placo.HumanoidParameters()
    p.single_support_duration = 0.7
    p.single_support_timesteps = 10
    p.double_support_ratio = 0.3
    p.startend_double_support_ratio = 1.5
    p.planned_timesteps = 48
    p.walk_com_height = desc.standing.com_height_m - 0.035
    p.walk_foot_height = 0.05
    p.walk_trunk_pitch = 0.0
    p.walk_foot_rise_ratio = 0.2
    p.foot_length = desc.foot.length_m
    p.foot_width = desc.foot.width_m
    p.feet_spacing = 0.18
    p.zmp_margin = 0.02
    return p


@pytest.fixture(scope="module")
def walked():
    desc = load_robot("hrp2box")
    robot = placo.HumanoidRobot(str(desc.urdf_path))
    robot.state.q[:] = 0.0
    robot.state.q[6] = 1.0  # xyzw identity
    for name, value in zip(desc.joint_names, desc.standing_q()):
        robot.set_joint(name, value)
    robot.update_kinematics()
    params = _walk_parameters(desc)
    solver = placo.KinematicsSolver(robot)
    solver.mask_fbase(False)
    solver.enable_joint_limits(True)
    tasks = placo.WalkTasks()
    tasks.initialize_tasks(solver, robot)
    upper = {
        n: v
        for n, v in zip(desc.joint_names, desc.standing_q())
        if not n.split("_")[1] in ("hip", "knee", "ankle")
    }
    posture = solver.add_joints_task()
    posture.set_joints(upper)
    posture.configure("upper_body", "soft", 1.0)
    tasks.reach_initial_pose(np.eye(4), params.feet_spacing, params.walk_com_height, 0.0)
    planned_start = robot.get_T_world_frame(desc.frames.trunk)[:3, 3].copy()
    planner = placo.FootstepsPlannerRepetitive(params)
    planner.configure(STEP_M, 0.0, 0.0, N_STEPS)
    footsteps = planner.plan(
        placo.HumanoidRobot_Side.left, robot.get_T_world_left(), robot.get_T_world_right()
    )
    supports = placo.FootstepsPlanner.make_supports(footsteps, 0.0, True, True, True)
    trajectory = placo.WalkPatternGenerator(robot, params).plan(supports, robot.com_world(), 0.0)

    model, handles = build_robot_only_model(desc)
    data = mujoco.MjData(model)

    def q_now():
        return np.array([robot.get_joint(n) for n in desc.joint_names])

    set_initial_posture(model, data, handles, q_now())
    start = data.xpos[handles.root_body_id].copy()
    substeps = round(IK_DT / model.opt.timestep)
    t, max_tilt, min_height = 0.0, 0.0, np.inf
    while t < trajectory.t_end + 1.0:
        tasks.update_tasks_from_trajectory(trajectory, min(t, trajectory.t_end))
        solver.solve(True)
        robot.update_kinematics()
        q = q_now()
        for _ in range(substeps):
            apply_joint_targets(data, handles, q)
            mujoco.mj_step(model, data)
        t += IK_DT
        rot = data.xmat[handles.root_body_id].reshape(3, 3)
        max_tilt = max(max_tilt, float(np.degrees(np.arccos(min(1.0, rot[2, 2])))))
        min_height = min(min_height, float(data.xpos[handles.root_body_id][2]))
    planned = robot.get_T_world_frame(desc.frames.trunk)[:3, 3] - planned_start
    travelled = data.xpos[handles.root_body_id] - start
    return desc, model, data, handles, planned, travelled, max_tilt, min_height


def test_walks_open_loop_without_falling(walked):
    desc, _, _, _, planned, travelled, max_tilt, min_height = walked
    assert min_height > desc.standing.trunk_height_m - 0.1
    assert max_tilt < 6.0
    assert planned[0] > 0.5  # the PlaCo plan: about STEP_M / 2 of trunk travel per step
    assert travelled[0] == pytest.approx(planned[0], rel=0.1)
    assert abs(travelled[1]) < 0.1


def test_stops_standing_on_both_feet(walked):
    _, model, data, handles = walked[:4]
    frame = read_sensors(model, data, handles)
    weight = float(model.body_subtreemass[handles.root_body_id]) * 9.81
    fz = frame.wrench["left_foot"][2], frame.wrench["right_foot"][2]
    assert sum(fz) == pytest.approx(weight, rel=0.03)
    assert min(fz) > 0.3 * weight
