"""The options of one ``csgc run`` (:class:`RunOptions`) and what its progress display
shows (:class:`Progress`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

from csgc.runtime.executor import ExecutorLimits


@dataclass
class RunOptions:
    """Options of one run.

    Attributes:
        out_dir: run directory.
        seed: seed of the sensor noise and anything random in the world.
        tasks: run only these tasks (by name), default all.
        limits: executor limits (time limits, retry budget).
        log_every_s: sampling period of the time series (``timeseries.mcap``; s of sim
            time).
        sensor_noise: add the datasheet sensor noise model
            (:meth:`csgc.sim.noise.NoiseConfig.datasheet`, docs/noise.md); off: exact sensors.
        replay_hz: rate (Hz of sim time) of the replay log (``replay.json``,
            ``replay.bin``: the whole MuJoCo state, for ``csgc render``) and of the state
            series (``state/*``, ``object_pose/*`` in the time series); 0 disables both.
        keep_going: run the next task after a failed one. Off by default: the world
            carries over between tasks, so after a failure the next task would start
            from wherever the failed one left the robot and the objects (a half-moved
            shelf, a basket on the floor); the remaining tasks are listed as skipped.
            A fall or a controller failure always ends the run.
    """

    out_dir: Path
    seed: int = 0
    tasks: Sequence[str] | None = None
    limits: ExecutorLimits = field(default_factory=ExecutorLimits)
    log_every_s: float = 0.02
    sensor_noise: bool = False
    keep_going: bool = False
    replay_hz: float = 30.0


@dataclass
class Progress:
    """What the progress display shows (updated every tick)."""

    task: str = ""
    task_index: int = 0
    n_tasks: int = 0
    phase: str = ""
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    phase_index: int = 0
    """The current phase's place in the task's graph (1-based, plan order; 0: none)."""
    n_phases: int = 0
    """Phases in the task's graph (``start`` and ``final`` included, as ``validate``)."""
    visits: int = 0
    """Phase entries in the task so far."""
    to_go: str = ""
    """What the objective motion still has to go, measured on the truth
    (:class:`csgc.runtime.objective_progress.ObjectiveProgress`), refreshed every
    :data:`PROGRESS_REFRESH_S` of wall time."""
    task_fraction: float | None = None
    """Share of the objective done (0..1), or None before it can be measured."""
    estimates: dict[str, float] = field(default_factory=dict)
    """The task's published numeric estimates, bookkeeping (standard errors, sample
    counts, times) left out."""

    @property
    def rtf(self) -> float:
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else 0.0
