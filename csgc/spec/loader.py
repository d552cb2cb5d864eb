"""Load a task file: safe YAML -> ``--set`` overrides -> model validation -> semantic checks.

:func:`load_task_file` returns a :class:`LoadedTaskFile` or raises
:class:`~csgc.spec.diagnostics.SpecError` carrying *all* diagnostics of the file (YAML
problems stop early, since there is nothing to validate; override, model and semantic
problems are reported together).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from csgc.spec.diagnostics import Diagnostic, Level, SpecError, YamlPath, format_yaml_path
from csgc.spec.models import TaskFile
from csgc.spec.overrides import apply_overrides
from csgc.spec.semantic_checks import check_semantics
from csgc.spec.validation_errors import diagnostics_from_validation_error
from csgc.spec.yaml_source import (
    DEFAULT_LIMITS,
    Location,
    SourceMap,
    YamlDocument,
    YamlLimits,
    decode_task_bytes,
    load_yaml_file,
    parse_task_document,
)


@dataclass(frozen=True)
class LoadedTaskFile:
    """A validated task file with the source location of every node.

    Attributes:
        path: the file as given by the caller.
        model: the validated :class:`~csgc.spec.models.TaskFile`.
        source_map: YAML path -> location (overridden values point at their ``--set``).
        warnings: non-fatal diagnostics (e.g. an object no task uses).
        envelope_warnings: values outside the envelope the robot may still manage
            (``csgc.spec.envelope``; filled by ``csgc.compiler.load_checked``).
        overrides: the ``--set`` expressions that were applied, in order.
        raw: the plain data after overrides (what was validated).
    """

    path: Path
    model: TaskFile
    source_map: SourceMap
    warnings: tuple[Diagnostic, ...] = ()
    overrides: tuple[str, ...] = ()
    raw: Any = field(default=None, repr=False, compare=False)
    envelope_warnings: tuple[Diagnostic, ...] = ()

    @property
    def display_name(self) -> str:
        return self.source_map.file

    def locate(self, path: YamlPath) -> tuple[int, int]:
        """1-based (line, col) of the node at ``path``, or of its nearest existing ancestor.

        ``path`` uses data keys and list indices: ``("tasks", 3, "primitives", 0, "type")``.
        """
        loc = self.source_map.locate(tuple(path))
        return loc.line, loc.col

    def location(self, path: YamlPath, *, at_key: bool = False) -> Location:
        """Like :meth:`locate` but with the file (or ``<--set ...>``) the node came from."""
        return self.source_map.locate_key(tuple(path)) if at_key else \
            self.source_map.locate(tuple(path))

    def diagnostic(self, path: YamlPath, message: str, hint: str | None = None, *,
                   level: Level = "error", at_key: bool = False) -> Diagnostic:
        """A :class:`Diagnostic` located at ``path`` (for layers that check references)."""
        loc = self.location(path, at_key=at_key)
        return Diagnostic(level, loc.file, loc.line, loc.col, format_yaml_path(path), message,
                          hint)

    def task_path(self, task_name: str) -> YamlPath:
        """YAML path of the task called ``task_name`` (KeyError if none)."""
        for i, task in enumerate(self.model.tasks):
            if task.name == task_name:
                return ("tasks", i)
        raise KeyError(task_name)


def validate_document(doc: YamlDocument, path: Path,
                      overrides: Sequence[str] = ()) -> LoadedTaskFile:
    """Apply ``overrides`` to a parsed document, validate it, and run the semantic checks."""
    data = doc.data
    problems: list[Diagnostic] = list(apply_overrides(data, doc.source_map, overrides))
    model: TaskFile | None = None
    try:
        model = TaskFile.model_validate(data)
    except ValidationError as exc:
        problems.extend(diagnostics_from_validation_error(exc, data, doc.source_map))
    problems.extend(check_semantics(data, doc.source_map))
    errors = [d for d in problems if d.is_error]
    if errors or model is None:
        raise SpecError(problems)
    warnings = tuple(d for d in problems if not d.is_error)
    return LoadedTaskFile(path, model, doc.source_map, warnings, tuple(overrides), data)


def load_task_file(path: str | os.PathLike[str], overrides: Sequence[str] = (), *,
                   display_name: str | None = None,
                   limits: YamlLimits = DEFAULT_LIMITS) -> LoadedTaskFile:
    """Read, override, validate and check the task file at ``path``.

    Args:
        path: the YAML file.
        overrides: ``--set`` expressions (``"objects.basket.sim.mass_kg=5.3"``), applied
            in order after loading and before validation.
        display_name: how diagnostics name the file (default: ``path`` as given).
        limits: caps on size, nesting, aliases and node count (hostile-input guards).

    Raises:
        SpecError: with every diagnostic found (errors and warnings).
    """
    doc = load_yaml_file(path, display_name=display_name, limits=limits)
    return validate_document(doc, Path(path), overrides)


def load_task_text(text: str, name: str = "<string>", overrides: Sequence[str] = (), *,
                   limits: YamlLimits = DEFAULT_LIMITS) -> LoadedTaskFile:
    """Like :func:`load_task_file` for YAML given as a string (tests, editors, stdin)."""
    doc = parse_task_document(decode_task_bytes(text.encode("utf-8", "surrogatepass"), name),
                              name, limits)
    return validate_document(doc, Path(name), overrides)


def load_task_bytes(raw: bytes, name: str = "<bytes>",
                    overrides: Sequence[str] = (), *,
                    limits: YamlLimits = DEFAULT_LIMITS) -> LoadedTaskFile:
    """Like :func:`load_task_file` for the raw bytes of a file."""
    if len(raw) > limits.max_bytes:
        raise SpecError([Diagnostic("error", name, 1, 1, "",
                                    f"file is too large ({len(raw)} bytes; the limit is "
                                    f"{limits.max_bytes} bytes)",
                                    "split the tasks over several files")])
    doc = parse_task_document(decode_task_bytes(raw, name), name, limits)
    return validate_document(doc, Path(name), overrides)
