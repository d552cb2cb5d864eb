"""PlaCo's ``HumanoidRobot`` without its note about missing head frames.

``placo.HumanoidRobot(urdf)`` writes ``WARNING: Can't find head frames in the model,
camera_look_at won't work`` to the process's stderr (C++ ``std::cerr``, file descriptor 2)
when the model has no ``head_base``/``head_pitch``/``camera`` frames. hrp2box has no
camera head and csgc never calls ``camera_look_at``, so the line says nothing to a user;
each run printed it twice (the whole-body solver and the state estimator load one robot
each). :func:`humanoid_robot` constructs the robot with descriptor 2 sent to a temporary
file, then writes back everything else that arrived meanwhile (other PlaCo warnings,
output of other threads), in order.
"""

from __future__ import annotations

import os
import sys
import tempfile
from typing import Any

HEAD_FRAMES_WARNING = b"Can't find head frames in the model"


def humanoid_robot(urdf_path: str) -> Any:
    """``placo.HumanoidRobot(urdf_path)`` with the head-frames warning filtered out."""
    import placo

    try:
        sys.stderr.flush()
    except (AttributeError, ValueError, OSError):
        pass
    try:
        saved = os.dup(2)
    except OSError:  # no descriptor 2 (an embedded interpreter): nothing to filter
        return placo.HumanoidRobot(str(urdf_path))
    with tempfile.TemporaryFile() as tmp:
        os.dup2(tmp.fileno(), 2)
        try:
            return placo.HumanoidRobot(str(urdf_path))
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            tmp.seek(0)
            kept = b"".join(line for line in tmp.read().splitlines(keepends=True)
                            if HEAD_FRAMES_WARNING not in line)
            if kept:
                os.write(2, kept)
