"""Videos of recorded runs (``csgc render``, ``csgc run --video``): evaluation side.

A run directory's replay log (:mod:`csgc.runtime.replay_log`) is played back on a world
rebuilt from its header (:mod:`csgc.video.scene`), drawn off-screen by MuJoCo's renderer
(EGL or OSMesa), overlaid with the task, phase, strategy, the task's Contact States Graph
with the current phase (the paper's Fig. 8) and the estimates (:mod:`csgc.video.overlay`),
and encoded to H.264 by imageio-ffmpeg (:mod:`csgc.video.render`). Nothing here runs
during a run's control loop; it reads the simulator's state from the log only.
"""

from __future__ import annotations


class RenderError(RuntimeError):
    """A video cannot be made: ``message`` says why, ``hint`` what the user can do.

    The command line answers it with exit code 2 (invalid input or a missing tool).
    """

    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.hint = hint


__all__ = ["RenderError"]
