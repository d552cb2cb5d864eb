"""A recorded run's world, rebuilt from its replay header and posed frame by frame.

:class:`ReplayScene` builds the world :func:`csgc.sim.world.build_world` built for the run
(same robot, objects with their ``sim:`` values, room; from ``replay.json``'s ``world``),
checks that its joints are the logged ones, then :meth:`ReplayScene.pose` writes a row's
``qpos`` and mocap poses into the model's data and runs ``mj_forward``. No physics is
stepped: what is drawn is what was logged.

A cart's slide joints follow its heading during a run (their axes are turned before each
physics step), which a freshly built model does not know; for every object whose root
body hangs on slide joints, :meth:`pose` solves those joints so that the root body's
origin is at its logged position (two Gauss-Newton steps; a slide moves the body along
its world axis ``xaxis``, so one step is exact when the slides precede the other joints).
An ``obstacle`` fault resizes its slot's box; the event log's ``fault_injected`` events
give the size from the time it was injected.
"""

from __future__ import annotations

import json
from typing import Any, Sequence

import numpy as np

from csgc.runtime.replay_log import Replay
from csgc.video import RenderError


def _rebuild_world(header: dict[str, Any]):
    from pydantic import TypeAdapter, ValidationError

    from csgc.robots import load_robot
    from csgc.sim.world import build_world
    from csgc.spec.models import Room, TaskObject

    spec = header.get("world") or {}
    try:
        objects = TypeAdapter(dict[str, TaskObject]).validate_json(
            json.dumps(spec.get("objects") or {}))
        room = (Room.model_validate_json(json.dumps(spec["room"]))
                if spec.get("room") is not None else None)
    except ValidationError as exc:
        raise RenderError(f"the replay header's world does not validate: "
                          f"{exc.errors()[0]['msg']}",
                          "the run was recorded by another csgc version") from None
    try:
        robot = load_robot(spec["robot"])
    except Exception as exc:  # noqa: BLE001 - a robot folder that is gone or changed
        raise RenderError(f"cannot load the run's robot {spec.get('robot')!r}: {exc}") from None
    return build_world(objects, robot, room=room,
                       physics_dt=float(spec.get("physics_dt_s", 0.002)))


