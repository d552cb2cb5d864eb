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


def task_objective_check(kind: str, objective: Any, truth_start: dict, truth_end: dict,
                         all_truth_end: dict) -> dict[str, Any]:
    """The objective check of a task on an object of ``kind``: the kind's own
    ``objective_check`` (its bundle in :mod:`csgc.object_kinds`), else
    :func:`objective_check`; same arguments and result."""
    from csgc import object_kinds

    check = object_kinds.get(kind).objective_check_function() or objective_check
    return check(objective, truth_start, truth_end, all_truth_end)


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


# --- the truth of every estimate -------------------------------------------------------

#: Speed (m/s) of the pushed object's grip point above which a sample counts as moving
#: for the resistance force's truth (the resistance estimator's ``min_speed_m_s``).
MOVING_MPS = 0.03
#: Yaw rate (rad/s) above which a sample counts as turning for the Coulomb moment's truth
#: (the resistance estimator's ``min_turn_rate_rad_s``).
TURNING_RAD_S = 0.02

#: Estimate keys whose truth is another truth key, read when the estimate is published.
TRUTH_ALIASES: dict[str, str] = {"inclination_deg": "tilt_deg"}


class EstimateTruth:
    """The simulator's truth for every estimate one task publishes.

    The runtime feeds it the task object's truth (``csgc.sim.truth``) at every logged
    sample (:meth:`observe`) and at every ``estimate`` event (:meth:`published`); it
    keeps, per estimate key, the truth that belongs to the last published value:

    - a key the object's truth has (``mass_kg``, ``com_m``, the cart's
      ``resistance_force_n``, the door's ``hinge_deg`` ...): its value when published;
    - ``inclination_deg``: the object's true ``tilt_deg`` (deg from vertical) when
      published (the estimator measures the tilt since the hands closed on an upright
      object);
    - ``pivot_inclination_deg`` (the largest inclination of a pivot's tilt): the largest
      true ``tilt_deg`` seen in the publishing phase's visit;
    - ``com_root_m``: the COM in the true root-link frame (``robot_frame_truth``);
    - ``resistance_force_n`` of an object without a resistance parameter (the shelf):
      the mean of the static environment's horizontal force against the motion,
      ``-F_env . v_hat`` (N), over the samples of the publishing phase (all its visits)
      where the grip point moves faster than :data:`MOVING_MPS`; ``resistance_moment_nm``
      likewise from ``env_moment_z_nm``: with the estimate's moment model ``coulomb``,
      ``-M_env sign(yaw rate)`` over the samples turning faster than
      :data:`TURNING_RAD_S`; ``steady``, ``-M_env`` (the moment the hands apply about +z)
      over the moving samples.

    Nothing here is handed to the robot.
    """

    def __init__(self) -> None:
        self.truth: dict[str, Any] = {}
        self.truth_t: dict[str, float] = {}
        self._phase: str | None = None
        self._phase_max_tilt = -math.inf
        # per phase name: [sum F, n moving, sum M steady, sum M coulomb, n turning]
        self._push: dict[str, list[float]] = {}

    def observe(self, t: float, phase: str | None, truth: dict) -> None:  # noqa: ARG002
        """One logged sample of the task object's truth while ``phase`` runs."""
        if phase != self._phase:
            self._phase, self._phase_max_tilt = phase, -math.inf
        tilt = truth.get("tilt_deg")
        if tilt is not None:
            self._phase_max_tilt = max(self._phase_max_tilt, float(tilt))
        if phase is None or truth.get("env_force_world_n") is None:
            return
        acc = self._push.setdefault(phase, [0.0, 0, 0.0, 0.0, 0])
        v = np.asarray(truth["grip_velocity_world_mps"], dtype=float)[:2]
        speed = float(np.linalg.norm(v))
        f = np.asarray(truth["env_force_world_n"], dtype=float)[:2]
        m = float(truth["env_moment_z_nm"])
        if speed > MOVING_MPS:
            acc[0] += -float(f @ (v / speed))
            acc[1] += 1
            acc[2] += -m
        rate = float(truth.get("yaw_rate_rad_s", 0.0))
        if abs(rate) > TURNING_RAD_S:
            acc[3] += -m * math.copysign(1.0, rate)
            acc[4] += 1

    def published(self, t: float, phase: str | None, values: dict, truth: dict,
                  robot_frame: dict | None = None, moment_model: str | None = None) -> None:
        """An ``estimate`` event at sim time ``t`` (s): take the truth of its keys."""
        robot_frame = robot_frame or {}
        for key in values:
            value = self._truth_of(key, phase, truth, robot_frame, moment_model)
            if value is not None:
                self.truth[key] = value
                self.truth_t[key] = float(t)

    def _truth_of(self, key: str, phase: str | None, truth: dict, robot_frame: dict,
                  moment_model: str | None) -> Any:
        if truth.get(key) is not None:
            return truth[key]
        if key in TRUTH_ALIASES:
            return truth.get(TRUTH_ALIASES[key])
        if key in robot_frame:
            return robot_frame[key]
        if key == "pivot_inclination_deg" and math.isfinite(self._phase_max_tilt):
            return self._phase_max_tilt
        acc = self._push.get(phase or "")
        if acc is None:
            return None
        if key == "resistance_force_n" and acc[1] > 0:
            return acc[0] / acc[1]
        if key == "resistance_moment_nm":
            if moment_model == "coulomb" and acc[4] > 0:
                return acc[3] / acc[4]
            if moment_model == "steady" and acc[1] > 0:
                return acc[2] / acc[1]
        return None


