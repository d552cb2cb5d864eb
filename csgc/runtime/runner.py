"""``csgc run``: execute a compiled task file on the simulated humanoid.

One world (MuJoCo) and one Contact-force Controller for the whole file; the tasks run in
file order and the world carries over between them. Each control tick:

1. read the sensors (:meth:`World.sensors`: readings only);
2. the executor ticks the current phase's strategy (estimators, Motion Generator,
   Transition Condition; Sec. V-A);
3. the controller turns its inputs into joint and finger targets;
4. the world steps the physics ``substeps`` times.

The run directory (events, time series, summary) is written as it goes (see
:mod:`csgc.runtime.run_log`). Ground truth is read here only for the summary's
``truth`` entries and the evaluation series, never handed to a strategy.
"""

from __future__ import annotations

import dataclasses
import math
import signal
import time
from typing import Any, Callable

import numpy as np

from csgc.control.errors import ControllerError
from csgc.plan import Plan, TaskPlan
from csgc.runtime.context import PhaseContext
from csgc.runtime.evaluation import (EstimateTruth, estimate_errors, loads_and_room_check,
                                     nearest_obstacle_point, task_objective_check)
from csgc.runtime.executor import TaskExecutor, TaskResult
from csgc.runtime.fault_schedule import FaultSchedule
from csgc.runtime.run_log import RunLog
from csgc.runtime.run_options import Progress, RunOptions

FALL_TILT_DEG = 40.0
"""A trunk tilt beyond this (from the IMU) is a fall."""


PROGRESS_REFRESH_S = 0.5
"""Wall time (s) between two measurements of the objective's progress."""


class Interrupted(BaseException):
    """Raised inside the loop when SIGINT/SIGTERM arrives. A BaseException (like
    KeyboardInterrupt): arriving during the whole-body solve, an ``Exception`` was caught
    there and turned into a solver failure (the run then ended as a failed task, exit 3
    instead of 130: the SIGTERM test's flake under load)."""


def imu_tilt_deg(quat_wxyz: np.ndarray) -> float:
    """Angle between the trunk z axis and the world vertical (deg), from the IMU."""
    w, x, y, z = quat_wxyz
    up_z = 1.0 - 2.0 * (x * x + y * y)
    return math.degrees(math.acos(max(-1.0, min(1.0, up_z))))


MAP_EVERY_TICKS = 10
"""The odometry map takes in the heading drift every this many control ticks (50 Hz)."""


