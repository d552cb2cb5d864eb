"""What a Manipulation Strategy sees while its phase runs.

A :class:`PhaseContext` is created by the runtime once per task and handed to every
strategy of that task (the executor sets :attr:`PhaseContext.phase`). It gives the
strategy:

- the latest sensor frame (``csgc.sim.sensors.SensorFrame``: readings only) and sim time;
- the Contact-force Controller's port (:class:`csgc.control.port.ControllerPort`): its
  state estimate (measured frames in the controller's odometry frame) and the inputs the
  strategy switches (Fig. 5); nothing else of the controller;
- the robot description and the *robot-visible* object models of the task file (shape,
  handles, hinge; never the ``sim:`` block);
- the task's objective, the task's :class:`TaskMemory` (what phases tell later phases),
  the task's estimators (created on first use, kept across phases), and
  :meth:`PhaseContext.publish` for estimates (logged as events and reported in
  ``summary.json``).

Nothing here reads the simulator's ground truth.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable

from csgc import estimators as estimator_registry

if TYPE_CHECKING:
    from csgc.control.port import ControllerPort
    from csgc.plan import PhasePlan, TaskPlan
    from csgc.strategies.grasp_attempts import GraspAttempt
    from csgc.strategies.kinds.base import ObjectBelief


def _new_pivot_memory() -> dict[str, Any]:
    return {"steps": 0, "last_corner": None}


@dataclass
class TaskMemory:
    """What the phases of one task tell the phases after them (one per task).

    Frames: the controller's world (odometry) frame unless said otherwise; 4x4 poses.

    Attributes:
        grasp: hand -> the hand's pose in the object frame when the grasp closed (set by
            the grasp, re-expressed by re-locations; None: no hand holds the object).
        grasp_hands: the hands of the last successful grasp.
        grasp_failures: grasps that failed in this task.
        grasp_attempts: every grasp attempt, for the "object not found" explanation
            (:mod:`csgc.strategies.grasp_attempts`).
        release_reason: why the hands are to be released (an outcome label:
            ``grasp-failed``, ``contact-lost``, ``tumbling``), read once by the retreat;
            None: the task's work is done.
        lifted_from: where a lifted object stood before the lift (its belief then).
        lift_fingers: hand -> finger angles (rad) the lift's grip check compares with.
        rise_m: how far the lift raised the object (m).
        carried_m: how far the carry walked (m).
        objective_odometry: the objective pose expressed in the odometry frame (it follows
            the IMU's heading drift; the pivot goes on to it).
        pivot: the pivot's count of steps and the corner it used last.
        push_origin: the object's planar pose (x, y, yaw; m, rad) where the first push
            started, in the world frame as the odometry map had it then (the odometry
            frame itself when there is no map).
        reach_error_m: the hands' largest position error at the end of the reach (m).
        turning_estimator: the push's turning-resistance estimator, kept across pushes.
        turning_identified: the identification wiggle has been done in this task.
        unexpected_contacts: unexpected contacts the push met in this task.
    """

    grasp: dict[str, Any] | None = None
    grasp_hands: tuple[str, ...] | None = None
    grasp_failures: int = 0
    grasp_attempts: list[GraspAttempt] = field(default_factory=list)
    release_reason: str | None = None
    lifted_from: ObjectBelief | None = None
    lift_fingers: dict[str, Any] | None = None
    rise_m: float | None = None
    carried_m: float | None = None
    objective_odometry: ObjectBelief | None = None
    pivot: dict[str, Any] = field(default_factory=_new_pivot_memory)
    push_origin: tuple[float, float, float] | None = None
    reach_error_m: float | None = None
    turning_estimator: Any = None
    turning_identified: bool = False
    unexpected_contacts: int = 0

    def take_grasp(self) -> dict[str, Any] | None:
        """The grasp, forgotten (the hands let go of the object)."""
        grasp, self.grasp = self.grasp, None
        return grasp

    def take_release_reason(self) -> str | None:
        """The release reason, forgotten (it is acted on once)."""
        reason, self.release_reason = self.release_reason, None
        return reason


@dataclass
class PhaseContext:
    """Per-task context shared by the task's strategies.

    Attributes:
        task: the compiled task (:class:`csgc.plan.TaskPlan`).
        robot: the :class:`csgc.robots.RobotDescription`.
        port: the controller's port (:class:`csgc.control.port.ControllerPort`).
        objects: robot-visible object models by name (spec models without ``sim``, as dicts).
        objective: the task's objective (``csgc.spec.models.Objective``).
        emit: ``emit(t, type, **fields)`` into the run log.
        t: sim time of the current tick (s).
        frame: the current sensor frame (wrist readings zeroed by the controller).
        phase: the current phase (set by the executor).
        phase_t0: sim time the current phase was entered (s).
        memory: the task's :class:`TaskMemory`.
        estimates: estimates published so far (summary keys, e.g. ``mass_kg``).
        beliefs: the robot's belief of every object's pose, by name
            (:class:`csgc.strategies.kinds.base.ObjectBelief`), shared by all tasks.
        sightings: the head camera's recognised object poses
            (:class:`csgc.estimators.object_pose.SightingLog`, odometry frame), shared by
            all tasks; None without a camera.
        odometry_map: where the world is in the controller's odometry frame
            (:class:`csgc.strategies.odometry_map.OdometryMap`), shared by all tasks;
            None: the odometry is taken for the world.
        room: the task file's ``room:`` (``csgc.spec.models.Room``: the walls' rectangle,
            world frame) or None (open floor).
    """

    task: TaskPlan
    robot: Any
    port: ControllerPort
    objects: dict[str, Any]
    objective: Any
    emit: Callable[..., Any]
    t: float = 0.0
    frame: Any = None
    phase: PhasePlan | None = None
    phase_t0: float = 0.0
    memory: TaskMemory = field(default_factory=TaskMemory)
    beliefs: dict[str, ObjectBelief] = field(default_factory=dict)
    estimates: dict[str, Any] = field(default_factory=dict)
    room: Any = None
    sightings: Any = None
    odometry_map: Any = None
    _estimators: dict[str, Any] = field(default_factory=dict)

    @property
    def object_name(self) -> str:
        """The name of the task's object."""
        return self.task.object

    @property
    def object(self) -> Any:
        """The robot-visible model of the task's object."""
        return self.objects[self.task.object]

    @property
    def elapsed(self) -> float:
        """Time spent in the current phase (s)."""
        return self.t - self.phase_t0

    def estimator(self, name: str, **kwargs: Any) -> Any:
        """The task's estimator ``name`` (created on first use with ``kwargs``)."""
        if name not in self._estimators:
            self._estimators[name] = estimator_registry.create(name, **kwargs)
        return self._estimators[name]

    @property
    def estimators(self) -> dict[str, Any]:
        """The task's estimators created so far, by name (read-only view for logging)."""
        return dict(self._estimators)

    def publish(self, **values: Any) -> None:
        """Record estimates (summary keys) and log them as one ``estimate`` event."""
        self.estimates.update(values)
        self.emit(self.t, "estimate", task=self.task.name,
                  phase=self.phase.name if self.phase else None, **values)