def estimate_errors(estimates: dict, truth: dict) -> dict[str, Any]:
    """Absolute and relative error of every estimate that has a truth under its key.

    ``abs`` is the Euclidean norm of ``estimate - truth`` (the estimate's unit), ``rel``
    that divided by the truth's norm (None for a zero truth). Non-numeric estimates and
    shape mismatches are left out.
    """
    out = {}
    for key, est in estimates.items():
        if key not in truth or truth[key] is None or isinstance(est, (str, bool, dict)) \
                or est is None:
            continue
        try:
            e, tr = np.asarray(est, dtype=float), np.asarray(truth[key], dtype=float)
        except (TypeError, ValueError):
            continue
        if e.shape != tr.shape:
            continue
        abs_err = float(np.linalg.norm(e - tr))
        norm = float(np.linalg.norm(tr))
        out[key] = {"abs": abs_err, "rel": abs_err / norm if norm > 1e-12 else None}
    return out


def nearest_obstacle_point(xy, obstacles) -> list[float]:
    """The point (x, y) (m, world) of the placed obstacles' footprints nearest to ``xy``:
    the truth of an estimated obstacle contact point, whose error is then its distance
    to the nearest obstacle (0 on or inside one). ``obstacles``: the ``fault_injected``
    records of ``obstacle`` faults (``xyz`` the bottom centre, ``yaw_deg``, ``size_m``)."""
    p = np.asarray(xy, dtype=float)[:2]
    best, best_d = None, math.inf
    for ob in obstacles:
        c = np.asarray(ob["xyz"], dtype=float)[:2]
        yaw = math.radians(float(ob.get("yaw_deg", 0.0)))
        R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
        h = np.asarray(ob["size_m"], dtype=float)[:2] / 2
        q = np.clip(R.T @ (p - c), -h, h)
        point = c + R @ q
        d = float(np.linalg.norm(point - p))
        if d < best_d:
            best, best_d = point, d
    return [float(v) for v in best]


def _footprint_corners(pose_xyz_yaw, size_m) -> np.ndarray:
    """(4, 2) world corners of a ``size_m`` footprint about a pose ``[x, y, z, yaw_deg]``."""
    x, y, _, yaw_deg = pose_xyz_yaw
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    hx, hy = float(size_m[0]) / 2.0, float(size_m[1]) / 2.0
    local = np.array([[hx, hy], [hx, -hy], [-hx, -hy], [-hx, hy]])
    return np.array([x, y]) + local @ np.array([[c, s], [-s, c]])


def _inside_footprint(xy, pose_xyz_yaw, size_m) -> bool:
    x, y, _, yaw_deg = pose_xyz_yaw
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    dx, dy = float(xy[0]) - x, float(xy[1]) - y
    u, v = c * dx + s * dy, -s * dx + c * dy
    return abs(u) <= float(size_m[0]) / 2.0 and abs(v) <= float(size_m[1]) / 2.0


def loads_and_room_check(name: str, size_m, truth_start: dict[str, dict],
                         truth_end: dict[str, dict], room=None,
                         wall_thickness_m: float = 0.1) -> dict[str, Any]:
    """What the task's object carried and where it ended, from the simulator's truth.

    Args:
        name: the task's object; ``size_m`` its footprint (x, y) (m).
        truth_start / truth_end: every object's truth at the task's start and end.
        room: the task file's room (``min_xy_m``, ``max_xy_m``) or None.
    Returns ``{"loads": {other: kept}}`` for every object that rested on it at the start
    (above the floor, over its footprint) and whether it still does at the end, and with
    a room ``"outside_room"``: the footprint wholly beyond a wall's outer face.
    """
    out: dict[str, Any] = {}
    p0, p1 = truth_start.get(name, {}).get("pose_xyz_yaw"), truth_end.get(name, {}).get("pose_xyz_yaw")
    if p0 is None or p1 is None or size_m is None:
        return out
    loads = {}
    for other, tr in truth_start.items():
        q0 = tr.get("pose_xyz_yaw")
        if other == name or q0 is None or float(q0[2]) <= 0.05:
            continue
        if _inside_footprint(q0[:2], p0, size_m):
            q1 = truth_end.get(other, {}).get("pose_xyz_yaw")
            loads[other] = bool(q1 is not None and float(q1[2]) > 0.05
                                and _inside_footprint(q1[:2], p1, size_m))
    if loads:
        out["loads"] = loads
    if room is not None:
        (x0, y0), (x1, y1) = room.min_xy_m, room.max_xy_m
        h = wall_thickness_m / 2.0
        corners = _footprint_corners(p1, size_m)
        out["outside_room"] = bool(np.all(corners[:, 0] > x1 + h) or np.all(corners[:, 0] < x0 - h)
                                   or np.all(corners[:, 1] > y1 + h) or np.all(corners[:, 1] < y0 - h))
    return out