class Runner:
    """Builds the world and the controller for a plan and runs its tasks."""

    def __init__(self, plan: Plan, loaded_model: Any, options: RunOptions,
                 on_progress: Callable[[Progress], None] | None = None,
                 viewer: bool = False) -> None:
        from csgc.control.controller import ContactForceController
        from csgc.robots import load_robot
        from csgc.sim.world import build_world
        from csgc.strategies import REGISTRY

        self.plan = plan
        self.model = loaded_model
        self.opts = options
        self.on_progress = on_progress or (lambda p: None)
        self.registry = REGISTRY
        settings = plan.settings or {}
        self.control_dt = 1.0 / float(settings.get("control_hz", 500.0))
        physics_dt = float(settings.get("physics_dt_s", 0.002))
        self.substeps = max(1, int(round(self.control_dt / physics_dt)))
        self.robot = load_robot(plan.robot)
        noise = None
        #: the sensor noise model's figures (``csgc.sim.noise.NoiseConfig.figures``), or
        #: None without ``sensor_noise``: in the run's first event and the summary
        self.noise_figures: dict[str, float] | None = None
        if options.sensor_noise:
            from csgc.sim.noise import NoiseConfig, SensorNoise

            noise = SensorNoise(NoiseConfig.datasheet(), options.seed)
            self.noise_figures = noise.config.figures()
        self.world = build_world(loaded_model.objects, self.robot, room=loaded_model.room,
                                 physics_dt=physics_dt, seed=options.seed, noise=noise)
        from csgc.sim.contact_ledger import ContactLedger

        #: truth: which objects touched what, when (evaluation only, ``contacts_truth``)
        self.contacts = ContactLedger(
            self.world.model, {n: b.bodies for n, b in self.world.objects.items()},
            ignore_bodies=(self.world.robot.root_body,) if self.world.robot else ())
        self.controller = ContactForceController(self.robot, self.control_dt)
        self.log = RunLog(options.out_dir)
        from csgc.runtime.replay_log import ReplayRecorder

        self.replay = ReplayRecorder(options.out_dir, self.world, loaded_model,
                                     options.replay_hz, run_log=self.log)
        self.faults = FaultSchedule(loaded_model.faults, self.world,
                                    {t.name: (t.object, _grasping_hands(t)) for t in plan.tasks},
                                    self._emit)
        self.progress = Progress(n_tasks=len(self._selected_tasks()))
        self.listeners: list[Any] = []
        from csgc.strategies.kinds import ObjectBelief

        self.beliefs = {name: ObjectBelief.from_model(obj.known_model())
                        for name, obj in loaded_model.objects.items()}
        from csgc.estimators.object_pose import SightingLog

        self.sightings = SightingLog()
        from csgc.strategies.odometry_map import OdometryMap

        self.odometry_map = OdometryMap()
        self._map_tick = 0
        self.results: list[TaskResult] = []
        self.objective_checks: dict[str, dict] = {}
        self.task_estimates: dict[str, dict] = {}
        #: per task: the truth of each published estimate, taken when it was published
        self.estimate_truths: dict[str, EstimateTruth] = {}
        self._placed_obstacles: list[dict[str, Any]] = []  # obstacle faults (evaluation)
        self._logged_estimators: set[tuple[str, str]] = set()
        self.task_span_s: dict[str, tuple[float, float]] = {}
        """Each finished task's start and end (sim time, s)."""
        self.task_truth: dict[str, dict] = {}
        """Each finished task's object truth at the task's end (a cart's resistance
        changes once a basket is put on it: task 1's truth is not the run's end)."""
        self.fell = False
        #: set when the world was not at rest before the first task (the run is refused)
        self.refused: Exception | None = None
        self.controller_failed = False
        self.interrupted = False
        self._wall0 = time.monotonic()
        self._next_log_t = 0.0
        self.viewer = None
        self._viewer_last = 0.0
        if viewer:
            import mujoco.viewer

            self.viewer = mujoco.viewer.launch_passive(self.world.model, self.world.data)

    def add_listener(self, listener: Any) -> None:
        """Have ``listener`` (:class:`csgc.runtime.run_listener.RunListener`) watch the run:
        started now on the built world, then told of everything the run directory gets."""
        listener.start(self.world, self.plan.to_json_dict())
        self.listeners.append(listener)
        self.log.listeners.append(listener)
        self.replay.listeners.append(listener)

    def _selected_tasks(self) -> list[TaskPlan]:
        if not self.opts.tasks:
            return list(self.plan.tasks)
        return [t for t in self.plan.tasks if t.name in set(self.opts.tasks)]

    # ------------------------------------------------------------------ the run
    def run(self) -> dict[str, Any]:
        """Run every selected task; returns the summary (also in summary.json)."""
        previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}

        def stop(signum, frame):  # noqa: ARG001
            raise Interrupted(signal.Signals(signum).name)

        for s in previous:
            signal.signal(s, stop)
        try:
            self._settle()
            self.log.write_plan(self.plan.to_json_dict())
            self.log.write_summary(self._summary(status="running"))
            for i, task in enumerate(self._selected_tasks()):
                self.progress.task, self.progress.task_index = task.name, i + 1
                result = self._run_task(task)
                self.results.append(result)
                self.log.write_summary(self._summary(status="running"))
                if self.fell or self.controller_failed:
                    break
                if not result.success and not self.opts.keep_going:
                    self._emit(self.world.time, "run_stopped", after_task=task.name,
                               reason="task failed (run with --keep-going to go on)")
                    break
        except Interrupted as exc:
            self.interrupted = True
            self.log.event(self.world.time, "interrupted", signal=str(exc))
        finally:
            for s, h in previous.items():
                signal.signal(s, h)
            summary = self._summary(status="interrupted" if self.interrupted else
                                    "refused" if self.refused is not None else "finished")
            self.log.write_summary(summary)
            self.log.close()
            self.replay.close()
            from csgc.runtime.run_listener import notify

            notify(self.listeners, "close")
            if self.viewer is not None:
                self.viewer.close()
        return summary

    def _settle(self) -> None:
        """Let the world settle with the robot standing (:data:`csgc.sim.rest_check.SETTLE_S`);
        refuse a world whose objects moved meanwhile (:class:`WorldNotAtRest`); zero the
        wrist F/T sensors (hands free and still) and reset the controller."""
        from csgc.sim.rest_check import SETTLE_S, WorldNotAtRest, motions_since, rest_poses

        before = rest_poses(self.world)
        offsets = self.controller.wrist_offsets
        for _ in range(int(round(SETTLE_S / self.control_dt))):
            self.world.step(None, None, self.substeps)
            offsets.correct(self.world.sensors())  # the readings the zeroing averages
        moved = [m for m in motions_since(self.world, before) if not m.at_rest]
        if moved:
            self.log.event(self.world.time, "world_not_at_rest", settle_s=SETTLE_S, objects={
                m.name: {"moved_m": m.moved_m, "drop_m": m.drop_m, "tilt_deg": m.tilt_deg,
                         "turn_deg": m.turn_deg, "hint": m.hint()} for m in moved})
            self.refused = WorldNotAtRest(moved, SETTLE_S)
            raise self.refused
        zeroed = offsets.zero(offsets.hands, self.world.time)
        frame = offsets.corrected_last()
        q_servo = self.world.data.ctrl[self.world.robot.actuator_ids].copy()  # commands
        self.controller.reset(frame, start_pose=(0.0, 0.0, 0.0), q_servo=q_servo)
        self.log.event(self.world.time, "run_started", file=self.plan.source,
                       robot=self.plan.robot, seed=self.opts.seed,
                       sensor_noise=self.noise_figures)
        self.log.event(self.world.time, "wrist_zeroed", task=None, offsets=zeroed)
        self.replay.maybe_record(self.world.time)

    def _tick_until_done(self, ctx: PhaseContext, task: TaskPlan,
                         executor: TaskExecutor) -> TaskResult:
        """The control loop of one task: sensors, faults, the executor's tick, the
        controller, the physics, the log, until the task has a result. A stop request
        (:class:`Interrupted`) lets the running phase exit, then propagates."""
        result = None
        try:
            while result is None:
                ctx.t, ctx.frame = self.world.time, self.controller.wrist_offsets.correct(
                    self.world.sensors())  # zeroed wrists (csgc.control.wrist_offsets)
                self.faults.tick(ctx.t, task.name, executor.current_phase)
                result = executor.tick(ctx.t)
                try:
                    q = self.controller.step(ctx.frame)
                except ControllerError as exc:
                    # the robot cannot be driven on: end the task (and the run) with the evidence
                    self._emit(ctx.t, "controller_failed", task=task.name,
                               phase=executor.current_phase, error=str(exc))
                    self.controller_failed = True
                    result = executor.abort(ctx.t, f"controller failed in phase "
                                            f"'{executor.current_phase}': {exc}")
                    break
                self._record_sightings(ctx.t)
                self._update_odometry_map(ctx, task, executor.current_phase)
                events = self.world.step(q, self.controller.finger_targets(), self.substeps)
                for ev in events:  # simulator-side firm-grasp switches, for the log only
                    info = ev.as_dict()
                    self._emit(info.pop("t"), "sim_grasp", **info)
                self.contacts.observe(self.world.data)
                self._log_sample(ctx, task)
                self.replay.maybe_record(self.world.time)
                self._report_progress(executor.current_phase or "")
                self._sync_viewer()
        except Interrupted:
            executor.interrupt(self.world.time)  # the phase running exits
            raise
        return result

    def _run_task(self, task: TaskPlan) -> TaskResult:
        objects = {name: self.model.objects[name].known_model() for name in self.model.objects}
        objective = next(t for t in self.model.tasks if t.name == task.name).objective
        ctx = PhaseContext(task=task, robot=self.robot, port=self.controller.port,
                           objects=objects, objective=objective, emit=self._emit,
                           beliefs=self.beliefs, room=self.model.room,
                           sightings=self.sightings, odometry_map=self.odometry_map)
        ctx.t, ctx.frame = self.world.time, self.controller.wrist_offsets.correct(
            self.world.sensors())
        self._ctx = ctx
        self.estimate_truths[task.name] = EstimateTruth()
        limits = self.opts.limits
        if getattr(objective, "time_limit_s", None):
            limits = dataclasses.replace(limits, task_time_limit_s=float(objective.time_limit_s))
        from csgc.strategies.grasp_attempts import not_found_explanation

        executor = TaskExecutor(task, self._make_strategy, ctx, self._emit, limits,
                                fell=lambda: self._check_fall(ctx.frame),
                                explain=lambda: not_found_explanation(ctx.memory, task.object))
        truth_start_all = self.world.truth()
        truth_start = truth_start_all.get(task.object, {})
        from csgc.runtime.objective_progress import ObjectiveProgress

        self._objective_progress = ObjectiveProgress(objective, task.object, truth_start,
                                                   kind=objects[task.object]["kind"])
        self._phase_order = [p.name for p in task.phases]
        self._progress_refresh = -math.inf
        self.progress.n_phases, self.progress.visits = len(task.phases), 0
        self.progress.to_go, self.progress.task_fraction = "", None
        self.progress.estimates, self.progress.phase = {}, ""
        executor.start(ctx.t)
        t_task_start = ctx.t
        result = self._tick_until_done(ctx, task, executor)
        self.task_span_s[task.name] = (t_task_start, self.world.time)
        self.task_estimates[task.name] = dict(ctx.estimates)
        truth_end = self.world.truth()
        self.task_truth[task.name] = truth_end.get(task.object, {})
        self.objective_checks[task.name] = task_objective_check(
            objects[task.object]["kind"], objective, truth_start,
            truth_end.get(task.object, {}), truth_end)
        carried = loads_and_room_check(task.object, objects[task.object].get("size_m"),
                                       truth_start_all, truth_end, self.model.room)
        if carried:
            check = self.objective_checks[task.name]
            check.update(carried)
            if "met" in check and not all(carried.get("loads", {}).values()):
                check["met"] = False  # what it carried fell off on the way
        self._emit(self.world.time, "objective_check", task=task.name,
                   **self.objective_checks[task.name])
        return result

    def _record_sightings(self, t: float) -> None:
        """The head camera's image of now, if one is due, into the sighting log (posed by
        the camera pose the controller just estimated)."""
        seen = self.world.sightings()
        if seen:
            T = self.controller.camera_pose()
            if T is not None:
                self.sightings.add(t, seen, T, standing=not self.controller.walking)

    def _update_odometry_map(self, ctx: PhaseContext, task: TaskPlan, phase: str | None) -> None:
        """Every ``MAP_EVERY_TICKS`` ticks: the heading drift measured now into the odometry
        map (the beliefs of the objects not in the hands turn with it)."""
        from csgc.strategies.odometry_map import phase_holds_object

        self._map_tick += 1
        if self._map_tick % MAP_EVERY_TICKS:
            return
        self.odometry_map.update(ctx, held=task.object if phase_holds_object(phase) else None)

    def _make_strategy(self, phase):
        return self.registry.get(phase.strategy)()

    def _check_fall(self, frame) -> bool:
        if imu_tilt_deg(np.asarray(frame.imu_quat_wxyz)) > FALL_TILT_DEG:
            self.fell = True
        return self.fell

    def _emit(self, t: float, type_: str, **fields: Any) -> None:
        self.log.event(t, type_, **fields)
        if type_ == "fault_injected" and fields.get("fault") == "obstacle":
            self._placed_obstacles.append(fields)
        if type_ == "estimate" and fields.get("task") in self.estimate_truths:
            self._take_estimate_truth(t, fields)

    def _take_estimate_truth(self, t: float, fields: dict[str, Any]) -> None:
        """The truth of a just-published estimate, read now (evaluation only)."""
        from csgc.sim.truth import object_truth, robot_frame_truth

        name = fields["task"]
        obj = self.plan.task(name).object
        truth = object_truth(self.world, obj)
        values = {k: v for k, v in fields.items() if k not in ("task", "phase")}
        model = values.get("resistance_moment_model") or \
            self.task_estimates.get(name, {}).get("resistance_moment_model")
        self.estimate_truths[name].published(
            t, fields.get("phase"), values, truth, robot_frame_truth(self.world, obj, truth),
            moment_model=model)
        if "obstacle_xy_m" in values and self._placed_obstacles:
            # the truth of an obstacle's contact point: the nearest point of the placed
            # obstacles' footprints (its error: how far off the obstacle the estimate is)
            self.estimate_truths[name].truth["obstacle_xy_m"] = nearest_obstacle_point(
                values["obstacle_xy_m"], self._placed_obstacles)
            self.estimate_truths[name].truth_t["obstacle_xy_m"] = float(t)

    def _log_sample(self, ctx: PhaseContext, task: TaskPlan) -> None:
        t = self.world.time
        if t + 1e-9 < self._next_log_t:
            return
        self._next_log_t = t + self.opts.log_every_s
        f = ctx.frame
        for key, w in f.wrench.items():
            self.log.sample(f"wrench_{key}", t, w)
        for hand, q in f.hand_q.items():
            self.log.sample(f"fingers_{hand}", t, q)
        self.log.sample("imu_tilt_deg", t, [imu_tilt_deg(np.asarray(f.imu_quat_wxyz))])
        status = self.controller.status
        self.log.sample("com_ref", t, status.com_ref)
        self.log.sample("com_meas", t, status.com_meas)
        if status.zmp_meas is not None:
            self.log.sample("zmp_meas", t, status.zmp_meas)
        phase_index = next((i for i, p in enumerate(task.phases) if ctx.phase is not None
                            and p.name == ctx.phase.name), -1)
        self.log.sample(f"phase_index/{task.name}", t, [phase_index])
        for key, value in ctx.estimates.items():
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                self.log.sample(f"estimate/{task.name}/{key}", t, [value])
        self._log_estimators(ctx, task, t)
        from csgc.sim.truth import object_truth

        truth = object_truth(self.world, task.object)
        for key in ("pose_xyz_yaw", "hinge_deg", "tilt_deg"):
            if key in truth and truth[key] is not None:
                self.log.sample(f"truth/{task.object}/{key}", t, truth[key])
        tracker = self.estimate_truths.get(task.name)
        if tracker is not None:
            tracker.observe(t, ctx.phase.name if ctx.phase is not None else None, truth)

    def _log_estimators(self, ctx: PhaseContext, task: TaskPlan, t: float) -> None:
        """The live output of every estimator the task created, as time series
        ``estimator/<task>/<estimator>/<key>`` (scalars only), and once per estimator an
        ``estimator_params`` event with its numeric settings (thresholds...)."""
        for name, est in ctx.estimators.items():
            if (task.name, name) not in self._logged_estimators:
                self._logged_estimators.add((task.name, name))
                params = {k: v for k, v in vars(est).items() if not k.startswith("_")
                          and isinstance(v, (int, float)) and not isinstance(v, bool)}
                self._emit(t, "estimator_params", task=task.name, estimator=name,
                           params=params)
            try:
                values = est.estimate()
            except Exception:  # noqa: BLE001 - an estimator not ready yet logs nothing
                continue
            for key, value in values.items():
                if isinstance(value, (int, float)) and not isinstance(value, bool) \
                        and math.isfinite(value):
                    self.log.sample(f"estimator/{task.name}/{name}/{key}", t, [value])

    def _sync_viewer(self) -> None:
        if self.viewer is None:
            return
        now = time.monotonic()
        if now - self._viewer_last > 1.0 / 30.0:
            self.viewer.sync()
            self._viewer_last = now

    def _report_progress(self, phase: str) -> None:
        p = self.progress
        if phase != p.phase:
            p.visits += 1
            p.phase_index = (self._phase_order.index(phase) + 1
                             if phase in self._phase_order else 0)
        p.phase, p.sim_time_s = phase, self.world.time
        now = time.monotonic()
        p.wall_time_s = now - self._wall0
        if now - self._progress_refresh >= PROGRESS_REFRESH_S:
            self._progress_refresh = now
            from csgc.report.key_estimates import is_bookkeeping

            p.to_go, p.task_fraction = self._objective_progress.update(self.world.truth())
            p.estimates = {k: float(v) for k, v in self._ctx.estimates.items()
                           if isinstance(v, (int, float)) and not isinstance(v, bool)
                           and not is_bookkeeping(k)}
        self.on_progress(p)

    # ------------------------------------------------------------------ summary
    def _summary(self, status: str) -> dict[str, Any]:
        truth_now = self.world.truth()
        tasks = []
        for r in self.results:
            task = self.plan.task(r.name)
            estimates = self.task_estimates.get(r.name, {})
            truth = dict(self.task_truth.get(r.name, truth_now.get(task.object, {})))
            tracked = self.estimate_truths.get(r.name)
            if tracked is not None:  # each estimate's truth as it was when published
                truth.update(tracked.truth)
            tasks.append({
                "name": r.name,
                "object": task.object,
                "success": r.success,
                "reason": r.reason,
                "phases": [{"phase": p.phase, "t_start": p.t_start, "t_end": p.t_end,
                            "outcome": p.outcome} for p in r.phases],
                "estimates": estimates,
                "truth": {k: truth[k] for k in truth},
                "errors": estimate_errors(estimates, truth),
                "truth_t_s": dict(tracked.truth_t) if tracked is not None else {},
                "objective_truth": self.objective_checks.get(r.name, {}),
                "contacts_truth": [iv.as_dict() for iv in self.contacts.involving(
                    task.object, *self.task_span_s.get(r.name, (0.0, math.inf)))],
            })
        wall = time.monotonic() - self._wall0
        return {
            "file": self.plan.source,
            "robot": self.plan.robot,
            "seed": self.opts.seed,
            "status": status,
            "interrupted": self.interrupted,
            "sim_time_s": self.world.time,
            "wall_time_s": wall,
            "rtf": self.world.time / wall if wall > 0 else None,
            "fell": self.fell,
            "controller_failed": self.controller_failed,
            "refused": str(self.refused) if self.refused is not None else None,
            "sensor_noise": self.noise_figures,
            "tasks": tasks,
            "skipped_tasks": ([t.name for t in self._selected_tasks()[len(self.results):]]
                              if status != "running" else []),
        }


def _grasping_hands(task: TaskPlan) -> tuple[str, ...]:
    """Hands of the task's first primitive (the ones an early-grasp fault closes)."""
    first = task.primitives[0]
    if first["arms"] == "dual":
        return ("left_hand", "right_hand")
    return (f"{first['hand']}_hand",)
