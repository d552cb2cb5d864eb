"""csgc.spec: the task-file language (models, safe YAML with locations, diagnostics,
``--set`` overrides, semantic and reference checks, JSON Schema). Imports nothing of csgc.

Typical use::

    from csgc.spec import load_task_file, SpecError, format_text
    try:
        loaded = load_task_file("tasks/paper-experiment.yaml", ["tasks.3.objective.hinge_deg=60"])
    except SpecError as exc:
        for d in exc.diagnostics:
            print(format_text(d))
"""

from csgc.spec.diagnostics import (
    Diagnostic,
    SpecError,
    did_you_mean,
    format_github,
    format_text,
    format_yaml_path,
    to_json,
)
from csgc.spec.loader import LoadedTaskFile, load_task_bytes, load_task_file, load_task_text
from csgc.spec.models import FORMAT_VERSION, TaskFile
from csgc.spec.references import check_references
from csgc.spec.schema import task_file_json_schema
from csgc.spec.yaml_source import YamlLimits

__all__ = [
    "Diagnostic",
    "FORMAT_VERSION",
    "LoadedTaskFile",
    "SpecError",
    "TaskFile",
    "check_references",
    "did_you_mean",
    "format_github",
    "format_text",
    "format_yaml_path",
    "load_task_bytes",
    "load_task_file",
    "load_task_text",
    "task_file_json_schema",
    "to_json",
    "YamlLimits",
]