class ReplayScene:
    """The world of a recorded run, posed at the replay's rows (module docstring).

    ``obstacles``: ``(t, slot, size_m)`` of every obstacle fault in run order (sim time s,
    slot name, full box sizes in m).
    """

    def __init__(self, replay: Replay,
                 obstacles: Sequence[tuple[float, str, Sequence[float]]] = ()) -> None:
        import mujoco

        self.replay = replay
        self.world = _rebuild_world(replay.header)
        self.model, self.data = self.world.model, self.world.data
        m = self.model
        logged = [(j["name"], j["qpos_adr"], j["qpos_size"]) for j in replay.header["joints"]]
        built = [(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) or f"#{j}",
                  int(m.jnt_qposadr[j]), 1 if m.jnt_type[j] >= 2 else (7 if m.jnt_type[j] == 0
                                                                         else 4))
                 for j in range(m.njnt)]
        if logged != built or m.nq != replay.qpos.shape[1]:
            raise RenderError("the rebuilt world's joints differ from the logged ones "
                              f"({m.nq} qpos vs {replay.qpos.shape[1]} logged)",
                              "the robot or object models changed since the run; render "
                              "with the csgc version that recorded it")
        self._quat_adr = [int(m.jnt_qposadr[j]) + (3 if m.jnt_type[j] == 0 else 0)
                          for j in range(m.njnt) if m.jnt_type[j] in (0, 1)]
        self._slides: list[tuple[str, int, list[int]]] = []
        for name, info in replay.header["objects"].items():
            body = m.body(info["root_body"]).id
            slides = [j for j in range(m.njnt)
                      if m.jnt_bodyid[j] == body and m.jnt_type[j] == 2]
            if slides:
                self._slides.append((name, body, slides))
        self._obstacles = sorted(obstacles, key=lambda o: o[0])
        self._sizes_applied: dict[str, tuple[float, ...]] = {}
        self.root_error_m = 0.0
        """Largest distance (m) between a posed object root and its logged position."""

    def pose(self, i: int) -> None:
        """Put the world in the state of replay row ``i`` and run ``mj_forward``."""
        import mujoco

        m, d, r = self.model, self.data, self.replay
        d.qpos[:] = r.qpos[i]
        for adr in self._quat_adr:  # float32 rounding: re-normalise the quaternions
            q = d.qpos[adr:adr + 4]
            n = float(np.linalg.norm(q))
            d.qpos[adr:adr + 4] = q / n if n > 0 else (1.0, 0.0, 0.0, 0.0)
        if m.nmocap:
            d.mocap_pos[:] = r.mocap_pos[i]
            d.mocap_quat[:] = r.mocap_quat[i]
        self._apply_obstacle_sizes(float(r.t[i]))
        if self._slides:
            self._fit_slides(i)
        mujoco.mj_forward(m, d)

    def _fit_slides(self, i: int) -> None:
        import mujoco

        m, d = self.model, self.data
        for _ in range(2):
            mujoco.mj_kinematics(m, d)
            for name, body, slides in self._slides:
                err = self.replay.object_pose[name][i, :3] - d.xpos[body]
                jac = np.stack([d.xaxis[j] for j in slides], axis=1)  # (3, n slides)
                step, *_ = np.linalg.lstsq(jac, err, rcond=None)
                for j, dq in zip(slides, step):
                    d.qpos[m.jnt_qposadr[j]] += dq
        mujoco.mj_kinematics(m, d)
        self.root_error_m = max(
            [self.root_error_m] + [float(np.linalg.norm(
                self.replay.object_pose[name][i, :3] - d.xpos[body]))
                for name, body, _ in self._slides])

    def _apply_obstacle_sizes(self, t: float) -> None:
        sizes: dict[str, tuple[float, ...]] = {}
        for t_fault, slot, size in self._obstacles:
            if t_fault <= t + 1e-9:
                sizes[slot] = tuple(float(s) for s in size)
        for slot, size in sizes.items():
            if self._sizes_applied.get(slot) == size:
                continue
            geom = self.model.geom(slot).id
            half = np.asarray(size, dtype=float) / 2
            self.model.geom_size[geom] = half
            self.model.geom_rbound[geom] = float(np.linalg.norm(half))
            self._sizes_applied[slot] = size

    # ------------------------------------------------------------------ what to look at
    OCCLUDER_MARGIN_M = 0.15
    OCCLUDER_RAYS_M = (0.0, -0.3, 0.3)
    """Rays start at the look-at point and 0.3 m to either side of it (across the view)."""

    def set_held(self, held: Sequence[str]) -> None:
        """The objects held now: they are in the picture, not in the camera's way."""
        self._held = tuple(held)

    def occluder(self, lookat: np.ndarray, azimuth_deg: float, elevation_deg: float) -> float:
        """Distance (m) from ``lookat`` (world) back along the camera's view rays (azimuth,
        elevation in deg, MuJoCo's free-camera convention; :data:`OCCLUDER_RAYS_M`) to the
        first geom that is not the robot's, not a held object's and not the floor, less
        :data:`OCCLUDER_MARGIN_M`; inf if the rays are clear (``mj_ray``, the data
        posed)."""
        import mujoco

        m, d = self.model, self.data
        if not hasattr(self, "_robot_root"):
            self._robot_root = int(m.body_rootid[self.world.robot.root_body_id])
            self._geomid = np.zeros(1, dtype=np.int32)
        ignore_roots = {self._robot_root}
        for name in getattr(self, "_held", ()):
            info = self.replay.header["objects"].get(name)
            if info is not None:
                ignore_roots.add(int(m.body_rootid[m.body(info["root_body"]).id]))
        az, el = np.radians(azimuth_deg), np.radians(elevation_deg)
        direction = -np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
        side = np.array([-np.sin(az), np.cos(az), 0.0])
        nearest = float("inf")
        for shift in self.OCCLUDER_RAYS_M:  # the robot's middle and its two sides
            start = np.asarray(lookat, dtype=float) + shift * side
            travelled = 0.0
            for _ in range(8):  # step past ignored geoms
                dist = mujoco.mj_ray(m, d, start, direction, None, 1, -1, self._geomid)
                if dist < 0:
                    break
                geom = int(self._geomid[0])
                body = int(m.geom_bodyid[geom])
                if int(m.body_rootid[body]) not in ignore_roots and m.geom_type[geom] != \
                        mujoco.mjtGeom.mjGEOM_PLANE:
                    nearest = min(nearest, travelled + dist - self.OCCLUDER_MARGIN_M)
                    break
                travelled += dist + 1e-3
                start = start + direction * (dist + 1e-3)
        return max(0.0, nearest)

    def robot_root(self) -> tuple[np.ndarray, float]:
        """The robot's root body position (m, world) and heading (rad, about z)."""
        b = self.world.robot.root_body_id
        R = self.data.xmat[b].reshape(3, 3)
        return self.data.xpos[b].copy(), float(np.arctan2(R[1, 0], R[0, 0]))

    def object_position(self, name: str) -> np.ndarray | None:
        """An object's root body position (m, world), None for an unknown name."""
        info = self.replay.header["objects"].get(name)
        if info is None:
            return None
        return self.data.xpos[self.model.body(info["root_body"]).id].copy()
