"""Where csgc finds its bundled data (robots, primitives, tasks).

The data folders live at the repository root beside the package (``robots/``,
``primitives/``, ``tasks/``). ``CSGC_ROBOTS_PATH`` and ``CSGC_PRIMITIVES_PATH`` override
them, so other repositories can bring their own robots and primitive libraries.
"""

from __future__ import annotations

import os
from pathlib import Path

PROJECT_ROOT = Path(__file__).resolve().parent.parent


def robots_dir() -> Path:
    """Folder holding one sub-folder per robot (``robots/<name>/robot.yaml``)."""
    return Path(os.environ.get("CSGC_ROBOTS_PATH", PROJECT_ROOT / "robots"))


def primitives_dir() -> Path:
    """Folder holding the primitive library (``primitives/*.yaml``)."""
    return Path(os.environ.get("CSGC_PRIMITIVES_PATH", PROJECT_ROOT / "primitives"))


def tasks_dir() -> Path:
    """Folder holding the bundled example task files."""
    return PROJECT_ROOT / "tasks"
