"""Did the task really reach its objective? Checked against the simulator's truth.

A task's ``success`` in the summary is the robot's own verdict: the graph reached
``final`` (its Transition Conditions judged the objective converged from its sensors).
This module adds what only the simulator can say, for evaluation: the true error of the
objective motion at the end of the task, and whether it is within the objective's
tolerances. Nothing here is ever handed back to the robot.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def _wrap_deg(a: float) -> float:
    return (a + 180.0) % 360.0 - 180.0


def objective_check(objective: Any, truth_start: dict, truth_end: dict,
                    all_truth_end: dict) -> dict[str, Any]:
    """True objective error of one task.

    Args:
        objective: the task's objective (spec model).
        truth_start / truth_end: the task object's truth at the task's start and end
            (``pose_xyz_yaw`` = [x, y, z, yaw_deg], ``hinge_deg``).
        all_truth_end: every object's truth at the end (for ``place_on``).
    Returns ``{"kind", "position_error_m", "angle_error_deg", "met"}`` (keys that do not
    apply are left out).
    """
    kind = objective.kind
    tol_m, tol_deg = float(objective.tolerance_m), float(objective.tolerance_deg)
    out: dict[str, Any] = {"kind": kind, "tolerance_m": tol_m, "tolerance_deg": tol_deg}
    p0 = truth_start.get("pose_xyz_yaw")
    p1 = truth_end.get("pose_xyz_yaw")
    if kind == "hinge_deg":
        err = abs(float(truth_end["hinge_deg"]) - float(objective.hinge_deg))
        out.update(angle_error_deg=err, met=err <= tol_deg)
        return out
    if kind == "place_on":
        support = all_truth_end[objective.place_on.object]["pose_xyz_yaw"]
        yaw = math.radians(support[3])
        c, s = math.cos(yaw), math.sin(yaw)
        off = np.asarray(objective.place_on.offset_xyz, dtype=float)
        target_xy = np.array(support[:2]) + np.array([c * off[0] - s * off[1],
                                                      s * off[0] + c * off[1]])
        pos_err = float(np.linalg.norm(np.array(p1[:2]) - target_xy))
        ang_err = abs(_wrap_deg(p1[3] - (support[3] + objective.place_on.yaw_deg)))
        lifted = float(p1[2]) > 0.05  # not on the floor: resting on something
        out.update(position_error_m=pos_err, angle_error_deg=ang_err, resting_above_floor=lifted,
                   tilt_deg=truth_end.get("tilt_deg"), met=lifted and pos_err <= tol_m)
        return out
    if kind == "pose":
        target = np.array(objective.pose.xyz[:2])
        target_yaw = objective.pose.yaw_deg
    elif kind == "move_by":
        mb = objective.move_by
        d = np.array(mb.xyz[:2], dtype=float)
        if mb.frame == "object":
            y0 = math.radians(p0[3])
            d = np.array([math.cos(y0) * d[0] - math.sin(y0) * d[1],
                          math.sin(y0) * d[0] + math.cos(y0) * d[1]])
        target = np.array(p0[:2]) + d
        target_yaw = p0[3] + mb.yaw_deg
    elif kind == "velocity":
        v = objective.velocity
        moved = float(np.linalg.norm(np.array(p1[:2]) - np.array(p0[:2])))
        expected = v.distance_m if v.distance_m is not None else \
            math.hypot(v.vx_mps, v.vy_mps) * float(v.after_s)
        err = abs(moved - expected)
        out.update(distance_m=moved, position_error_m=err, met=err <= tol_m)
        return out
    else:
        return {"kind": kind}
    pos_err = float(np.linalg.norm(np.array(p1[:2]) - target))
    ang_err = abs(_wrap_deg(p1[3] - target_yaw))
    out.update(position_error_m=pos_err, angle_error_deg=ang_err,
               met=pos_err <= tol_m and ang_err <= tol_deg)
    if "tilt_deg" in truth_end:
        out["tilt_deg"] = truth_end["tilt_deg"]
    return out
