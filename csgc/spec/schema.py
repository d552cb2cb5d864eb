"""JSON Schema of the task file, generated from the pydantic models.

Editors with yaml-language-server pick it up from the first line of a task file::

    # yaml-language-server: $schema=../schema/csgc-task.schema.json

The committed copy is ``schema/csgc-task.schema.json``; ``python schema/regen.py``
rewrites it, and a test checks it equals :func:`task_file_json_schema`.
"""

from __future__ import annotations

import json
from typing import Any

from csgc.spec.models import FORMAT_VERSION, TaskFile

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"
SCHEMA_ID = "https://csgc.invalid/schema/csgc-task.schema.json"


def task_file_json_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a csgc task file (format version 1)."""
    body = TaskFile.model_json_schema(mode="validation")
    schema: dict[str, Any] = {
        "$schema": SCHEMA_DIALECT,
        "$id": SCHEMA_ID,
        "title": "csgc task file",
        "description": (
            f"A csgc task file (format version {FORMAT_VERSION}): the robot, the objects "
            "(shape and kinematics the robot may know; ground truth under 'sim:', for the "
            "simulator only), the ordered tasks (object, primitives with priorities, "
            "objective motion) and simulator-only faults. Units are SI and named in the "
            "keys (_m, _kg, _n, _nm, _s, _deg)."
        ),
    }
    schema.update({k: v for k, v in body.items() if k not in ("title", "description")})
    return schema


def task_file_json_schema_text() -> str:
    """The schema as the committed file holds it (2-space indent, sorted keys, newline)."""
    return json.dumps(task_file_json_schema(), indent=2, sort_keys=True) + "\n"
